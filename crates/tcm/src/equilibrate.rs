//! The inverse of a target-space partials matrix K (3 × 3, rows in m per m/s, m per m/s and
//! s per m/s: entries ~1e8 and ~1e3…1e5, so badly scaled) for the joint TCM optimizers
//! ([`crate::joint`], [`crate::joint3`]).
//!
//! K = R⁻¹ A C⁻¹ with R and C diagonal powers of two (exact scalings): R from the rows' largest
//! magnitudes, then C from the columns' of R K. A is well scaled, so its reciprocal condition
//! number σ_min/σ_max is a unit-free singularity test (below [`RCOND_MIN`]: singular), and
//! K⁻¹ = C A⁻¹ R.

use nalgebra::{Matrix3, Vector3};

/// Reciprocal condition number (σ_min/σ_max of the equilibrated K) below which K is singular.
pub const RCOND_MIN: f64 = 1e-12;

/// Why K has no (trustworthy) inverse.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum InverseError {
    /// K is singular, numerically so after equilibration, or has a zero row or column.
    #[error("the target-space partials are singular")]
    Singular,
    /// K or its inverse has a non-finite entry.
    #[error("non-finite target-space partials or inverse")]
    NonFinite,
}

/// The power of two nearest to 1/x (x > 0 finite), as an exact scale factor.
fn pow2_recip(x: f64) -> f64 {
    // The clamp keeps the factor finite for extreme scales.
    let e = x.log2().round().clamp(-1000.0, 1000.0);
    (-e).exp2()
}

/// Power-of-two scale factors ≈ 1/m of three rows or columns from their largest magnitudes
/// `m`; a zero row or column is singular.
fn pow2_scales(amax: [f64; 3]) -> Result<Vector3<f64>, InverseError> {
    if amax.contains(&0.0) {
        return Err(InverseError::Singular);
    }
    Ok(Vector3::from(amax.map(pow2_recip)))
}

/// K⁻¹ by row-then-column power-of-two equilibration (module docs).
///
/// # Errors
/// [`InverseError`].
pub fn equilibrated_inverse(k: &Matrix3<f64>) -> Result<Matrix3<f64>, InverseError> {
    if k.iter().any(|x| !x.is_finite()) {
        return Err(InverseError::NonFinite);
    }
    let r = pow2_scales([0, 1, 2].map(|i| k.row(i).amax()))?;
    let rk = Matrix3::from_diagonal(&r) * k;
    let c = pow2_scales([0, 1, 2].map(|j| rk.column(j).amax()))?;
    let a = rk * Matrix3::from_diagonal(&c);
    if a.iter().any(|x| !x.is_finite()) {
        return Err(InverseError::Singular); // an extreme (sub-normal) scale
    }
    let sv = a.singular_values();
    let (smax, smin) = (sv.max(), sv.min());
    if smax.is_nan() || smin.is_nan() || smax <= 0.0 || smin <= RCOND_MIN * smax {
        return Err(InverseError::Singular);
    }
    let a_inv = a.lu().try_inverse().ok_or(InverseError::Singular)?;
    let k_inv = Matrix3::from_diagonal(&c) * a_inv * Matrix3::from_diagonal(&r);
    if k_inv.iter().all(|x| x.is_finite()) {
        Ok(k_inv)
    } else {
        Err(InverseError::NonFinite)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Truth: the identity K K⁻¹ = I on a PHX-like badly scaled K, and the unit-free test: the
    /// same matrix with a row scaled by 1e-9 is still invertible, a rank-2 one is not.
    #[test]
    fn inverse_of_badly_scaled_k_and_singular_cases() {
        let k = Matrix3::new(
            2.1e8, -3.4e7, 1.2e8, 5.5e7, 1.9e8, -8.0e7, 3.1e4, 2.2e3, -1.7e4,
        );
        let inv = equilibrated_inverse(&k).expect("invertible");
        let err = (k * inv - Matrix3::identity()).amax();
        println!("|K K^-1 - I|max = {err:e}");
        assert!(err < 1e-12);
        let mut small = k;
        small.row_mut(2).scale_mut(1e-9);
        assert!(equilibrated_inverse(&small).is_ok());
        let mut rank2 = k;
        let r0 = rank2.row(0).into_owned();
        rank2.set_row(1, &(r0 * 2.0));
        assert_eq!(equilibrated_inverse(&rank2), Err(InverseError::Singular));
        let mut nan = k;
        nan[(0, 0)] = f64::NAN;
        assert_eq!(equilibrated_inverse(&nan), Err(InverseError::NonFinite));
    }
}
