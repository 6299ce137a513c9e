//! Karhunen–Loève (principal-component) model of log-density perturbations.
//!
//! Fitted to a [`PerturbationEnsemble`] of `P ≥ 2` profiles `x_p(h_i)`, `i = 0 … n−1`:
//!
//! ```text
//! m_i   = (1/P) Σ_p x_p(h_i)                                 mean
//! s_i   = √(Σ_p (x_p(h_i) − m_i)² / (P − 1))                  sample standard deviation
//! z_p,i = (x_p(h_i) − m_i) / c_i                             c_i = s_i  (KlBasis::Correlation)
//!                                                            c_i = 1    (KlBasis::Covariance)
//! C     = Zᵀ Z / (P − 1)                                     n × n sample covariance of z
//! C φ_k = λ_k φ_k,  λ_0 ≥ λ_1 ≥ … ≥ 0,  |φ_k| = 1             symmetric eigen-decomposition
//! x(h_i) = m_i + c_i Σ_{k<K} √λ_k ξ_k φ_k,i,   ξ_k ~ N(0, 1)   synthesis
//! ```
//!
//! Eigenvalues below zero (round-off) are set to 0. `K` is the smallest count whose cumulative
//! eigenvalue sum reaches `variance_fraction · tr C` (all modes if round-off keeps the sum just
//! short of `tr C`); `tr C` is stored as the total variance and `Σ_{k<K} λ_k / tr C` as the kept
//! fraction. Each mode's sign is fixed so that its largest-magnitude component (the first one
//! on ties) is positive. A node with `s_i = 0` has `z = 0` in the correlation basis.
//!
//! **Basis.** [`KlModel::fit`] uses the correlation basis (`c_i = s_i`): every altitude weighs
//! equally in `tr C = n`, so the kept fraction bounds the lost variance at every altitude on
//! average. In the covariance basis (`c_i = 1`) `tr C = Σ s_i²` is dominated by the thermosphere
//! (`s ≈ 0.4` at 100–150 km against `s ≈ 0.02` near the surface for the shipped Mars-GRAM
//! ensembles): keeping 99 % of it (62 modes) leaves only 42 % of the variance at −3 km, where
//! the correlation basis at 99 % (94 modes) keeps ≥ 98 % at every altitude.
//!
//! Between nodes the synthesized profile is interpolated linearly in altitude and the end values
//! are held outside the grid, as for [`PerturbationEnsemble::log_ratio_at`]; [`KlModel::apply`]
//! then disperses a nominal table like [`PerturbationEnsemble::apply`].

use nalgebra::{DMatrix, SymmetricEigen};
use serde::{Deserialize, Serialize};

use crate::ensemble::PerturbationEnsemble;
use crate::error::AtmosphereError;
use crate::grid::Grid;
use crate::interp::interpolate_hold;
use crate::rows::Rows;
use crate::table::DensityTable;

/// How the log perturbation is scaled before its covariance is decomposed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum KlBasis {
    /// `z = (x − m)/s`: eigen-decomposition of the correlation matrix (default of
    /// [`KlModel::fit`]).
    Correlation,
    /// `z = x − m`: eigen-decomposition of the covariance matrix.
    Covariance,
}

impl KlBasis {
    /// Serialized name (`correlation` or `covariance`), also used in the CSV format.
    pub fn name(self) -> &'static str {
        match self {
            Self::Correlation => "correlation",
            Self::Covariance => "covariance",
        }
    }
}

/// Truncated Karhunen–Loève model of `ln(ρ/ρ̄)` on an altitude grid (see
/// [module docs](crate::kl)).
#[derive(Debug, Clone, PartialEq)]
pub struct KlModel {
    origin: String,
    basis: KlBasis,
    altitudes_m: Vec<f64>,
    grid: Grid,
    mean: Vec<f64>,
    std: Vec<f64>,
    eigenvalues: Vec<f64>,
    /// Mode-major: `φ_k` is `modes[k·n .. (k+1)·n]`.
    modes: Vec<f64>,
    /// `c_i √λ_k φ_k,i`, mode-major (synthesis weights).
    loadings: Vec<f64>,
    kept_fraction: f64,
    total_variance: f64,
}

/// The parts of a model, validated by [`KlModel::from_parts`].
pub(crate) struct KlParts {
    pub(crate) basis: KlBasis,
    pub(crate) altitudes_m: Vec<f64>,
    pub(crate) mean: Vec<f64>,
    pub(crate) std: Vec<f64>,
    pub(crate) eigenvalues: Vec<f64>,
    pub(crate) modes: Vec<f64>,
    pub(crate) kept_fraction: f64,
    pub(crate) total_variance: f64,
}

impl KlModel {
    /// Fits the correlation-basis model keeping `variance_fraction ∈ (0, 1]` of `tr C`.
    pub fn fit(
        ensemble: &PerturbationEnsemble,
        variance_fraction: f64,
    ) -> Result<Self, AtmosphereError> {
        Self::fit_with_basis(ensemble, variance_fraction, KlBasis::Correlation)
    }

    /// Fits the model in the given basis keeping `variance_fraction ∈ (0, 1]` of `tr C`.
    pub fn fit_with_basis(
        ensemble: &PerturbationEnsemble,
        variance_fraction: f64,
        basis: KlBasis,
    ) -> Result<Self, AtmosphereError> {
        if !(variance_fraction.is_finite() && variance_fraction > 0.0 && variance_fraction <= 1.0) {
            return Err(AtmosphereError::InvalidVarianceFraction {
                value: variance_fraction,
            });
        }
        let count = ensemble.profiles();
        if count < 2 {
            return Err(AtmosphereError::TooFewProfiles {
                origin: ensemble.origin().to_owned(),
                operation: "a Karhunen-Loeve fit",
                needed: 2,
                found: count,
            });
        }
        let n = ensemble.altitudes_m().len();
        let (mean, std) = ensemble.mean_std_log_ratio();
        let scale = scale_vector(basis, &std);
        let z = DMatrix::from_fn(count, n, |p, i| {
            if scale[i] == 0.0 {
                0.0
            } else {
                (ensemble.log_ratio(p)[i] - mean[i]) / scale[i]
            }
        });
        let mut cov = z.transpose() * &z / (count as f64 - 1.0);
        cov = (&cov + cov.transpose()) * 0.5;
        let total_variance = cov.trace();
        let eigen = SymmetricEigen::new(cov);

        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| eigen.eigenvalues[b].total_cmp(&eigen.eigenvalues[a]));
        let sorted: Vec<f64> = order
            .iter()
            .map(|&k| eigen.eigenvalues[k].max(0.0))
            .collect();
        let target = variance_fraction * total_variance;
        let mut cumulative = 0.0;
        let mut kept = n;
        for (k, &lambda) in sorted.iter().enumerate() {
            if cumulative >= target {
                kept = k;
                break;
            }
            cumulative += lambda;
        }
        let mut modes = Vec::with_capacity(kept * n);
        for &k in &order[..kept] {
            let column = eigen.eigenvectors.column(k);
            let norm = column.norm();
            let mut peak = 0;
            for i in 1..n {
                if column[i].abs() > column[peak].abs() {
                    peak = i;
                }
            }
            let sign = if column[peak] < 0.0 { -1.0 } else { 1.0 };
            modes.extend(column.iter().map(|v| sign * v / norm));
        }
        let kept_fraction = if total_variance > 0.0 {
            cumulative / total_variance
        } else {
            1.0
        };
        Self::from_parts(
            &Rows::in_memory(ensemble.origin()),
            KlParts {
                basis,
                altitudes_m: ensemble.altitudes_m().to_vec(),
                mean,
                std,
                eigenvalues: sorted[..kept].to_vec(),
                modes,
                kept_fraction,
                total_variance,
            },
        )
    }

    /// Validating constructor shared by the fit and the CSV reader; grid errors name rows by
    /// `rows` (file lines or indices).
    pub(crate) fn from_parts(rows: &Rows<'_>, parts: KlParts) -> Result<Self, AtmosphereError> {
        let origin = rows.origin;
        let n = parts.altitudes_m.len();
        let kept = parts.eigenvalues.len();
        // Reuses the ensemble's grid checks (>= 2 finite, strictly increasing altitudes).
        PerturbationEnsemble::build(rows, parts.altitudes_m.clone(), parts.mean.clone(), 1)?;
        let length = |argument: &'static str, expected: usize, found: usize| {
            if expected == found {
                Ok(())
            } else {
                Err(AtmosphereError::KlLength {
                    origin: origin.to_owned(),
                    argument,
                    expected,
                    found,
                })
            }
        };
        length("std_log_ratio", n, parts.std.len())?;
        length("modes", kept * n, parts.modes.len())?;
        let invalid = |what: &'static str, index: usize, value: f64| AtmosphereError::KlValue {
            origin: origin.to_owned(),
            what,
            index,
            value,
        };
        if let Some(i) = parts.std.iter().position(|v| !(v.is_finite() && *v >= 0.0)) {
            return Err(invalid("std_log_ratio", i, parts.std[i]));
        }
        if let Some(k) = parts
            .eigenvalues
            .iter()
            .position(|v| !(v.is_finite() && *v >= 0.0))
        {
            return Err(invalid("eigenvalue", k, parts.eigenvalues[k]));
        }
        if let Some(j) = parts.modes.iter().position(|v| !v.is_finite()) {
            return Err(invalid("mode component", j, parts.modes[j]));
        }
        let scale = scale_vector(parts.basis, &parts.std);
        let mut loadings = Vec::with_capacity(kept * n);
        for (k, lambda) in parts.eigenvalues.iter().enumerate() {
            let root = lambda.sqrt();
            let mode = &parts.modes[k * n..(k + 1) * n];
            loadings.extend(mode.iter().zip(&scale).map(|(phi, c)| c * root * phi));
        }
        Ok(Self {
            origin: origin.to_owned(),
            basis: parts.basis,
            grid: Grid::detect(&parts.altitudes_m),
            altitudes_m: parts.altitudes_m,
            mean: parts.mean,
            std: parts.std,
            eigenvalues: parts.eigenvalues,
            modes: parts.modes,
            loadings,
            kept_fraction: parts.kept_fraction,
            total_variance: parts.total_variance,
        })
    }

    /// Where the model came from (the fitted ensemble's origin, a file, `embedded:<name>`).
    pub fn origin(&self) -> &str {
        &self.origin
    }

    /// The basis the model was fitted in.
    pub fn basis(&self) -> KlBasis {
        self.basis
    }

    /// Number of kept modes `K` (the length `xi` must have).
    pub fn modes(&self) -> usize {
        self.eigenvalues.len()
    }

    /// Altitude grid, m.
    pub fn altitudes_m(&self) -> &[f64] {
        &self.altitudes_m
    }

    /// Ensemble mean `m_i` of the log ratio per altitude.
    pub fn mean_log_ratio(&self) -> &[f64] {
        &self.mean
    }

    /// Ensemble sample standard deviation `s_i` of the log ratio per altitude.
    pub fn std_log_ratio(&self) -> &[f64] {
        &self.std
    }

    /// Standard deviation of the synthesized log ratio per altitude,
    /// `√(Σ_k c_i² λ_k φ_k,i²)` (≤ `s_i`; equal when all modes are kept).
    pub fn model_std_log_ratio(&self) -> Vec<f64> {
        let n = self.altitudes_m.len();
        (0..n)
            .map(|i| {
                (0..self.modes())
                    .map(|k| self.loadings[k * n + i].powi(2))
                    .sum::<f64>()
                    .sqrt()
            })
            .collect()
    }

    /// Kept eigenvalues `λ_k`, decreasing.
    pub fn eigenvalues(&self) -> &[f64] {
        &self.eigenvalues
    }

    /// Mode `φ_k` (unit norm) at the grid nodes.
    ///
    /// # Panics
    /// If `k ≥ self.modes()`.
    pub fn mode(&self, k: usize) -> &[f64] {
        let n = self.altitudes_m.len();
        &self.modes[k * n..(k + 1) * n]
    }

    /// `Σ_{k<K} λ_k / tr C` (≥ the requested fraction).
    pub fn kept_fraction(&self) -> f64 {
        self.kept_fraction
    }

    /// `tr C`, the total variance of `z` (the number of nodes with `s_i > 0` in the correlation
    /// basis, `Σ s_i²` in the covariance basis).
    pub fn total_variance(&self) -> f64 {
        self.total_variance
    }

    /// Writes `x(h_i) = m_i + c_i Σ_k √λ_k ξ_k φ_k,i` into `out` (length = altitudes). `xi` must
    /// have [`Self::modes`] entries (standard-normal draws); either length wrong is an error.
    /// Does not allocate.
    pub fn synthesize_log_ratio_into(
        &self,
        xi: &[f64],
        out: &mut [f64],
    ) -> Result<(), AtmosphereError> {
        let n = self.altitudes_m.len();
        self.check_length("xi", self.modes(), xi.len())?;
        self.check_length("out", n, out.len())?;
        out.copy_from_slice(&self.mean);
        for (k, &x) in xi.iter().enumerate() {
            let loading = &self.loadings[k * n..(k + 1) * n];
            for (o, l) in out.iter_mut().zip(loading) {
                *o += x * l;
            }
        }
        Ok(())
    }

    /// The coordinates `ξ_k = φ_k · z / √λ_k` of a log-ratio profile on the grid, with
    /// `z_i = (x_i − m_i)/c_i` (0 where `c_i = 0`); `ξ_k = 0` where `λ_k = 0`. For a profile of
    /// the fitted ensemble and all modes kept, synthesizing `ξ` gives the profile back.
    pub fn project_log_ratio(&self, log_ratio: &[f64]) -> Result<Vec<f64>, AtmosphereError> {
        let n = self.altitudes_m.len();
        self.check_length("log_ratio", n, log_ratio.len())?;
        let scale = scale_vector(self.basis, &self.std);
        let z: Vec<f64> = (0..n)
            .map(|i| {
                if scale[i] == 0.0 {
                    0.0
                } else {
                    (log_ratio[i] - self.mean[i]) / scale[i]
                }
            })
            .collect();
        Ok((0..self.modes())
            .map(|k| {
                let lambda = self.eigenvalues[k];
                if lambda > 0.0 {
                    self.mode(k).iter().zip(&z).map(|(p, v)| p * v).sum::<f64>() / lambda.sqrt()
                } else {
                    0.0
                }
            })
            .collect())
    }

    /// The nominal table dispersed by the profile synthesized from `xi`:
    /// `ρ'(h_j) = ρ_nom(h_j) · exp(x(h_j))` at every node of `nominal`, `x` interpolated linearly
    /// between the model's nodes and held outside them. Allocates the synthesized profile (one
    /// value per model altitude) and the new table.
    pub fn apply(
        &self,
        xi: &[f64],
        nominal: &DensityTable,
    ) -> Result<DensityTable, AtmosphereError> {
        let mut profile = vec![0.0; self.altitudes_m.len()];
        self.synthesize_log_ratio_into(xi, &mut profile)?;
        nominal.scaled_by(|h| interpolate_hold(&self.altitudes_m, self.grid, &profile, h).exp())
    }

    fn check_length(
        &self,
        argument: &'static str,
        expected: usize,
        found: usize,
    ) -> Result<(), AtmosphereError> {
        if expected == found {
            Ok(())
        } else {
            Err(AtmosphereError::KlLength {
                origin: self.origin.clone(),
                argument,
                expected,
                found,
            })
        }
    }
}

/// `c_i` of the basis.
fn scale_vector(basis: KlBasis, std: &[f64]) -> Vec<f64> {
    match basis {
        KlBasis::Correlation => std.to_vec(),
        KlBasis::Covariance => vec![1.0; std.len()],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::embedded::MARSGRAM2010_NOMINAL;
    use crate::model::Atmosphere;
    use crate::policy::RangePolicy;
    use crate::test_support::five_profiles;

    fn ensemble() -> PerturbationEnsemble {
        PerturbationEnsemble::new(vec![0.0, 1000.0, 2000.0, 3000.0], five_profiles())
            .unwrap_or_else(|e| panic!("{e}"))
    }

    fn fit(fraction: f64, basis: KlBasis) -> KlModel {
        KlModel::fit_with_basis(&ensemble(), fraction, basis).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn full_model_reproduces_profiles_and_modes_are_orthonormal() {
        for basis in [KlBasis::Correlation, KlBasis::Covariance] {
            let m = fit(1.0, basis);
            assert!(
                m.modes() <= 4,
                "{basis:?}: at most 4 modes, got {}",
                m.modes()
            );
            for w in m.eigenvalues().windows(2) {
                assert!(w[0] >= w[1], "{basis:?}: eigenvalues not decreasing: {w:?}");
            }
            for j in 0..m.modes() {
                for k in 0..m.modes() {
                    let dot: f64 = m.mode(j).iter().zip(m.mode(k)).map(|(a, b)| a * b).sum();
                    let expected = if j == k { 1.0 } else { 0.0 };
                    assert!(
                        (dot - expected).abs() < 1e-12,
                        "{basis:?}: phi_{j}.phi_{k}: expected {expected}, got {dot}"
                    );
                }
                let peak = m
                    .mode(j)
                    .iter()
                    .copied()
                    .fold(0.0f64, |a, v| if v.abs() > a.abs() { v } else { a });
                assert!(
                    peak > 0.0,
                    "{basis:?}: mode {j} largest component {peak} < 0"
                );
            }
            let e = ensemble();
            let mut out = vec![0.0; 4];
            for p in 0..e.profiles() {
                let xi = m
                    .project_log_ratio(e.log_ratio(p))
                    .unwrap_or_else(|err| panic!("{err}"));
                m.synthesize_log_ratio_into(&xi, &mut out)
                    .unwrap_or_else(|err| panic!("{err}"));
                for (i, (got, want)) in out.iter().zip(e.log_ratio(p)).enumerate() {
                    assert!(
                        (got - want).abs() < 1e-12,
                        "{basis:?} profile {p} node {i}: expected {want}, got {got}"
                    );
                }
            }
            let (_, std) = e.mean_std_log_ratio();
            for (i, (got, want)) in m.model_std_log_ratio().iter().zip(&std).enumerate() {
                assert!(
                    (got - want).abs() < 1e-12,
                    "{basis:?} model std at node {i}: expected {want}, got {got}"
                );
            }
        }
        let m = fit(1.0, KlBasis::Correlation);
        let trace = m.total_variance();
        assert!(
            (trace - 4.0).abs() < 1e-12,
            "correlation trace: expected 4, got {trace}"
        );
    }

    #[test]
    fn truncation_keeps_the_smallest_sufficient_count() {
        let full = fit(1.0, KlBasis::Covariance);
        let lambdas = full.eigenvalues();
        let trace = full.total_variance();
        let first = lambdas[0] / trace;
        let m = fit(first * 0.999, KlBasis::Covariance);
        assert_eq!(
            m.modes(),
            1,
            "fraction just below lambda_1/tr: expected 1 mode, got {}",
            m.modes()
        );
        assert!(
            (m.kept_fraction() - first).abs() < 1e-12,
            "kept fraction: expected {first}, got {}",
            m.kept_fraction()
        );
        let m = fit((first * 1.001).min(1.0), KlBasis::Covariance);
        assert_eq!(
            m.modes(),
            2,
            "fraction just above lambda_1/tr: expected 2 modes, got {}",
            m.modes()
        );
        for bad in [0.0, -0.1, 1.0 + 1e-12, f64::NAN] {
            match KlModel::fit(&ensemble(), bad) {
                Ok(m) => panic!("fraction {bad}: expected an error, got {m:?}"),
                Err(e) => assert!(
                    e.to_string().contains("(0, 1]"),
                    "fraction {bad}: unexpected message {e}"
                ),
            }
        }
        let one = PerturbationEnsemble::new(vec![0.0, 1.0], vec![vec![0.0, 0.0]])
            .unwrap_or_else(|e| panic!("{e}"));
        match KlModel::fit(&one, 0.9) {
            Ok(m) => panic!("one profile: expected an error, got {m:?}"),
            Err(e) => assert!(
                e.to_string().contains("at least 2 profiles, found 1"),
                "one profile: unexpected message {e}"
            ),
        }
    }

    #[test]
    fn synthesis_and_apply_check_lengths_and_scale_the_nominal() {
        let m = fit(1.0, KlBasis::Correlation);
        let mut out = vec![0.0; 4];
        let xi = vec![0.0; m.modes()];
        m.synthesize_log_ratio_into(&xi, &mut out)
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(out, m.mean_log_ratio(), "xi = 0 must give the mean");
        for (xi_len, out_len, needle) in [(m.modes() + 1, 4, "`xi`"), (m.modes(), 3, "`out`")] {
            let mut out = vec![0.0; out_len];
            match m.synthesize_log_ratio_into(&vec![0.0; xi_len], &mut out) {
                Ok(()) => panic!("expected a length error for {needle}"),
                Err(e) => assert!(e.to_string().contains(needle), "{needle}: got {e}"),
            }
        }
        let nominal = DensityTable::embedded(MARSGRAM2010_NOMINAL, RangePolicy::default())
            .unwrap_or_else(|e| panic!("{e}"));
        let xi: Vec<f64> = (0..m.modes()).map(|k| 0.5 - k as f64 * 0.3).collect();
        m.synthesize_log_ratio_into(&xi, &mut out)
            .unwrap_or_else(|e| panic!("{e}"));
        let d = m.apply(&xi, &nominal).unwrap_or_else(|e| panic!("{e}"));
        for (h, x) in [
            (0.0, out[0]),
            (2000.0, out[2]),
            (3000.0, out[3]),
            (200_000.0, out[3]),
        ] {
            let nom = nominal.density_kg_m3(h).unwrap_or_else(|e| panic!("{e}"));
            let got = d.density_kg_m3(h).unwrap_or_else(|e| panic!("{e}"));
            let expected = nom * x.exp();
            assert!(
                ((got - expected) / expected).abs() < 1e-14,
                "rho'({h} m): expected {expected}, got {got}"
            );
        }
        match m.apply(&[1.0], &nominal) {
            Ok(t) => panic!("expected a length error, got {t:?}"),
            Err(e) => assert!(e.to_string().contains("`xi` has length 1"), "got {e}"),
        }
    }
}
