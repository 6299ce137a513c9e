//! Covariance (error) ellipses of 2-D dispersions, e.g. B-plane or landing
//! footprints.
//!
//! # Definition
//!
//! For a 2×2 covariance `Σ = [[σx², σxy], [σxy, σy²]]` with eigenvalues
//! `λ₁ ≥ λ₂ ≥ 0`:
//!
//! ```text
//! λ₁,₂ = (σx² + σy²)/2 ± √( ((σx² − σy²)/2)² + σxy² )
//! semi_major = √λ₁,   semi_minor = √λ₂                    (1σ)
//! orientation θ = ½ · atan2(2σxy, σx² − σy²)  ∈ (−π/2, π/2]
//! ```
//!
//! `θ` is the angle of the major axis measured from the +x axis toward +y
//! (counter-clockwise for a right-handed x–y frame); an axis has no sign, so
//! `θ` and `θ ± π` are the same and the half-open range makes it unique
//! (`θ = π/2` when the major axis is the y axis). For a circle
//! (`σx² = σy²`, `σxy = 0`) every direction is a major axis and `θ = 0`.
//! The 1σ ellipse is `{ p : pᵀ Σ⁻¹ p = 1 }`.
//!
//! Numerics: `λ₂` is computed as `det Σ / λ₁` (no cancellation for thin
//! ellipses). A matrix with `λ₂ < −1e-12 · (σx² + σy²)` is rejected;
//! smaller negative rounding is clamped to `0`.
//!
//! # Scaling
//!
//! [`CovarianceEllipse::scaled`]`(k)` is the `kσ` ellipse
//! `{ p : pᵀ Σ⁻¹ p = k² }` (both semi-axes times `k`). For a 2-D Gaussian it
//! contains probability `P = 1 − exp(−k²/2)`, i.e. `k = √(−2 ln(1 − P))`:
//! `P = 39.35 %` at 1σ, `86.47 %` at 2σ, `98.89 %` at 3σ; `k = 3.0349` for
//! 99 %.
//!
//! # Example
//!
//! ```
//! use marsnet_stats::CovarianceEllipse;
//!
//! let e = CovarianceEllipse::from_covariance(4.0, 0.0, 1.0)?;
//! assert_eq!((e.semi_major, e.semi_minor, e.orientation_rad), (2.0, 1.0, 0.0));
//! assert_eq!(e.scaled(3.0).semi_major, 6.0);
//! # Ok::<(), marsnet_stats::StatsError>(())
//! ```

use serde::{Deserialize, Serialize};

use crate::error::StatsError;

/// Relative tolerance for a negative minor eigenvalue (times the trace).
const PSD_RTOL: f64 = 1e-12;

/// A 2-D covariance ellipse (1σ unless [`scaled`](Self::scaled)). See the
/// [module docs](self) for the definitions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CovarianceEllipse {
    /// Semi-major axis `√λ₁` (data units).
    pub semi_major: f64,
    /// Semi-minor axis `√λ₂ ≤ semi_major`.
    pub semi_minor: f64,
    /// Angle of the major axis from +x toward +y, radians, in `(−π/2, π/2]`.
    pub orientation_rad: f64,
}

impl CovarianceEllipse {
    /// The 1σ ellipse of the covariance `[[var_x, cov_xy], [cov_xy, var_y]]`.
    ///
    /// # Errors
    ///
    /// [`StatsError::NonFiniteEntry`] for a non-finite input (row/col index
    /// into the matrix); [`StatsError::NotPositiveSemiDefinite`] with the
    /// minor eigenvalue if it is below `−1e-12 · (var_x + var_y)`.
    pub fn from_covariance(var_x: f64, cov_xy: f64, var_y: f64) -> Result<Self, StatsError> {
        for (row, col, value) in [(0, 0, var_x), (1, 0, cov_xy), (1, 1, var_y)] {
            if !value.is_finite() {
                return Err(StatsError::NonFiniteEntry { row, col, value });
            }
        }
        let half_sum = 0.5 * (var_x + var_y);
        let half_diff = 0.5 * (var_x - var_y);
        let radius = half_diff.hypot(cov_xy);
        let lambda1 = half_sum + radius;
        let det = var_x * var_y - cov_xy * cov_xy;
        let lambda2 = if lambda1 > 0.0 {
            det / lambda1
        } else {
            half_sum - radius
        };
        let tolerance = PSD_RTOL * (var_x + var_y).max(0.0);
        if !(lambda2 >= -tolerance && lambda1 >= -tolerance) {
            return Err(StatsError::NotPositiveSemiDefinite {
                min_eigenvalue: lambda2.min(lambda1),
                tolerance,
            });
        }
        // `+ 0.0` turns −0 into +0 so atan2 never returns −π.
        let mut orientation_rad = 0.5 * (2.0 * cov_xy + 0.0).atan2(var_x - var_y);
        if orientation_rad <= -std::f64::consts::FRAC_PI_2 {
            orientation_rad += std::f64::consts::PI;
        }
        Ok(CovarianceEllipse {
            semi_major: lambda1.max(0.0).sqrt(),
            semi_minor: lambda2.clamp(0.0, lambda1.max(0.0)).sqrt(),
            orientation_rad,
        })
    }

    /// The 1σ ellipse of the sample covariance of paired samples
    /// `(x_i, y_i)`: `σx² = Σ(x_i − x̄)²/(n − 1)`,
    /// `σxy = Σ(x_i − x̄)(y_i − ȳ)/(n − 1)`, `σy²` likewise (two-pass).
    ///
    /// # Errors
    ///
    /// [`StatsError::LengthMismatch`] if `y.len() ≠ x.len()`;
    /// [`StatsError::TooFewValues`] for `n < 2`; [`StatsError::NonFinite`]
    /// naming the first non-finite index (in `x`, then `y`).
    pub fn from_samples(x: &[f64], y: &[f64]) -> Result<Self, StatsError> {
        if y.len() != x.len() {
            return Err(StatsError::LengthMismatch {
                what: "y samples",
                expected: x.len(),
                got: y.len(),
            });
        }
        if x.len() < 2 {
            return Err(StatsError::TooFewValues {
                needed: 2,
                got: x.len(),
            });
        }
        crate::sample::validate(x)?;
        crate::sample::validate(y)?;
        let n = x.len() as f64;
        let mx = x.iter().sum::<f64>() / n;
        let my = y.iter().sum::<f64>() / n;
        let (sxx, sxy, syy) = x
            .iter()
            .zip(y)
            .fold((0.0, 0.0, 0.0), |(a, b, c), (&xi, &yi)| {
                let (dx, dy) = (xi - mx, yi - my);
                (a + dx * dx, b + dx * dy, c + dy * dy)
            });
        Self::from_covariance(sxx / (n - 1.0), sxy / (n - 1.0), syy / (n - 1.0))
    }

    /// The `kσ` ellipse: both semi-axes times `k` (orientation unchanged).
    /// For a 2-D Gaussian it contains probability `1 − exp(−k²/2)`.
    pub fn scaled(&self, k: f64) -> Self {
        CovarianceEllipse {
            semi_major: k * self.semi_major,
            semi_minor: k * self.semi_minor,
            orientation_rad: self.orientation_rad,
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use std::f64::consts::{FRAC_PI_2, PI};

    use super::*;
    use crate::stream::TrialStream;

    fn check(got: CovarianceEllipse, major: f64, minor: f64, angle: f64, tol: f64) {
        println!(
            "expected (a, b, θ) = ({major}, {minor}, {:.6}°), got ({}, {}, {:.6}°)",
            angle.to_degrees(),
            got.semi_major,
            got.semi_minor,
            got.orientation_rad.to_degrees()
        );
        assert!((got.semi_major - major).abs() <= tol * major.max(1.0));
        assert!((got.semi_minor - minor).abs() <= tol * major.max(1.0));
        assert!((got.orientation_rad - angle).abs() <= tol, "angle");
    }

    /// Covariance R(θ)·diag(a², b²)·R(θ)ᵀ as (σx², σxy, σy²).
    fn rotated(a: f64, b: f64, theta: f64) -> (f64, f64, f64) {
        let (s, c) = theta.sin_cos();
        let (a2, b2) = (a * a, b * b);
        (
            a2 * c * c + b2 * s * s,
            (a2 - b2) * s * c,
            a2 * s * s + b2 * c * c,
        )
    }

    #[test]
    fn axis_aligned() {
        check(
            CovarianceEllipse::from_covariance(4.0, 0.0, 1.0).unwrap(),
            2.0,
            1.0,
            0.0,
            0.0,
        );
        check(
            CovarianceEllipse::from_covariance(1.0, 0.0, 9.0).unwrap(),
            3.0,
            1.0,
            FRAC_PI_2,
            0.0,
        );
        check(
            CovarianceEllipse::from_covariance(1.0, -0.0, 9.0).unwrap(),
            3.0,
            1.0,
            FRAC_PI_2,
            0.0,
        );
        check(
            CovarianceEllipse::from_covariance(2.0, 0.0, 2.0).unwrap(),
            2f64.sqrt(),
            2f64.sqrt(),
            0.0,
            0.0,
        );
        check(
            CovarianceEllipse::from_covariance(0.0, 0.0, 0.0).unwrap(),
            0.0,
            0.0,
            0.0,
            0.0,
        );
    }

    #[test]
    fn rotated_cases() {
        // diag(4, 1) rotated by 30°: σx² = 3.25, σxy = 1.299038…, σy² = 1.75.
        let (xx, xy, yy) = rotated(2.0, 1.0, 30f64.to_radians());
        println!("rotated diag(4,1) by 30°: ({xx}, {xy}, {yy})");
        check(
            CovarianceEllipse::from_covariance(xx, xy, yy).unwrap(),
            2.0,
            1.0,
            PI / 6.0,
            1e-14,
        );
        // −60°, 89°, −89°, and 90° (≡ −90°, reported as +90°).
        for deg in [-60.0f64, 89.0, -89.0, 90.0, 135.0] {
            let (xx, xy, yy) = rotated(5.0, 0.5, deg.to_radians());
            let mut expected = deg.to_radians();
            if expected > FRAC_PI_2 + 1e-12 {
                expected -= PI;
            }
            check(
                CovarianceEllipse::from_covariance(xx, xy, yy).unwrap(),
                5.0,
                0.5,
                expected,
                1e-13,
            );
        }
        // Degenerate line at 45°: Σ = [[1, 1], [1, 1]] → a = √2, b = 0.
        check(
            CovarianceEllipse::from_covariance(1.0, 1.0, 1.0).unwrap(),
            2f64.sqrt(),
            0.0,
            PI / 4.0,
            1e-15,
        );
        let e = CovarianceEllipse::from_covariance(4.0, 0.0, 1.0)
            .unwrap()
            .scaled(3.0);
        check(e, 6.0, 3.0, 0.0, 0.0);
    }

    #[test]
    fn from_samples_matches_truth() {
        // 1e5 draws of R(30°)·(2·z1, 1·z2): a, b within a few SE
        // (SE(√λ) ≈ √λ/√(2n) = 4.5e-3 for λ = 4), angle within 0.01 rad.
        let (s, c) = 30f64.to_radians().sin_cos();
        let mut st = TrialStream::new(9, 0);
        let n = 100_000;
        let (mut x, mut y) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for _ in 0..n {
            let (u, v) = (2.0 * st.standard_normal(), st.standard_normal());
            x.push(c * u - s * v);
            y.push(s * u + c * v);
        }
        let e = CovarianceEllipse::from_samples(&x, &y).unwrap();
        check(e, 2.0, 1.0, PI / 6.0, 0.015);
        let e = CovarianceEllipse::from_samples(&[1.0, 2.0, 3.0], &[2.0, 4.0, 6.0]).unwrap();
        check(e, 5f64.sqrt(), 0.0, 2f64.atan(), 1e-14);
    }

    #[test]
    fn errors() {
        let e = CovarianceEllipse::from_covariance(1.0, 2.0, 1.0).unwrap_err();
        println!("expected NotPositiveSemiDefinite(−1), got {e}");
        assert!(
            matches!(e, StatsError::NotPositiveSemiDefinite { min_eigenvalue, .. } if (min_eigenvalue + 1.0).abs() < 1e-12)
        );
        let e = CovarianceEllipse::from_covariance(-1.0, 0.0, 0.0).unwrap_err();
        assert!(
            matches!(e, StatsError::NotPositiveSemiDefinite { .. }),
            "got {e:?}"
        );
        let e = CovarianceEllipse::from_covariance(1.0, f64::NAN, 1.0).unwrap_err();
        assert!(
            matches!(e, StatsError::NonFiniteEntry { row: 1, col: 0, .. }),
            "got {e:?}"
        );
        let e = CovarianceEllipse::from_samples(&[1.0, 2.0], &[1.0]).unwrap_err();
        assert!(matches!(e, StatsError::LengthMismatch { .. }), "got {e:?}");
        let e = CovarianceEllipse::from_samples(&[1.0], &[1.0]).unwrap_err();
        assert!(
            matches!(e, StatsError::TooFewValues { needed: 2, got: 1 }),
            "got {e:?}"
        );
        let e = CovarianceEllipse::from_samples(&[1.0, 2.0], &[1.0, f64::INFINITY]).unwrap_err();
        assert!(
            matches!(e, StatsError::NonFinite { index: 1, .. }),
            "got {e:?}"
        );
    }
}
