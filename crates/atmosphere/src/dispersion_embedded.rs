//! Density-dispersion tables compiled into the binary.
//!
//! * `marsgram2010-mc200-lat00n`, `marsgram2010-mc200-lat20n` — [`PerturbationEnsemble`]s of
//!   200 Mars-GRAM 2010 Monte Carlo profiles each (0° N and 20° N), `ln(DENSTOT/DENSAV)` on
//!   156 altitudes −5…150 km in 1 km steps, from AMAT (A. P. Girija) `atmdata/Mars/LAT00N.txt`
//!   and `LAT20N.txt`; shipped as `configs/atmospheres/<name>.csv` ([`crate::ensemble_csv`]).
//! * `marsgram2010-mc200-kl` — [`KlModel`] fitted (correlation basis, variance fraction 0.99) to
//!   both ensembles pooled (400 profiles); shipped as `configs/atmospheres/<name>.csv`
//!   ([`crate::kl_csv`]).
//!
//! Provenance and the command that derives the files are in `configs/atmospheres/README.md`.
//! Origins in error messages are `embedded:<name>`.

use crate::ensemble::PerturbationEnsemble;
use crate::error::AtmosphereError;
use crate::kl::KlModel;

/// Name of the 0° N Mars-GRAM 2010 Monte Carlo ensemble.
pub const MARSGRAM2010_MC200_LAT00N: &str = "marsgram2010-mc200-lat00n";
/// Name of the 20° N Mars-GRAM 2010 Monte Carlo ensemble.
pub const MARSGRAM2010_MC200_LAT20N: &str = "marsgram2010-mc200-lat20n";
/// Name of the Karhunen–Loève model of both ensembles pooled.
pub const MARSGRAM2010_MC200_KL: &str = "marsgram2010-mc200-kl";

const LAT00N_CSV: &str = include_str!("../../../configs/atmospheres/marsgram2010-mc200-lat00n.csv");
const LAT20N_CSV: &str = include_str!("../../../configs/atmospheres/marsgram2010-mc200-lat20n.csv");
const KL_CSV: &str = include_str!("../../../configs/atmospheres/marsgram2010-mc200-kl.csv");

const ENSEMBLES: &[&str] = &[MARSGRAM2010_MC200_LAT00N, MARSGRAM2010_MC200_LAT20N];
const KL_MODELS: &[&str] = &[MARSGRAM2010_MC200_KL];

/// Names accepted by [`PerturbationEnsemble::embedded`].
pub fn ensemble_names() -> &'static [&'static str] {
    ENSEMBLES
}

/// Names accepted by [`KlModel::embedded`].
pub fn kl_model_names() -> &'static [&'static str] {
    KL_MODELS
}

fn unknown(name: &str, allowed: &[&str]) -> AtmosphereError {
    AtmosphereError::UnknownEmbedded {
        name: name.to_owned(),
        allowed: allowed.join(", "),
    }
}

impl PerturbationEnsemble {
    /// An embedded ensemble by name (see [`ensemble_names`]).
    pub fn embedded(name: &str) -> Result<Self, AtmosphereError> {
        let text = match name {
            MARSGRAM2010_MC200_LAT00N => LAT00N_CSV,
            MARSGRAM2010_MC200_LAT20N => LAT20N_CSV,
            _ => return Err(unknown(name, ENSEMBLES)),
        };
        Self::from_csv_str(text, &format!("embedded:{name}"))
    }
}

impl KlModel {
    /// An embedded model by name (see [`kl_model_names`]).
    pub fn embedded(name: &str) -> Result<Self, AtmosphereError> {
        let text = match name {
            MARSGRAM2010_MC200_KL => KL_CSV,
            _ => return Err(unknown(name, KL_MODELS)),
        };
        Self::from_csv_str(text, &format!("embedded:{name}"))
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::embedded::MARSGRAM2010_NOMINAL;
    use crate::kl::KlBasis;
    use crate::model::Atmosphere;
    use crate::policy::RangePolicy;
    use crate::table::DensityTable;

    /// Modes the shipped model keeps (variance fraction 0.99, correlation basis).
    const SHIPPED_MODES: usize = 94;

    fn pooled() -> PerturbationEnsemble {
        let parts: Vec<_> = ensemble_names()
            .iter()
            .map(|n| PerturbationEnsemble::embedded(n).unwrap())
            .collect();
        PerturbationEnsemble::concat(&parts).unwrap()
    }

    /// Per-node standard deviations and correlation matrix (row-major) of equal-length samples.
    fn std_and_correlation(samples: &[&[f64]]) -> (Vec<f64>, Vec<f64>) {
        let n = samples[0].len();
        let count = samples.len() as f64;
        let mut mean = vec![0.0; n];
        for s in samples {
            mean.iter_mut().zip(*s).for_each(|(m, x)| *m += x / count);
        }
        let mut cov = vec![0.0; n * n];
        let mut d = vec![0.0; n];
        for s in samples {
            d.iter_mut()
                .zip(*s)
                .zip(&mean)
                .for_each(|((d, x), m)| *d = x - m);
            for i in 0..n {
                let row = &mut cov[i * n..i * n + i + 1];
                row.iter_mut().zip(&d).for_each(|(c, dj)| *c += d[i] * dj);
            }
        }
        let std: Vec<f64> = (0..n)
            .map(|i| (cov[i * n + i] / (count - 1.0)).sqrt())
            .collect();
        let mut corr = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..=i {
                let r = cov[i * n + j] / (count - 1.0) / (std[i] * std[j]);
                corr[i * n + j] = r;
                corr[j * n + i] = r;
            }
        }
        (std, corr)
    }

    /// splitmix64 (Steele, Lea & Flood 2014) with Box–Muller normals.
    struct Normals {
        state: u64,
        spare: Option<f64>,
    }

    impl Normals {
        fn uniform(&mut self) -> f64 {
            self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.state;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^= z >> 31;
            // (0, 1]: never 0, so ln(u) is finite.
            ((z >> 11) as f64 + 1.0) * (1.0 / (1u64 << 53) as f64)
        }

        fn next(&mut self) -> f64 {
            if let Some(v) = self.spare.take() {
                return v;
            }
            let (u1, u2) = (self.uniform(), self.uniform());
            let r = (-2.0 * u1.ln()).sqrt();
            let t = std::f64::consts::TAU * u2;
            self.spare = Some(r * t.sin());
            r * t.cos()
        }
    }

    #[test]
    fn shipped_tables_have_the_documented_shape() {
        let expected_alts: Vec<f64> = (-5..=150).map(|k| f64::from(k) * 1000.0).collect();
        for name in ensemble_names() {
            let e = PerturbationEnsemble::embedded(name).unwrap();
            assert_eq!(
                e.profiles(),
                200,
                "{name}: expected 200 profiles, got {}",
                e.profiles()
            );
            assert_eq!(
                e.altitudes_m(),
                &expected_alts[..],
                "{name}: expected 156 altitudes -5000..150000 m, got {} from {:?} to {:?}",
                e.altitudes_m().len(),
                e.altitudes_m().first(),
                e.altitudes_m().last()
            );
            assert_eq!(e.origin(), format!("embedded:{name}"), "origin");
        }
        let kl = KlModel::embedded(MARSGRAM2010_MC200_KL).unwrap();
        assert_eq!(
            kl.modes(),
            SHIPPED_MODES,
            "KL modes: expected {SHIPPED_MODES}, got {}",
            kl.modes()
        );
        assert_eq!(kl.basis(), KlBasis::Correlation, "KL basis");
        assert_eq!(kl.altitudes_m(), &expected_alts[..], "KL altitudes");
        assert!(
            kl.kept_fraction() >= 0.99 && kl.kept_fraction() < 0.9905,
            "KL kept fraction: expected in [0.99, 0.9905), got {}",
            kl.kept_fraction()
        );
        let trace = kl.total_variance();
        assert!(
            (trace - 156.0).abs() < 1e-9,
            "KL total variance (correlation trace): expected 156, got {trace}"
        );
        for bad in ["marsgram2010-nominal", "lat00n"] {
            let e = PerturbationEnsemble::embedded(bad).unwrap_err().to_string();
            assert!(
                e.contains(bad) && e.contains(MARSGRAM2010_MC200_LAT20N),
                "expected the name and the allowed list, got: {e}"
            );
            let e = KlModel::embedded(bad).unwrap_err().to_string();
            assert!(e.contains(MARSGRAM2010_MC200_KL), "got: {e}");
        }
    }

    #[test]
    fn shipped_kl_is_the_fit_of_the_shipped_ensembles() {
        let shipped = KlModel::embedded(MARSGRAM2010_MC200_KL).unwrap();
        let fitted = KlModel::fit(&pooled(), 0.99).unwrap();
        assert_eq!(
            fitted.modes(),
            shipped.modes(),
            "modes: shipped {}, refit {}",
            shipped.modes(),
            fitted.modes()
        );
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1e-300);
        for (what, got, want) in [
            ("mean", shipped.mean_log_ratio(), fitted.mean_log_ratio()),
            ("std", shipped.std_log_ratio(), fitted.std_log_ratio()),
            ("eigenvalue", shipped.eigenvalues(), fitted.eigenvalues()),
        ] {
            for (i, (g, w)) in got.iter().zip(want).enumerate() {
                assert!(
                    (g - w).abs() <= 1e-9 * w.abs() + 1e-15,
                    "{what} {i}: refit {w}, shipped {g}"
                );
            }
        }
        // Modes with a clear eigenvalue gap are determined to round-off; compare those.
        let lambdas = fitted.eigenvalues();
        for k in 0..fitted.modes() {
            let gap = [k.checked_sub(1), Some(k + 1)]
                .into_iter()
                .flatten()
                .filter(|&j| j < lambdas.len())
                .map(|j| rel(lambdas[j], lambdas[k]))
                .fold(f64::INFINITY, f64::min);
            if gap < 1e-3 {
                continue;
            }
            let worst = shipped
                .mode(k)
                .iter()
                .zip(fitted.mode(k))
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(
                worst < 1e-6,
                "mode {k}: shipped and refit differ by {worst}"
            );
        }
    }

    #[test]
    fn apply_on_the_shipped_ensemble_scales_nodes_and_holds_above_150_km() {
        let nominal = DensityTable::embedded(MARSGRAM2010_NOMINAL, RangePolicy::default()).unwrap();
        let e = PerturbationEnsemble::embedded(MARSGRAM2010_MC200_LAT00N).unwrap();
        let p = 17;
        let d = e.apply(p, &nominal).unwrap();
        let x = e.log_ratio(p);
        for (h, ratio) in [
            (0.0, x[5].exp()),
            (80_000.0, x[85].exp()),
            (80_500.0, (0.5 * (x[85] + x[86])).exp()),
            (150_000.0, x[155].exp()),
            (160_000.0, x[155].exp()),
            (200_000.0, x[155].exp()),
        ] {
            let nom = nominal.density_kg_m3(h).unwrap();
            let (expected, got) = (nom * ratio, d.density_kg_m3(h).unwrap());
            assert!(
                ((got - expected) / expected).abs() < 1e-14,
                "profile {p}, rho'({h} m): expected {expected}, got {got}"
            );
        }
        let msg = e.apply(200, &nominal).unwrap_err().to_string();
        assert!(
            msg.contains("profile index 200") && msg.contains("200 profiles"),
            "expected an index error, got: {msg}"
        );
    }

    #[test]
    fn all_modes_reconstruct_every_pooled_profile() {
        let e = pooled();
        let m = KlModel::fit(&e, 1.0).unwrap();
        assert_eq!(
            m.modes(),
            156,
            "fraction 1: expected 156 modes, got {}",
            m.modes()
        );
        let mut out = vec![0.0; 156];
        let mut worst = (0.0, 0, 0);
        for p in 0..e.profiles() {
            let xi = m.project_log_ratio(e.log_ratio(p)).unwrap();
            m.synthesize_log_ratio_into(&xi, &mut out).unwrap();
            for (i, (got, want)) in out.iter().zip(e.log_ratio(p)).enumerate() {
                if (got - want).abs() > worst.0 {
                    worst = ((got - want).abs(), p, i);
                }
            }
        }
        assert!(
            worst.0 < 1e-9,
            "reconstruction: expected |error| < 1e-9, got {} (profile {}, node {})",
            worst.0,
            worst.1,
            worst.2
        );
    }

    #[test]
    fn shipped_kl_samples_reproduce_the_ensemble_std_and_vertical_correlation() {
        // Sampling tolerance. With N independent draws the relative error of a sample std is
        // ≈ 1/√(2N) = 0.35 % at N = 40 000 (≲ 1.6 % for the worst of 156 nodes at 4.5σ); the
        // truncated model's own std is ≥ 99 % of the ensemble's at every node (printed below),
        // so the 5 % bound has ample margin. A sample correlation's error is ≈ (1 − ρ²)/√N
        // ≤ 0.005 (≲ 0.023 for the worst of 12 090 pairs at 4.5σ); the truncation's own
        // correlation error is ≤ 0.022 (printed below), together < 0.05.
        const DRAWS: usize = 40_000;
        let e = pooled();
        let kl = KlModel::embedded(MARSGRAM2010_MC200_KL).unwrap();
        let n = e.altitudes_m().len();
        let ensemble_profiles: Vec<&[f64]> = (0..e.profiles()).map(|p| e.log_ratio(p)).collect();
        let (std_e, corr_e) = std_and_correlation(&ensemble_profiles);

        let mut normals = Normals {
            state: 0x4D61_7273_4E65_7421,
            spare: None,
        };
        let mut samples = vec![0.0; DRAWS * n];
        let mut xi = vec![0.0; kl.modes()];
        for out in samples.chunks_exact_mut(n) {
            xi.iter_mut().for_each(|v| *v = normals.next());
            kl.synthesize_log_ratio_into(&xi, out).unwrap();
        }
        let rows: Vec<&[f64]> = samples.chunks_exact(n).collect();
        let (std_s, corr_s) = std_and_correlation(&rows);

        let model_std = kl.model_std_log_ratio();
        let (mut truncation, mut worst) = ((f64::INFINITY, 0), (0.0, 0));
        for i in 0..n {
            let ratio = model_std[i] / std_e[i];
            if ratio < truncation.0 {
                truncation = (ratio, i);
            }
            let dev = (std_s[i] / std_e[i] - 1.0).abs();
            if dev > worst.0 {
                worst = (dev, i);
            }
        }
        let h = |i: usize| e.altitudes_m()[i];
        println!(
            "model std / ensemble std: min {:.4} at {} m; sampled std worst relative deviation \
             {:.4} at {} m",
            truncation.0,
            h(truncation.1),
            worst.0,
            h(worst.1)
        );
        assert!(
            worst.0 < 0.05,
            "std at {} m: ensemble {}, sampled {} (relative deviation {:.4}, expected < 0.05)",
            h(worst.1),
            std_e[worst.1],
            std_s[worst.1],
            worst.0
        );

        // The model's own correlation, from the loadings c_i √λ_k φ_k,i.
        let mut model_worst = 0.0f64;
        let mut worst = (0.0, 0, 0);
        for i in 0..n {
            for j in 0..i {
                let cij: f64 = (0..kl.modes())
                    .map(|k| {
                        let phi = kl.mode(k);
                        kl.eigenvalues()[k] * phi[i] * phi[j]
                    })
                    .sum::<f64>()
                    * kl.std_log_ratio()[i]
                    * kl.std_log_ratio()[j];
                let rho_model = cij / (model_std[i] * model_std[j]);
                model_worst = model_worst.max((rho_model - corr_e[i * n + j]).abs());
                let dev = (corr_s[i * n + j] - corr_e[i * n + j]).abs();
                if dev > worst.0 {
                    worst = (dev, i, j);
                }
            }
        }
        let (dev, i, j) = worst;
        println!(
            "correlation: model vs ensemble worst {model_worst:.4}; sampled vs ensemble worst \
             {dev:.4} at ({} m, {} m)",
            h(i),
            h(j)
        );
        assert!(
            dev < 0.05,
            "correlation ({} m, {} m): ensemble {}, sampled {} (|difference| {dev:.4}, expected \
             < 0.05)",
            h(i),
            h(j),
            corr_e[i * n + j],
            corr_s[i * n + j]
        );
    }

    #[test]
    fn covariance_basis_underrepresents_the_lower_atmosphere() {
        // Why `KlModel::fit` uses the correlation basis (see the `kl` module docs).
        let e = pooled();
        let (_, std) = e.mean_std_log_ratio();
        let m = KlModel::fit_with_basis(&e, 0.99, KlBasis::Covariance).unwrap();
        let (ratio, i) = m
            .model_std_log_ratio()
            .iter()
            .zip(&std)
            .enumerate()
            .map(|(i, (a, b))| (a / b, i))
            .fold((f64::INFINITY, 0), |w, v| if v.0 < w.0 { v } else { w });
        println!(
            "covariance basis, fraction 0.99: {} modes, model/ensemble std min {ratio:.3} at {} m",
            m.modes(),
            e.altitudes_m()[i]
        );
        assert!(
            ratio < 0.8,
            "expected the covariance basis to lose > 20 % of sigma somewhere, worst ratio {ratio}"
        );
        let c = KlModel::fit(&e, 0.99).unwrap();
        let worst = c
            .model_std_log_ratio()
            .iter()
            .zip(&std)
            .map(|(a, b)| a / b)
            .fold(f64::INFINITY, f64::min);
        assert!(
            worst > 0.99,
            "correlation basis: expected model/ensemble std > 0.99 everywhere, got {worst}"
        );
    }
}
