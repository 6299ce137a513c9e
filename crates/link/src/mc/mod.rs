//! `marsnet link mc`: the EDL Monte Carlo of the relay link margins (30-link.md product 2;
//! Wallace et al., "Monte Carlo validation", Figs. 11–13, Table 3).
//!
//! * [`draws`] — the random inputs of a case, one stream per source from (seed, case).
//! * [`traces`] — trailing minimum and percentile traces (1st, 50th, 99th, worst = 1st −
//!   beard), and the "no signal" level.
//! * [`case`] — the shared set-up ([`case::McSetup`]) and one case: dispersed EDL, attitude and
//!   assets; trailing-minimum received power on the common grid; the link at the case's own
//!   events; minimum elevations. [`case::CaseResult`] is the per-case record of a shard.
//! * [`results`] — event-time percentiles, the Table 3 metric table and the worst-case time
//!   below threshold: the typed `results` of summary.json.
//! * [`doppler`] — the Doppler predicts of a case at each Earth station (Figs. 17–19): the
//!   station tables and references shared by the cases, and the per-case products.
//! * [`doppler_results`] — their distribution over cases (summary.json `results.doppler`) and
//!   percentile traces.
//! * [`record`] — the per-case files cases.csv, case_traces.f32 and case_doppler.f32.
//!
//! Dependencies point one way: `draws`, `traces`, `doppler` ← `case` ← `results`,
//! `doppler_results`, `record`.
//!
//! Cases run on [`marsnet_stats::run_trials`]: any thread count and any sharding give the same
//! per-case results, and the aggregates are computed from the cases ordered by index.

pub mod case;
pub mod doppler;
pub mod doppler_results;
pub mod draws;
pub mod record;
pub mod results;
pub mod traces;

use marsnet_stats::{ProgressOptions, run_trials};

use crate::design::LinkDesign;
use crate::scenario::LinkScenario;
use case::{CaseError, CaseResult, McSetup};
use results::McResults;

/// Run the cases `cases` (indices) on the shared `setup`, in parallel, in index order.
///
/// # Errors
/// [`CaseError`] (the failing case with the lowest index).
pub fn run_cases(
    setup: &McSetup,
    cases: &[u64],
    progress: &ProgressOptions,
) -> Result<Vec<CaseResult>, CaseError> {
    run_trials(cases, progress, |c| setup.run_case(c))
}

/// The results of ordered cases.
pub fn results_of(sc: &LinkScenario, design: &LinkDesign, cases: &[CaseResult]) -> McResults {
    let names: Vec<String> = design.assets.iter().map(|a| a.asset.name.clone()).collect();
    let thr: Vec<f64> = design
        .assets
        .iter()
        .map(|a| a.asset.params.threshold_dbm)
        .collect();
    let doppler = doppler_results::doppler_results(design, sc.doppler.cases_drawn, cases);
    results::results(sc, &names, &thr, &design.times_s, cases, doppler)
}
