//! Statistics over trials (Table 4): mean, min, max, 3σ (= 3 × sample standard deviation),
//! p50 and p99 (linear interpolation between order statistics, NumPy's default), over the trials
//! whose probes all landed; the worst-shape trial; counts of missed and failed trials.
//!
//! Computed from the per-trial records sorted by trial index only, so a merge of shards gives
//! exactly the result of the unsharded run.

use marsnet_dynamics::loads::{FlightLoads, LoadsStats};
use marsnet_stats::Summary;
use serde::Serialize;

use crate::design::DesignResult;
use crate::mc::decompose::Decomposition;
use crate::mc::record::{TrialRecord, TrialStatus};

/// Trial counts by outcome.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Counts {
    /// Every probe landed.
    pub ok: usize,
    /// A probe missed the planet.
    pub missed: usize,
    /// A propagation failed.
    pub failed: usize,
}

/// A landing site of the nominal network.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NominalSite {
    /// Probe name.
    pub probe: String,
    /// Latitude, deg.
    pub lat_deg: f64,
    /// Longitude, deg.
    pub lon_deg: f64,
    /// Entry loads of the nominal flight (keys beside the site).
    #[serde(flatten)]
    pub loads: FlightLoads,
}

/// The worst-shape trial.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WorstTrial {
    /// Trial index.
    pub trial: u64,
    /// ε_s, km.
    pub shape_error_km: f64,
    /// ε_c, km.
    pub center_error_km: f64,
    /// Landing sites (lat, lon), deg.
    pub sites: Vec<[f64; 2]>,
}

/// A trial that did not produce a network.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NotOk {
    /// Trial index.
    pub trial: u64,
    /// `missed` or `failed`.
    pub status: TrialStatus,
    /// What happened.
    pub message: String,
}

/// `summary.json` results of `target mc` (10-target.md contract keys first).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct McResults {
    /// Trials run.
    pub trials: usize,
    /// ε_c statistics, km.
    pub center_error_km: Option<Summary>,
    /// ε_s statistics, km.
    pub shape_error_km: Option<Summary>,
    /// Minimum pairwise distance statistics, km.
    pub min_separation_km: Option<Summary>,
    /// Maximum pairwise distance statistics, km.
    pub max_separation_km: Option<Summary>,
    /// Mean pairwise distance statistics, km.
    pub avg_separation_km: Option<Summary>,
    /// The trial with the largest ε_s.
    pub worst_shape_trial: Option<WorstTrial>,
    /// Outcome counts.
    pub counts: Counts,
    /// Trials that did not produce a network (all of them, in trial order).
    pub not_ok: Vec<NotOk>,
    /// The nominal network.
    pub nominal_network: Vec<NominalSite>,
    /// Entry-load statistics over the probe flights (mean, p99, max, ...).
    pub loads: Option<LoadsStats>,
}

/// Statistics of `records` (any order; sorted by trial here) against the nominal network.
pub fn results(nominal: &[NominalSite], records: &[TrialRecord]) -> McResults {
    let mut recs: Vec<&TrialRecord> = records.iter().collect();
    recs.sort_by_key(|r| r.trial);
    let ok: Vec<&TrialRecord> = recs
        .iter()
        .copied()
        .filter(|r| r.status == TrialStatus::Ok)
        .collect();
    let stat = |f: fn(&TrialRecord) -> f64| -> Option<Summary> {
        let v: Vec<f64> = ok.iter().map(|r| f(r)).collect();
        Summary::from_values(&v).ok()
    };
    let worst = ok
        .iter()
        .copied()
        .fold(None::<&TrialRecord>, |w, r| match w {
            Some(w) if w.shape_error_km >= r.shape_error_km => Some(w),
            _ => Some(r),
        })
        .map(|r| WorstTrial {
            trial: r.trial,
            shape_error_km: r.shape_error_km,
            center_error_km: r.center_error_km,
            sites: r.sites_deg.clone(),
        });
    let count = |s: TrialStatus| recs.iter().filter(|r| r.status == s).count();
    McResults {
        trials: recs.len(),
        center_error_km: stat(|r| r.center_error_km),
        shape_error_km: stat(|r| r.shape_error_km),
        min_separation_km: stat(|r| r.min_separation_km),
        max_separation_km: stat(|r| r.max_separation_km),
        avg_separation_km: stat(|r| r.avg_separation_km),
        worst_shape_trial: worst,
        counts: Counts {
            ok: count(TrialStatus::Ok),
            missed: count(TrialStatus::Missed),
            failed: count(TrialStatus::Failed),
        },
        not_ok: recs
            .iter()
            .filter(|r| r.status != TrialStatus::Ok)
            .map(|r| NotOk {
                trial: r.trial,
                status: r.status.clone(),
                message: r.message.clone(),
            })
            .collect(),
        nominal_network: nominal.to_vec(),
        loads: LoadsStats::of(ok.iter().flat_map(|r| &r.loads)),
    }
}

/// The `results` of `summary.json` for `target mc`: the statistics of [`McResults`], the
/// designed network every trial flies, and the variance decomposition when one was run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TargetMcResults {
    /// Statistics over the trials (written at the top level of `results`).
    #[serde(flatten)]
    pub stats: McResults,
    /// The designed network (Table 2) that every trial flies.
    pub network: DesignResult,
    /// Which dispersion drives the network error (`mc.decompose_trials` > 0, unsharded only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub decomposition: Option<Decomposition>,
}
