//! The `link mc` results from the ordered cases: percentile traces, event-time percentiles and
//! the Table 3 metric table.
//!
//! # Table 3 (per asset)
//!
//! * "Link at <event>", dB: the 1st percentile over cases of the received power at the case's
//!   own event time (entry, parachute deploy, lander separation, TD + 1 min, TD + 5 min), minus
//!   the beard of the antenna active then (WPA before lander separation, helix from it on),
//!   minus the asset's threshold: the margin to the requirement. `None` when the 1st percentile
//!   has no line of sight.
//! * "Minimum elevation TD → TD + 1 min / + 5 min", deg: the 1st percentile over cases of each
//!   case's minimum elevation above the lander's horizon in that interval.
//!
//! # Time below threshold (per asset)
//!
//! Seconds of the timeline at which the worst case (1st percentile − beard) is below the
//! asset's threshold or has no line of sight: grid samples × grid step.

use std::collections::BTreeMap;

use marsnet_dynamics::loads::LoadsStats;
use serde::Serialize;

use super::case::CaseResult;
use super::doppler_results::McDopplerResults;
use super::traces::{AssetTraces, NO_SIGNAL_DBM, percentile_traces};
use crate::scenario::LinkScenario;

/// Table 3 metric keys, in the paper's row order.
pub const METRICS: [&str; 7] = [
    "link_at_entry_db",
    "link_at_parachute_db",
    "link_at_lander_separation_db",
    "link_at_td_plus_1min_db",
    "link_at_td_plus_5min_db",
    "min_elevation_td_to_td_plus_1min_deg",
    "min_elevation_td_to_td_plus_5min_deg",
];

/// One Table 3 cell (summary.json `metrics`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metric {
    /// Asset.
    pub asset: String,
    /// Metric key ([`METRICS`]).
    pub metric: String,
    /// Value (dB or deg); None: no line of sight at the 1st percentile.
    pub value: Option<f64>,
}

/// 1st / 50th / 99th percentile of an event time, s since entry.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EventPercentiles {
    /// 1st percentile.
    pub p1_s: f64,
    /// Median.
    pub p50_s: f64,
    /// 99th percentile.
    pub p99_s: f64,
}

/// Event-time percentiles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EventTimes {
    /// Parachute deploy.
    pub parachute: EventPercentiles,
    /// Lander separation.
    pub lander_separation: EventPercentiles,
    /// Touchdown.
    pub touchdown: EventPercentiles,
}

/// The beards of summary.json `beard_db`: the margin below the 1st percentile kept for what
/// the Monte Carlo does not model, per lander antenna, dB.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Beards {
    /// Backshell wrap-around patch antenna (before lander separation).
    pub wpa: f64,
    /// Lander helix (from lander separation on).
    pub helix: f64,
}

/// One asset's worst-case time below threshold (module docs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BelowThreshold {
    /// Asset.
    pub asset: String,
    /// Seconds of the timeline with the worst case below threshold (or no line of sight).
    pub worst_below_threshold_s: f64,
}

/// Everything `link mc` reports: the typed `results` of summary.json (30-link.md: `cases`,
/// `metrics`). The traces and their time grid feed traces.csv, the figures and run.mcap and
/// are not part of summary.json.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct McResults {
    /// Cases.
    pub cases: usize,
    /// Seed.
    pub seed: u64,
    /// Trace times, s since entry.
    #[serde(skip)]
    pub times_s: Vec<f64>,
    /// Per asset traces.
    #[serde(skip)]
    pub traces: Vec<AssetTraces>,
    /// Event-time percentiles.
    #[serde(rename = "event_times_s")]
    pub event_times: EventTimes,
    /// Table 3.
    pub metrics: Vec<Metric>,
    /// The beards subtracted from the 1st percentile.
    pub beard_db: Beards,
    /// Trailing-minimum window, s.
    pub window_s: f64,
    /// Threshold per asset, dBm.
    pub thresholds_dbm: BTreeMap<String, f64>,
    /// Per asset in scenario order: worst-case time below threshold.
    pub below_threshold: Vec<BelowThreshold>,
    /// Doppler predicts per Earth station (issue 17; Figs. 17–19).
    pub doppler: McDopplerResults,
    /// Entry-load statistics over the cases (null with a non-finite load).
    pub loads: Option<LoadsStats>,
}

/// Seconds of `times_s` at which `worst_dbm` is below `threshold_dbm` or `None` (no signal).
pub fn worst_below_threshold_s(
    times_s: &[f64],
    worst_dbm: &[Option<f64>],
    threshold_dbm: f64,
) -> f64 {
    let step = times_s.get(1).map_or(1.0, |t1| t1 - times_s[0]);
    let n = worst_dbm
        .iter()
        .zip(times_s)
        .filter(|(w, _)| w.is_none_or(|w| w < threshold_dbm))
        .count();
    n as f64 * step
}

fn pcts(v: &[f64]) -> EventPercentiles {
    let p = marsnet_stats::percentiles(v, &[1.0, 50.0, 99.0]).unwrap_or_default();
    match p.as_slice() {
        [a, b, c] => EventPercentiles {
            p1_s: *a,
            p50_s: *b,
            p99_s: *c,
        },
        _ => EventPercentiles {
            p1_s: f64::NAN,
            p50_s: f64::NAN,
            p99_s: f64::NAN,
        },
    }
}

fn p1(v: &[f64]) -> Option<f64> {
    marsnet_stats::percentiles(v, &[1.0])
        .ok()
        .and_then(|p| p.first().copied())
}

/// The results of `cases` (ordered by case index) for the scenario's assets, with thresholds
/// `thresholds_dbm` and names `names` in asset order, on `times_s`; `doppler` the Doppler
/// results of the same cases ([`super::doppler_results`]).
pub fn results(
    sc: &LinkScenario,
    names: &[String],
    thresholds_dbm: &[f64],
    times_s: &[f64],
    cases: &[CaseResult],
    doppler: McDopplerResults,
) -> McResults {
    let mc = &sc.mc;
    let col = |f: &dyn Fn(&CaseResult) -> f64| -> Vec<f64> { cases.iter().map(f).collect() };
    let event_times = EventTimes {
        parachute: pcts(&col(&|c| c.events.parachute_s)),
        lander_separation: pcts(&col(&|c| c.events.lander_separation_s)),
        touchdown: pcts(&col(&|c| c.events.touchdown_s)),
    };
    let switch = event_times.lander_separation.p50_s;
    let mut traces = Vec::with_capacity(names.len());
    let mut metrics = Vec::new();
    for (k, (name, &thr)) in names.iter().zip(thresholds_dbm).enumerate() {
        let series: Vec<&[f32]> = cases.iter().map(|c| c.min_rx_dbm[k].as_slice()).collect();
        traces.push(percentile_traces(
            name,
            thr,
            &series,
            times_s,
            switch,
            mc.beard_wpa_db,
            mc.beard_helix_db,
        ));
        for (e, key) in METRICS.iter().take(5).enumerate() {
            let v = col(&|c| c.at_events_dbm[k][e].unwrap_or(NO_SIGNAL_DBM));
            let beard = if e < 2 {
                mc.beard_wpa_db
            } else {
                mc.beard_helix_db
            };
            let value = p1(&v)
                .filter(|&x| x > NO_SIGNAL_DBM + 1.0)
                .map(|x| x - beard - thr);
            metrics.push(Metric {
                asset: name.clone(),
                metric: (*key).into(),
                value,
            });
        }
        metrics.push(Metric {
            asset: name.clone(),
            metric: METRICS[5].into(),
            value: p1(&col(&|c| c.min_elevation_1min_deg[k])),
        });
        metrics.push(Metric {
            asset: name.clone(),
            metric: METRICS[6].into(),
            value: p1(&col(&|c| c.min_elevation_5min_deg[k])),
        });
    }
    let below_threshold = traces
        .iter()
        .map(|t| BelowThreshold {
            asset: t.asset.clone(),
            worst_below_threshold_s: worst_below_threshold_s(
                times_s,
                &t.worst_dbm,
                t.threshold_dbm,
            ),
        })
        .collect();
    McResults {
        cases: cases.len(),
        seed: mc.seed,
        times_s: times_s.to_vec(),
        thresholds_dbm: traces
            .iter()
            .map(|t| (t.asset.clone(), t.threshold_dbm))
            .collect(),
        below_threshold,
        traces,
        event_times,
        metrics,
        beard_db: Beards {
            wpa: mc.beard_wpa_db,
            helix: mc.beard_helix_db,
        },
        window_s: mc.window_s,
        doppler,
        loads: LoadsStats::of(cases.iter().map(|c| &c.loads)),
    }
}
