//! Multivariate normal sampling, `X ~ N(μ, Σ)`.
//!
//! # Definition
//!
//! [`MultivariateNormal::new`] factors the covariance as `Σ = L·Lᵀ` and
//! [`sample`](MultivariateNormal::sample) returns `x = μ + L·z` with
//! `z = (z_0, …, z_{n−1})` drawn in index order by
//! [`TrialStream::standard_normal`], so `E[x] = μ` and
//! `Cov[x] = L·E[zzᵀ]·Lᵀ = Σ`. Each sample consumes exactly `n` normals.
//!
//! # Factorisation
//!
//! 1. **Validation.** `Σ` must be square, `n × n` with `n ≥ 1` and `n` equal
//!    to the length of `μ`, all entries finite, and symmetric:
//!    `|Σ_ij − Σ_ji| ≤ 1e-12 · max_kl |Σ_kl|`. It is then symmetrised,
//!    `Σ ← (Σ + Σᵀ)/2`.
//! 2. **Cholesky** (positive definite `Σ`): `L` lower triangular.
//! 3. **Fallback** (positive *semi*-definite `Σ`, where Cholesky fails):
//!    symmetric eigen-decomposition `Σ = Q·diag(λ)·Qᵀ`. With the tolerance
//!    `τ = 1e-12 · max(trace Σ, 0)`, `Σ` is accepted when every
//!    `λ_i ≥ −τ`; eigenvalues are clamped to `λ_i⁺ = max(λ_i, 0)` and
//!    `L = Q·diag(√λ_i⁺)` (not triangular, but `L·Lᵀ = Q·diag(λ⁺)·Qᵀ`).
//!    Samples then lie in the range of `Σ` (e.g. a perfectly correlated pair
//!    gives `x_0 − μ_0 = x_1 − μ_1` up to rounding). Otherwise `Σ` is
//!    rejected with [`StatsError::NotPositiveSemiDefinite`] naming the most
//!    negative eigenvalue.
//!
//! # Example
//!
//! ```
//! use marsnet_stats::{MultivariateNormal, TrialStream};
//! use nalgebra::{DMatrix, DVector};
//!
//! let mvn = MultivariateNormal::new(
//!     DVector::from_vec(vec![1.0, -2.0]),
//!     DMatrix::from_row_slice(2, 2, &[4.0, 1.2, 1.2, 1.0]),
//! )?;
//! let x = mvn.sample(&mut TrialStream::new(1, 0));
//! assert_eq!(x.len(), mvn.dim());
//! # Ok::<(), marsnet_stats::StatsError>(())
//! ```

use nalgebra::{DMatrix, DVector};

use crate::error::StatsError;
use crate::stream::TrialStream;

/// Relative tolerance of the symmetry check (times the largest `|Σ_ij|`).
const SYMMETRY_RTOL: f64 = 1e-12;
/// Relative tolerance of the semi-definiteness check (times `trace Σ`).
const PSD_RTOL: f64 = 1e-12;

/// A multivariate normal distribution `N(μ, Σ)` ready for sampling. See the
/// [module docs](self).
#[derive(Debug, Clone, PartialEq)]
pub struct MultivariateNormal {
    mean: DVector<f64>,
    /// `L` with `L·Lᵀ = Σ` (Cholesky factor, or `Q·diag(√λ⁺)`).
    factor: DMatrix<f64>,
}

impl MultivariateNormal {
    /// Validates `mean` (`μ`, length `n`) and `cov` (`Σ`, `n × n`) and factors
    /// `Σ = L·Lᵀ` (Cholesky, or the eigen-decomposition fallback for
    /// positive semi-definite `Σ`; see the [module docs](self)).
    ///
    /// # Errors
    ///
    /// * [`StatsError::Empty`] for `n = 0`;
    /// * [`StatsError::NotSquare`] if `cov` is not square;
    /// * [`StatsError::LengthMismatch`] if `mean.len()` ≠ the size of `cov`;
    /// * [`StatsError::NonFinite`] for a non-finite mean component,
    ///   [`StatsError::NonFiniteEntry`] for a non-finite covariance entry;
    /// * [`StatsError::NotSymmetric`] for the first pair `(i, j)`, `i < j`,
    ///   with `|Σ_ij − Σ_ji| > 1e-12 · max|Σ|`;
    /// * [`StatsError::NotPositiveSemiDefinite`] with the most negative
    ///   eigenvalue if it is below `−1e-12 · trace Σ`.
    pub fn new(mean: DVector<f64>, cov: DMatrix<f64>) -> Result<Self, StatsError> {
        let (rows, cols) = cov.shape();
        if rows != cols {
            return Err(StatsError::NotSquare { rows, cols });
        }
        if mean.len() != rows {
            return Err(StatsError::LengthMismatch {
                what: "mean vector",
                expected: rows,
                got: mean.len(),
            });
        }
        crate::sample::validate(mean.as_slice())?;
        let n = rows;
        for col in 0..n {
            for row in 0..n {
                let value = cov[(row, col)];
                if !value.is_finite() {
                    return Err(StatsError::NonFiniteEntry { row, col, value });
                }
            }
        }
        let scale = cov.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let tolerance = SYMMETRY_RTOL * scale;
        for row in 0..n {
            for col in row + 1..n {
                let (upper, lower) = (cov[(row, col)], cov[(col, row)]);
                if (upper - lower).abs() > tolerance {
                    return Err(StatsError::NotSymmetric {
                        row,
                        col,
                        upper,
                        lower,
                        tolerance,
                    });
                }
            }
        }
        let sym = (&cov + cov.transpose()) * 0.5;
        let factor = match sym.clone().cholesky() {
            Some(chol) => chol.l(),
            None => psd_factor(sym)?,
        };
        Ok(MultivariateNormal { mean, factor })
    }

    /// Dimension `n`.
    pub fn dim(&self) -> usize {
        self.mean.len()
    }

    /// The mean `μ`.
    pub fn mean(&self) -> &DVector<f64> {
        &self.mean
    }

    /// The factor `L` with `L·Lᵀ = Σ` used by [`sample`](Self::sample).
    pub fn factor(&self) -> &DMatrix<f64> {
        &self.factor
    }

    /// One draw `μ + L·z`, `z` = the next `n` standard normals of `s`.
    pub fn sample(&self, s: &mut TrialStream) -> DVector<f64> {
        let mut z = DVector::zeros(self.dim());
        s.fill_standard_normal(z.as_mut_slice());
        &self.mean + &self.factor * z
    }
}

/// `Q·diag(√max(λ, 0))` for symmetric `sym` with all eigenvalues
/// `λ ≥ −1e-12·max(trace, 0)`.
fn psd_factor(sym: DMatrix<f64>) -> Result<DMatrix<f64>, StatsError> {
    let tolerance = PSD_RTOL * sym.trace().max(0.0);
    let eig = sym.symmetric_eigen();
    let min_eigenvalue = eig
        .eigenvalues
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    if min_eigenvalue.is_nan() || min_eigenvalue < -tolerance {
        return Err(StatsError::NotPositiveSemiDefinite {
            min_eigenvalue,
            tolerance,
        });
    }
    let mut factor = eig.eigenvectors;
    for (mut column, &lambda) in factor.column_iter_mut().zip(eig.eigenvalues.iter()) {
        column *= lambda.max(0.0).sqrt();
    }
    Ok(factor)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    /// Sample mean and (divisor n − 1) covariance of `draws` samples.
    fn moments(mvn: &MultivariateNormal, draws: usize) -> (DVector<f64>, DMatrix<f64>) {
        let d = mvn.dim();
        let xs: Vec<DVector<f64>> = (0..draws as u64)
            .map(|t| mvn.sample(&mut TrialStream::new(11, t)))
            .collect();
        let mean = xs.iter().fold(DVector::zeros(d), |acc, x| acc + x) / draws as f64;
        let cov = xs.iter().fold(DMatrix::zeros(d, d), |acc, x| {
            let dx = x - &mean;
            acc + &dx * dx.transpose()
        }) / (draws as f64 - 1.0);
        (mean, cov)
    }

    #[test]
    fn sample_moments_match() {
        // σ = (1, 2, 0.5), ρ01 = 0.6, ρ02 = −0.3, ρ12 = 0.4.
        let mu = DVector::from_vec(vec![1.0, -2.0, 10.0]);
        #[rustfmt::skip]
        let cov = DMatrix::from_row_slice(3, 3, &[
            1.0,   1.2,  -0.15,
            1.2,   4.0,   0.4,
           -0.15,  0.4,   0.25,
        ]);
        let mvn = MultivariateNormal::new(mu.clone(), cov.clone()).unwrap();
        let n = 100_000;
        let (m, c) = moments(&mvn, n);
        let nf = n as f64;
        // Tolerances, 5 standard errors each: SE(mean_i) = √(Σ_ii/n);
        // for Gaussian data SE(ĉ_ij) = √((Σ_ii·Σ_jj + Σ_ij²)/n).
        for i in 0..3 {
            let se = (cov[(i, i)] / nf).sqrt();
            println!(
                "mean[{i}]: expected {} ± {:.2e} (5 SE), got {}",
                mu[i],
                5.0 * se,
                m[i]
            );
            assert!((m[i] - mu[i]).abs() < 5.0 * se);
            for j in 0..3 {
                let se = ((cov[(i, i)] * cov[(j, j)] + cov[(i, j)].powi(2)) / nf).sqrt();
                println!(
                    "cov[{i},{j}]: expected {} ± {:.2e} (5 SE), got {}",
                    cov[(i, j)],
                    5.0 * se,
                    c[(i, j)]
                );
                assert!((c[(i, j)] - cov[(i, j)]).abs() < 5.0 * se);
            }
        }
        // The factor reproduces Σ.
        let l = mvn.factor();
        let err = (l * l.transpose() - &cov).abs().max();
        println!("|L·Lᵀ − Σ|max: expected < 1e-14, got {err:e}");
        assert!(err < 1e-14);
    }

    #[test]
    fn singular_psd_accepted() {
        // Rank 2 in 3-D: Σ = v·vᵀ + w·wᵀ, v = (1, 1, 0), w = (0, 1, 2);
        // eigenvalues {0, …}; Cholesky fails, the eigen fallback is used.
        #[rustfmt::skip]
        let cov = DMatrix::from_row_slice(3, 3, &[
            1.0, 1.0, 0.0,
            1.0, 2.0, 2.0,
            0.0, 2.0, 4.0,
        ]);
        let mvn = MultivariateNormal::new(DVector::zeros(3), cov.clone()).unwrap();
        let l = mvn.factor();
        let err = (l * l.transpose() - &cov).abs().max();
        println!("singular |L·Lᵀ − Σ|max: expected < 1e-12, got {err:e}");
        assert!(err < 1e-12);
        // Every sample lies in span{v, w}: orthogonal to v × w = (2, −2, 1).
        let mut s = TrialStream::new(3, 0);
        for _ in 0..1000 {
            let x = mvn.sample(&mut s);
            let off = 2.0 * x[0] - 2.0 * x[1] + x[2];
            assert!(off.abs() < 1e-12, "expected 0 off-plane, got {off:e}");
        }
        // Perfect correlation and an all-zero covariance are also accepted.
        let pair = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0]);
        let mvn = MultivariateNormal::new(DVector::from_vec(vec![5.0, 5.0]), pair).unwrap();
        let x = mvn.sample(&mut s);
        println!("perfect pair: expected x0 = x1, got {x:?}");
        assert!((x[0] - x[1]).abs() < 1e-12);
        let zero = MultivariateNormal::new(DVector::from_vec(vec![7.0]), DMatrix::zeros(1, 1));
        assert_eq!(zero.unwrap().sample(&mut s)[0], 7.0);
    }

    #[test]
    fn invalid_inputs_rejected() {
        let m2 = DVector::zeros(2);
        // Indefinite: eigenvalues 3 and −1.
        let e = MultivariateNormal::new(
            m2.clone(),
            DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]),
        )
        .unwrap_err();
        println!("indefinite: {e}");
        match e {
            StatsError::NotPositiveSemiDefinite { min_eigenvalue, .. } => {
                assert!(
                    (min_eigenvalue + 1.0).abs() < 1e-12,
                    "expected −1, got {min_eigenvalue}"
                )
            }
            other => panic!("expected NotPositiveSemiDefinite, got {other:?}"),
        }
        assert!(
            e.to_string().contains("most negative eigenvalue -1"),
            "message: {e}"
        );
        let cases: [(DVector<f64>, DMatrix<f64>, &str); 6] = [
            (DVector::zeros(2), DMatrix::zeros(2, 3), "2x3"),
            (
                DVector::zeros(3),
                DMatrix::identity(2, 2),
                "mean vector has length 3, expected 2",
            ),
            (
                DVector::from_vec(vec![0.0, f64::NAN]),
                DMatrix::identity(2, 2),
                "index 1",
            ),
            (
                DVector::zeros(2),
                DMatrix::from_row_slice(2, 2, &[1.0, 0.0, f64::INFINITY, 1.0]),
                "(1, 0)",
            ),
            (
                DVector::zeros(2),
                DMatrix::from_row_slice(2, 2, &[1.0, 0.5, 0.4, 1.0]),
                "not symmetric",
            ),
            (DVector::zeros(0), DMatrix::zeros(0, 0), "empty"),
        ];
        for (mean, cov, needle) in cases {
            let e = MultivariateNormal::new(mean, cov).unwrap_err();
            println!("expected error containing {needle:?}, got {e}");
            assert!(e.to_string().contains(needle));
        }
        // Tiny rounding asymmetry is accepted.
        let cov = DMatrix::from_row_slice(2, 2, &[1.0, 0.5, 0.5 + 1e-15, 1.0]);
        assert!(MultivariateNormal::new(m2, cov).is_ok());
    }
}
