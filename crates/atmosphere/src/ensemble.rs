//! Ensembles of log-density perturbation profiles for Monte Carlo dispersions.
//!
//! A [`PerturbationEnsemble`] holds `P ≥ 1` profiles `x_p(h_i)` on one altitude grid
//! `h_0 < … < h_{n−1}` (m, `n ≥ 2`), each the natural log of a density ratio,
//!
//! ```text
//! x_p(h) = ln(ρ_p(h) / ρ̄(h))      (Mars-GRAM: ln(DENSTOT / DENSAV))
//! ```
//!
//! Between nodes `x_p` is interpolated linearly in altitude (log-linear in density ratio);
//! outside the grid the end value is held (see [`PerturbationEnsemble::log_ratio_at`]). The
//! Mars-GRAM ensembles shipped with marsnet cover −5…150 km while the nominal table reaches
//! 200 km, so above 150 km a profile keeps its 150 km ratio.
//!
//! A dispersed table on the nominal's grid is (see [`PerturbationEnsemble::apply`])
//!
//! ```text
//! ρ'_p(h_j) = ρ_nom(h_j) · exp(x_p(h_j))
//! ```
//!
//! Statistics per altitude: mean `m_i = (1/P) Σ_p x_p(h_i)` and sample standard deviation
//! `s_i = √(Σ_p (x_p(h_i) − m_i)² / (P − 1))`.
//!
//! Readers: Mars-GRAM `Density.txt` ([`crate::ensemble_marsgram`]), compact CSV
//! ([`crate::ensemble_csv`]), embedded tables ([`crate::dispersion_embedded`]).

use crate::error::AtmosphereError;
use crate::grid::Grid;
use crate::interp::interpolate_hold;
use crate::rows::Rows;
use crate::table::DensityTable;

/// Origin name used for ensembles built from in-memory vectors.
pub const IN_MEMORY_ENSEMBLE_ORIGIN: &str = "in-memory ensemble";

/// Log-density perturbation profiles `ln(ρ/ρ̄)` on a common altitude grid.
#[derive(Debug, Clone, PartialEq)]
pub struct PerturbationEnsemble {
    origin: String,
    altitudes_m: Vec<f64>,
    grid: Grid,
    /// Profile-major: profile `p` is `log_ratios[p·n .. (p+1)·n]`.
    log_ratios: Vec<f64>,
    profiles: usize,
}

impl PerturbationEnsemble {
    /// Builds an ensemble from an altitude grid (m) and one log-ratio vector per profile.
    ///
    /// Requires at least 2 finite, strictly increasing altitudes, at least 1 profile, every
    /// profile as long as the grid and finite values. Errors name the profile index.
    pub fn new(altitudes_m: Vec<f64>, profiles: Vec<Vec<f64>>) -> Result<Self, AtmosphereError> {
        let n = altitudes_m.len();
        let count = profiles.len();
        let mut flat = Vec::with_capacity(n * count);
        for (p, values) in profiles.iter().enumerate() {
            if values.len() != n {
                return Err(AtmosphereError::ProfileLength {
                    origin: IN_MEMORY_ENSEMBLE_ORIGIN.to_owned(),
                    location: format!("profile index {p}"),
                    profile: p,
                    rows: values.len(),
                    expected: n,
                });
            }
            flat.extend_from_slice(values);
        }
        Self::build(
            &Rows::in_memory(IN_MEMORY_ENSEMBLE_ORIGIN),
            altitudes_m,
            flat,
            count,
        )
    }

    /// Validating constructor shared by all readers; `log_ratios` is profile-major with
    /// `profiles · altitudes_m.len()` entries. Errors name rows by `rows` (file lines or
    /// indices).
    pub(crate) fn build(
        rows: &Rows<'_>,
        altitudes_m: Vec<f64>,
        log_ratios: Vec<f64>,
        profiles: usize,
    ) -> Result<Self, AtmosphereError> {
        let origin = rows.origin;
        let n = altitudes_m.len();
        if n < 2 {
            return Err(AtmosphereError::TooFewRows {
                origin: origin.to_owned(),
                rows: n,
            });
        }
        if profiles == 0 {
            return Err(AtmosphereError::TooFewProfiles {
                origin: origin.to_owned(),
                operation: "a perturbation ensemble",
                needed: 1,
                found: 0,
            });
        }
        debug_assert_eq!(log_ratios.len(), n * profiles);
        for (i, &h) in altitudes_m.iter().enumerate() {
            if !h.is_finite() {
                return Err(rows.non_finite(i, "altitude_m", h));
            }
            rows.check_increasing(&altitudes_m, i)?;
        }
        if let Some(k) = log_ratios.iter().position(|v| !v.is_finite()) {
            let (profile, row) = (k / n, k % n);
            let location = match rows.lines {
                Some(_) => format!("{}, profile {profile}", rows.location(row)),
                None => format!("profile index {profile}, row index {row}"),
            };
            return Err(AtmosphereError::NonFinite {
                origin: origin.to_owned(),
                location,
                column: "log_ratio",
                value: log_ratios[k],
            });
        }
        let grid = Grid::detect(&altitudes_m);
        Ok(Self {
            origin: origin.to_owned(),
            altitudes_m,
            grid,
            log_ratios,
            profiles,
        })
    }

    /// All profiles of `parts`, in order, in one ensemble. Every part must have the same
    /// altitude grid (exactly); the origin is the parts' origins joined by ` + `.
    pub fn concat(parts: &[Self]) -> Result<Self, AtmosphereError> {
        let Some(first) = parts.first() else {
            return Err(AtmosphereError::TooFewProfiles {
                origin: "concatenation of no ensembles".to_owned(),
                operation: "PerturbationEnsemble::concat",
                needed: 1,
                found: 0,
            });
        };
        let origin = parts
            .iter()
            .map(|e| e.origin.as_str())
            .collect::<Vec<_>>()
            .join(" + ");
        let mut log_ratios = Vec::with_capacity(parts.iter().map(|e| e.log_ratios.len()).sum());
        let mut profiles = 0;
        for (k, part) in parts.iter().enumerate() {
            if part.altitudes_m.len() != first.altitudes_m.len() {
                return Err(AtmosphereError::ProfileLength {
                    origin: part.origin.clone(),
                    location: format!("ensemble {k} of the concatenation"),
                    profile: profiles,
                    rows: part.altitudes_m.len(),
                    expected: first.altitudes_m.len(),
                });
            }
            let mismatch = part
                .altitudes_m
                .iter()
                .zip(&first.altitudes_m)
                .position(|(a, b)| a != b);
            if let Some(row) = mismatch {
                return Err(AtmosphereError::ProfileGrid {
                    origin: part.origin.clone(),
                    location: format!("ensemble {k} of the concatenation"),
                    profile: profiles,
                    row,
                    altitude_m: part.altitudes_m[row],
                    expected_m: first.altitudes_m[row],
                });
            }
            log_ratios.extend_from_slice(&part.log_ratios);
            profiles += part.profiles;
        }
        Self::build(
            &Rows::in_memory(&origin),
            first.altitudes_m.clone(),
            log_ratios,
            profiles,
        )
    }

    /// Where the ensemble came from (file name, `embedded:<name>`, …).
    pub fn origin(&self) -> &str {
        &self.origin
    }

    /// Number of profiles (at least 1).
    pub fn profiles(&self) -> usize {
        self.profiles
    }

    /// The common altitude grid, m (strictly increasing, at least 2 nodes).
    pub fn altitudes_m(&self) -> &[f64] {
        &self.altitudes_m
    }

    /// `x_p(h_i)` at the grid nodes for profile `p`.
    ///
    /// # Panics
    /// If `profile ≥ self.profiles()` (use [`Self::apply`] for a checked index).
    pub fn log_ratio(&self, profile: usize) -> &[f64] {
        let n = self.altitudes_m.len();
        &self.log_ratios[profile * n..(profile + 1) * n]
    }

    /// `x_p(h)`: linear in altitude between nodes; at or beyond the ends of the grid the end
    /// value is held (below −5 km the −5 km value, above 150 km the 150 km value for the shipped
    /// Mars-GRAM ensembles). NaN altitude gives NaN.
    ///
    /// # Panics
    /// If `profile ≥ self.profiles()`.
    pub fn log_ratio_at(&self, profile: usize, altitude_m: f64) -> f64 {
        interpolate_hold(
            &self.altitudes_m,
            self.grid,
            self.log_ratio(profile),
            altitude_m,
        )
    }

    /// Per-altitude mean and sample standard deviation (divisor `P − 1`) of `x` over the
    /// profiles. With a single profile the standard deviations are NaN.
    pub fn mean_std_log_ratio(&self) -> (Vec<f64>, Vec<f64>) {
        let n = self.altitudes_m.len();
        let count = self.profiles as f64;
        let mut mean = vec![0.0; n];
        for p in 0..self.profiles {
            for (m, x) in mean.iter_mut().zip(self.log_ratio(p)) {
                *m += x;
            }
        }
        mean.iter_mut().for_each(|m| *m /= count);
        let mut var = vec![0.0; n];
        for p in 0..self.profiles {
            for ((v, x), m) in var.iter_mut().zip(self.log_ratio(p)).zip(&mean) {
                *v += (x - m) * (x - m);
            }
        }
        let std = var.iter().map(|v| (v / (count - 1.0)).sqrt()).collect();
        (mean, std)
    }

    /// The nominal table dispersed by profile `p`: `ρ'(h_j) = ρ_nom(h_j) · exp(x_p(h_j))` at every
    /// node `h_j` of `nominal` (same grid, temperatures and range policy; see
    /// [`DensityTable::scaled_by`]). Allocates only the new table.
    pub fn apply(
        &self,
        profile: usize,
        nominal: &DensityTable,
    ) -> Result<DensityTable, AtmosphereError> {
        if profile >= self.profiles {
            return Err(AtmosphereError::ProfileIndex {
                origin: self.origin.clone(),
                profile,
                profiles: self.profiles,
            });
        }
        let values = self.log_ratio(profile);
        nominal.scaled_by(|h| interpolate_hold(&self.altitudes_m, self.grid, values, h).exp())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::embedded::MARSGRAM2010_NOMINAL;
    use crate::model::Atmosphere;
    use crate::policy::RangePolicy;
    use crate::test_support::assert_contains;

    fn small() -> PerturbationEnsemble {
        PerturbationEnsemble::new(
            vec![0.0, 1000.0, 2000.0],
            vec![vec![0.1, -0.2, 0.3], vec![0.3, 0.0, -0.1]],
        )
        .unwrap_or_else(|e| panic!("{e}"))
    }

    fn err_msg(r: Result<PerturbationEnsemble, AtmosphereError>) -> String {
        match r {
            Ok(e) => panic!("expected an error, got {e:?}"),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn accessors_interpolation_and_statistics() {
        let e = small();
        assert_eq!(
            e.profiles(),
            2,
            "profiles: expected 2, got {}",
            e.profiles()
        );
        assert_eq!(e.log_ratio(1), &[0.3, 0.0, -0.1], "profile 1");
        for (h, expected) in [(-50.0, 0.1), (500.0, -0.05), (1000.0, -0.2), (9e9, 0.3)] {
            let got = e.log_ratio_at(0, h);
            assert!(
                (got - expected).abs() < 1e-15,
                "x_0({h}): expected {expected}, got {got}"
            );
        }
        let (mean, std) = e.mean_std_log_ratio();
        let expected_mean = [0.2, -0.1, 0.1];
        let expected_std = [0.2 / 2f64.sqrt(), 0.2 / 2f64.sqrt(), 0.4 / 2f64.sqrt()];
        for i in 0..3 {
            assert!(
                (mean[i] - expected_mean[i]).abs() < 1e-15
                    && (std[i] - expected_std[i]).abs() < 1e-15,
                "node {i}: expected mean {} std {}, got mean {} std {}",
                expected_mean[i],
                expected_std[i],
                mean[i],
                std[i]
            );
        }
    }

    #[test]
    fn construction_and_concat_errors() {
        let msg = err_msg(PerturbationEnsemble::new(vec![0.0, 1.0], vec![vec![0.0]]));
        assert_contains(&msg, &["profile index 0", "1 altitudes", "profile 0 has 2"]);
        let msg = err_msg(PerturbationEnsemble::new(vec![0.0, 1.0], vec![]));
        assert_contains(&msg, &["at least 1 profiles", "found 0"]);
        let msg = err_msg(PerturbationEnsemble::new(
            vec![0.0, 1.0],
            vec![vec![0.0, f64::NAN]],
        ));
        assert_contains(&msg, &["profile index 0, row index 1", "NaN"]);
        let msg = err_msg(PerturbationEnsemble::new(
            vec![1.0, 1.0],
            vec![vec![0.0, 0.0]],
        ));
        assert_contains(&msg, &["row index 1", "strictly increasing"]);

        let both =
            PerturbationEnsemble::concat(&[small(), small()]).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            both.profiles(),
            4,
            "concat profiles: expected 4, got {}",
            both.profiles()
        );
        assert_eq!(both.log_ratio(3), small().log_ratio(1), "concat order");
        assert_contains(both.origin(), &["in-memory ensemble + in-memory ensemble"]);
        let other = PerturbationEnsemble::new(vec![0.0, 1000.0, 2500.0], vec![vec![0.0; 3]])
            .unwrap_or_else(|e| panic!("{e}"));
        let msg = err_msg(PerturbationEnsemble::concat(&[small(), other]));
        assert_contains(&msg, &["ensemble 1", "2500 m at row 2", "2000 m"]);
        let short = PerturbationEnsemble::new(vec![0.0, 1000.0], vec![vec![0.0; 2]])
            .unwrap_or_else(|e| panic!("{e}"));
        let msg = err_msg(PerturbationEnsemble::concat(&[small(), short]));
        assert_contains(&msg, &["ensemble 1", "2 altitudes", "has 3"]);
        let msg = err_msg(PerturbationEnsemble::concat(&[]));
        assert_contains(&msg, &["at least 1"]);
    }

    #[test]
    fn apply_scales_nodes_holds_above_the_grid_and_checks_the_index() {
        let nominal = DensityTable::embedded(MARSGRAM2010_NOMINAL, RangePolicy::default())
            .unwrap_or_else(|e| panic!("{e}"));
        let e = small();
        let d = e.apply(1, &nominal).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(d.altitudes_m(), nominal.altitudes_m(), "grid changed");
        for (h, ratio) in [
            (0.0, 0.3f64.exp()),
            (1000.0, 1.0),
            (2000.0, (-0.1f64).exp()),
        ] {
            let (nom, got) = (
                nominal.density_kg_m3(h).unwrap_or_else(|e| panic!("{e}")),
                d.density_kg_m3(h).unwrap_or_else(|e| panic!("{e}")),
            );
            let expected = nom * ratio;
            assert!(
                ((got - expected) / expected).abs() < 1e-15,
                "rho'({h} m): expected {expected}, got {got}"
            );
        }
        // Above the ensemble's top (2 km here) the top ratio is held up to 200 km.
        for h in [2500.0, 150_000.0, 200_000.0] {
            let nom = nominal.density_kg_m3(h).unwrap_or_else(|e| panic!("{e}"));
            let got = d.density_kg_m3(h).unwrap_or_else(|e| panic!("{e}"));
            let expected = nom * (-0.1f64).exp();
            assert!(
                ((got - expected) / expected).abs() < 1e-14,
                "rho'({h} m) held: expected {expected}, got {got}"
            );
        }
        match e.apply(2, &nominal) {
            Ok(t) => panic!("expected an index error, got {t:?}"),
            Err(err) => assert_contains(
                &err.to_string(),
                &["profile index 2", "2 profiles", "in-memory ensemble"],
            ),
        }
    }
}
