//! Which dispersion drives the network error (beyond the paper, which argues it qualitatively):
//! a per-source variance decomposition of ε_c and ε_s.
//!
//! * **One at a time**: trials 0..N with only source s dispersed (its draws are the same as
//!   in the full run, see [`super::draws`]); the variance Var_s of each metric is reported with
//!   its share Var_s / Var_all of the all-sources variance over the same trials. Shares need
//!   not add to 1 (interactions, non-linearity).
//! * **First-order and total Sobol indices** by pick-freeze sampling (Saltelli et al. 2010,
//!   Jansen 1999): matrices A (trials 0..N of the run's seed) and B (the same trials under a
//!   second, derived seed) and, per source i, AB_i = A with source i taken from B. With
//!   Y = metric(·): S_i = mean(Y_B (Y_ABi − Y_A)) / V with V the variance of Y_A ∪ Y_B, and
//!   S_Ti = mean((Y_A − Y_ABi)²) / (2 V_A) (see `marsnet_stats::sensitivity`). Estimates carry
//!   sampling error of order 1/√N (negative first-order values are noise about zero). A sample index is dropped from every array if any of its
//!   trials missed or failed. Cost: (5 one-at-a-time + 2 + 5) N = 12 N trials.

use marsnet_dynamics::sphere::LatLon;
use marsnet_stats::{ProgressOptions, first_order_saltelli, run_trials, total_effect_jansen};
use serde::Serialize;

use crate::mc::draws::{Draws, Source};
use crate::mc::record::{TrialRecord, TrialStatus};
use crate::mc::trial::{McSetup, trial_record};

/// The decomposition for one source.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SourceShare {
    /// The source.
    pub source: Source,
    /// Display name.
    pub name: &'static str,
    /// σ of ε_c with only this source, km.
    pub oat_center_sigma_km: f64,
    /// Var(ε_c | only this source) / Var(ε_c | all).
    pub oat_center_share: f64,
    /// σ of ε_s with only this source, km.
    pub oat_shape_sigma_km: f64,
    /// Var(ε_s | only this source) / Var(ε_s | all).
    pub oat_shape_share: f64,
    /// First-order Sobol index of ε_c.
    pub sobol_center_s1: f64,
    /// Total Sobol index of ε_c.
    pub sobol_center_st: f64,
    /// First-order Sobol index of ε_s.
    pub sobol_shape_s1: f64,
    /// Total Sobol index of ε_s.
    pub sobol_shape_st: f64,
}

/// The decomposition.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Decomposition {
    /// Samples per run (N).
    pub samples: usize,
    /// Samples used by the Sobol estimates (all trials of the index landed).
    pub sobol_samples: usize,
    /// σ of ε_c with all sources, km.
    pub all_center_sigma_km: f64,
    /// σ of ε_s with all sources, km.
    pub all_shape_sigma_km: f64,
    /// Per source.
    pub sources: Vec<SourceShare>,
}

fn var(v: &[f64]) -> f64 {
    let n = v.len() as f64;
    if v.len() < 2 {
        return f64::NAN;
    }
    let m = v.iter().sum::<f64>() / n;
    v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)
}

fn metric(recs: &[TrialRecord], f: fn(&TrialRecord) -> f64) -> Vec<f64> {
    recs.iter()
        .filter(|r| r.status == TrialStatus::Ok)
        .map(f)
        .collect()
}

/// A seed for matrix B derived from the run's seed.
pub fn b_seed(seed: u64) -> u64 {
    seed ^ 0x9E37_79B9_7F4A_7C15
}

/// Run the decomposition with `samples` samples.
pub fn run(
    setup: &McSetup,
    nominal: &[LatLon],
    seed: u64,
    samples: usize,
    progress: &ProgressOptions,
) -> Decomposition {
    let idx: Vec<u64> = (0..samples as u64).collect();
    let eval = |make: &(dyn Fn(u64) -> Draws + Sync)| -> Vec<TrialRecord> {
        run_trials(&idx, progress, |i| {
            Ok::<_, std::convert::Infallible>(trial_record(setup, nominal, &make(i), i))
        })
        .unwrap_or_else(|e| match e {})
    };
    let a = eval(&|i| setup.draws(seed, i));
    let b = eval(&|i| setup.draws(b_seed(seed), i));
    let center = |r: &TrialRecord| r.center_error_km;
    let shape = |r: &TrialRecord| r.shape_error_km;
    let (va_c, va_s) = (var(&metric(&a, center)), var(&metric(&a, shape)));
    let mut per_source = Vec::new();
    let mut abs: Vec<Vec<TrialRecord>> = Vec::new();
    for s in Source::ALL {
        let only = eval(&|i| setup.draws(seed, i).only(s));
        let ab = eval(&|i| {
            setup
                .draws(seed, i)
                .with_source_from(&setup.draws(b_seed(seed), i), s)
        });
        per_source.push((s, var(&metric(&only, center)), var(&metric(&only, shape))));
        abs.push(ab);
    }
    // Keep sample indices where A, B and every AB_i landed.
    let keep: Vec<usize> = (0..samples)
        .filter(|&j| {
            a[j].status == TrialStatus::Ok
                && b[j].status == TrialStatus::Ok
                && abs.iter().all(|ab| ab[j].status == TrialStatus::Ok)
        })
        .collect();
    let pick = |recs: &[TrialRecord], f: fn(&TrialRecord) -> f64| -> Vec<f64> {
        keep.iter().map(|&j| f(&recs[j])).collect()
    };
    let sources = per_source
        .iter()
        .zip(&abs)
        .map(|(&(s, vc, vs), ab)| {
            let sob = |f: fn(&TrialRecord) -> f64| {
                let (ya, yb, yab) = (pick(&a, f), pick(&b, f), pick(ab, f));
                (
                    first_order_saltelli(&ya, &yb, &yab).unwrap_or(f64::NAN),
                    total_effect_jansen(&ya, &yab).unwrap_or(f64::NAN),
                )
            };
            let (c1, ct) = sob(center);
            let (s1, st) = sob(shape);
            SourceShare {
                source: s,
                name: s.name(),
                oat_center_sigma_km: vc.sqrt(),
                oat_center_share: vc / va_c,
                oat_shape_sigma_km: vs.sqrt(),
                oat_shape_share: vs / va_s,
                sobol_center_s1: c1,
                sobol_center_st: ct,
                sobol_shape_s1: s1,
                sobol_shape_st: st,
            }
        })
        .collect();
    Decomposition {
        samples,
        sobol_samples: keep.len(),
        all_center_sigma_km: va_c.sqrt(),
        all_shape_sigma_km: va_s.sqrt(),
        sources,
    }
}
