//! The Doppler part of the `link mc` results (summary.json `results.doppler`, issue 17): per
//! Earth station the distribution over cases of the net shift entry → touchdown and of the
//! parachute-deploy jumps against the no-chute reference and against the nominal, and, per
//! grid time, the percentiles over cases of the differences from both (for doppler_traces.csv,
//! run.mcap and Figs. 18–19).
//!
//! Percentiles are the type-7 (linear) ones of [`marsnet_stats::percentiles`]; the
//! differences from the no-chute reference at a grid time are the cases' differences from the
//! nominal plus the one number Δf_nom − Δf_ref of that time, so their order statistics are the
//! same cases' and each percentile is the nominal one plus that number.

use rayon::prelude::*;
use serde::Serialize;

use super::case::CaseResult;
use crate::design::LinkDesign;
use crate::relay::AssetKind;

/// Spread over cases of one value, Hz.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spread {
    /// Smallest.
    pub min: f64,
    /// 1st percentile.
    pub p1: f64,
    /// Median.
    pub p50: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Largest.
    pub max: f64,
    /// Mean.
    pub mean: f64,
}

impl Spread {
    /// The spread of `v` (all NaN when empty).
    pub fn of(v: &[f64]) -> Self {
        let p = marsnet_stats::percentiles(v, &[0.0, 1.0, 50.0, 99.0, 100.0]).unwrap_or_default();
        match p.as_slice() {
            [min, p1, p50, p99, max] => Self {
                min: *min,
                p1: *p1,
                p50: *p50,
                p99: *p99,
                max: *max,
                mean: v.iter().sum::<f64>() / v.len() as f64,
            },
            _ => Self {
                min: f64::NAN,
                p1: f64::NAN,
                p50: f64::NAN,
                p99: f64::NAN,
                max: f64::NAN,
                mean: f64::NAN,
            },
        }
    }
}

/// The nominal trajectory's own values (the design's `results.doppler.stations`), Hz.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct NominalDoppler {
    /// Δf(touchdown) − Δf(entry).
    pub net_shift_entry_to_td_hz: f64,
    /// Jump of nominal − no-chute across deploy.
    pub chute_jump_vs_no_chute_hz: f64,
}

/// Percentiles over cases at each grid time, Hz.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PercentileTraces {
    /// Smallest.
    pub min: Vec<f64>,
    /// 1st percentile.
    pub p1: Vec<f64>,
    /// Median.
    pub p50: Vec<f64>,
    /// 99th percentile.
    pub p99: Vec<f64>,
    /// Largest.
    pub max: Vec<f64>,
}

impl PercentileTraces {
    /// The same percentiles shifted by `offset[k]` at each time.
    fn shifted(&self, offset: &[f64]) -> Self {
        let add = |v: &[f64]| -> Vec<f64> { v.iter().zip(offset).map(|(a, b)| a + b).collect() };
        Self {
            min: add(&self.min),
            p1: add(&self.p1),
            p50: add(&self.p50),
            p99: add(&self.p99),
            max: add(&self.max),
        }
    }
}

/// One Earth station's time series: references and percentile traces.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StationDopplerTraces {
    /// Nominal Δf, Hz.
    pub nominal_hz: Vec<f64>,
    /// No-chute reference Δf, Hz.
    pub no_chute_hz: Vec<f64>,
    /// Δf_nom − Δf_ref, Hz.
    pub nominal_minus_no_chute_hz: Vec<f64>,
    /// Percentiles of Δf_case − Δf_nom.
    pub vs_nominal: PercentileTraces,
    /// Percentiles of Δf_case − Δf_ref.
    pub vs_no_chute: PercentileTraces,
}

/// One Earth station of summary.json `results.doppler.stations`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StationDopplerStats {
    /// Station.
    pub name: String,
    /// Net shift entry → touchdown over cases.
    pub net_shift_entry_to_td_hz: Spread,
    /// Jump of the no-chute difference across the case's deploy, over cases.
    pub chute_jump_vs_no_chute_hz: Spread,
    /// Jump of the nominal difference across the case's deploy, over cases.
    pub chute_jump_vs_nominal_hz: Spread,
    /// The nominal's own values.
    pub nominal: NominalDoppler,
    /// Time series (doppler_traces.csv, run.mcap, figures).
    #[serde(skip)]
    pub traces: StationDopplerTraces,
}

/// summary.json `results.doppler` of `link mc`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct McDopplerResults {
    /// Carrier, Hz.
    pub carrier_hz: f64,
    /// Jump half-window w, s.
    pub jump_window_s: f64,
    /// Cases drawn in Figs. 17–19: the first `doppler.cases_drawn` by index (all when fewer).
    pub cases_drawn: usize,
    /// Earth stations in scenario order.
    pub stations: Vec<StationDopplerStats>,
}

/// Percentiles over `cases` of station `k`'s difference from the nominal at each of `n` times.
fn vs_nominal_traces(cases: &[CaseResult], k: usize, n: usize) -> PercentileTraces {
    let per_time: Vec<[f64; 5]> = (0..n)
        .into_par_iter()
        .map_init(
            || Vec::with_capacity(cases.len()),
            |buf: &mut Vec<f64>, i| {
                buf.clear();
                buf.extend(cases.iter().filter_map(|c| {
                    let s = c.doppler.get(k)?;
                    s.vs_nominal_hz.get(i).map(|&v| f64::from(v))
                }));
                let p = marsnet_stats::percentiles(buf, &[0.0, 1.0, 50.0, 99.0, 100.0])
                    .unwrap_or_default();
                <[f64; 5]>::try_from(p.as_slice()).unwrap_or([f64::NAN; 5])
            },
        )
        .collect();
    let col = |j: usize| per_time.iter().map(|p| p[j]).collect();
    PercentileTraces {
        min: col(0),
        p1: col(1),
        p50: col(2),
        p99: col(3),
        max: col(4),
    }
}

/// The Doppler results of `cases` (ordered by index) against the `design`'s references.
pub fn doppler_results(
    design: &LinkDesign,
    cases_drawn: usize,
    cases: &[CaseResult],
) -> McDopplerResults {
    let p = &design.doppler;
    let stations = p
        .assets
        .iter()
        .filter(|a| a.kind == AssetKind::Station)
        .enumerate()
        .map(|(k, a)| {
            let col = |f: fn(&super::doppler::StationCaseDoppler) -> f64| -> Vec<f64> {
                cases
                    .iter()
                    .filter_map(|c| c.doppler.get(k).map(f))
                    .collect()
            };
            let vs_nominal = vs_nominal_traces(cases, k, p.times_s.len());
            let offset = a.no_chute_difference_hz();
            StationDopplerStats {
                name: a.name.clone(),
                net_shift_entry_to_td_hz: Spread::of(&col(|s| s.net_shift_entry_to_td_hz)),
                chute_jump_vs_no_chute_hz: Spread::of(&col(|s| s.chute_jump_vs_no_chute_hz)),
                chute_jump_vs_nominal_hz: Spread::of(&col(|s| s.chute_jump_vs_nominal_hz)),
                nominal: NominalDoppler {
                    net_shift_entry_to_td_hz: a.events.net_shift_entry_to_td_hz,
                    chute_jump_vs_no_chute_hz: a.events.chute_jump_vs_no_chute_hz,
                },
                traces: StationDopplerTraces {
                    nominal_hz: a.nominal_hz.clone(),
                    no_chute_hz: a.no_chute_hz.clone(),
                    vs_no_chute: vs_nominal.shifted(&offset),
                    nominal_minus_no_chute_hz: offset,
                    vs_nominal,
                },
            }
        })
        .collect();
    McDopplerResults {
        carrier_hz: p.carrier_hz,
        jump_window_s: p.jump_window_s,
        cases_drawn: cases_drawn.min(cases.len()),
        stations,
    }
}
