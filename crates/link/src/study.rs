//! `marsnet link design` and `marsnet link mc` as engine studies ([`marsnet_engine::Study`]):
//! the engine loads the scenario, runs the cases of the shard, commits the output folder and
//! merges shards; these impls say what is computed and written.
//!
//! * [`Design`] — the nominal design ([`crate::design::run`]); results
//!   [`DesignSummary`]; files events.csv, links.csv, doppler.csv, loads.csv, dte.csv,
//!   mro_table.csv,
//!   launch_period.csv, sub_mars_point.csv,
//!   phasing_map.csv, marco_map.csv, run.mcap topics, the design figures.
//! * [`Mc`] — design step: ephemeris, nominal design and the shared [`McSetup`] (which owns
//!   both); one trial = [`McSetup::run_case`]; results [`McResults`] from the cases in index
//!   order; files traces.csv, metrics.csv, doppler_traces.csv, cases.csv, case_traces.f32,
//!   case_doppler.f32, run.mcap topics, the Figs. 11–13 and 17–19.

use marsnet_engine::{Context, Done, Outputs, Run, Study, StudyError, StudyInfo};

use crate::arrival::ArrivalChainError;
use crate::design::{self, DesignError, LinkDesign};
use crate::launch_period::LaunchPeriodError;
use crate::mc::case::{CaseResult, McSetup};
use crate::mc::record;
use crate::mc::results::McResults;
use crate::scenario::LinkScenario;
use crate::summary::{DesignSummary, design_summary};
use crate::{foxglove_log, plots, report, tables};

/// A design failure: a scenario value that only fails when used is an input error, the rest
/// an analysis failure.
fn design_error(context: &str, e: DesignError) -> StudyError {
    match e {
        DesignError::Epoch(_)
        | DesignError::UnknownAsset { .. }
        | DesignError::Arrival(ArrivalChainError::Epoch(_))
        | DesignError::LaunchPeriod(
            LaunchPeriodError::Epoch(_)
            | LaunchPeriodError::UnknownOrbiter(_)
            | LaunchPeriodError::Arrival(ArrivalChainError::Epoch(_)),
        ) => StudyError::input(context, e),
        e => StudyError::analysis(context, e),
    }
}

/// `marsnet link design` (30-link.md product 1).
#[derive(Debug, Clone, Copy, Default)]
pub struct Design;

impl Study for Design {
    type Scenario = LinkScenario;
    type Design = LinkDesign;
    type Record = ();
    type Results = DesignSummary;

    const INFO: StudyInfo = StudyInfo::design("link", "design");

    fn announce(&self, ctx: &Context<'_, LinkScenario>) -> String {
        let sc = ctx.scenario;
        format!(
            "link design: scenario {}, entry {}, {} assets, phasing map {} x {}, flyby map {} x {}",
            ctx.scenario_name,
            sc.mission.entry_utc,
            sc.asset_names().len(),
            sc.phasing.rows,
            sc.phasing.columns,
            sc.marco_map.points,
            sc.marco_map.points
        )
    }

    fn design(&self, ctx: &Context<'_, LinkScenario>) -> Result<LinkDesign, StudyError> {
        design::run(ctx.scenario).map_err(|e| design_error("nominal design", e))
    }

    fn results(&self, run: Run<'_, Self>, _: &[()]) -> Result<DesignSummary, StudyError> {
        Ok(design_summary(
            run.design,
            run.scenario.timeline.relay_start_s,
        ))
    }

    fn report(&self, sc: &LinkScenario, r: &DesignSummary) -> String {
        report::design_report(sc, r)
    }

    fn write(&self, done: Done<'_, Self>, out: &mut Outputs<'_>) -> Result<(), StudyError> {
        let (sc, d, r) = (done.scenario, done.design, done.results);
        out.csv("events.csv", &tables::events_csv(d))?;
        out.csv("links.csv", &tables::links_csv(d))?;
        out.csv("doppler.csv", &tables::doppler_csv(d))?;
        out.csv("loads.csv", &tables::loads_csv(d))?;
        out.csv("dte.csv", &tables::dte_csv(d))?;
        out.csv("mro_table.csv", &tables::mro_csv(d))?;
        out.csv("launch_period.csv", &tables::launch_period_csv(d))?;
        out.csv("sub_mars_point.csv", &tables::sub_mars_csv(d))?;
        out.csv("phasing_map.csv", &tables::phasing_csv(&d.phasing))?;
        out.csv("marco_map.csv", &tables::marco_csv(d))?;
        foxglove_log::write_design(out.mcap(), d, &report::design_lines(sc, r))?;
        plots::design::design(&out.plots_dir(), d)?;
        Ok(())
    }
}

/// `marsnet link mc` (30-link.md product 2): `--cases N` is `mc.cases`, `--seed S` `mc.seed`.
#[derive(Debug, Clone, Copy, Default)]
pub struct Mc;

impl Study for Mc {
    type Scenario = LinkScenario;
    type Design = McSetup;
    type Record = CaseResult;
    type Results = McResults;

    const INFO: StudyInfo = StudyInfo::monte_carlo("link", "mc", "mc.cases", "mc.seed");
    /// Measured 1.25: 49 KB a case in memory against 39 KB encoded (900 cases).
    const MEMORY_PER_RECORD_BYTE: u64 = 2;

    fn announce(&self, ctx: &Context<'_, LinkScenario>) -> String {
        let sc = ctx.scenario;
        format!(
            "link mc: scenario {}, {} cases{}, seed {}, atmosphere {:?}",
            ctx.scenario_name,
            sc.mc.cases,
            ctx.shard_suffix(),
            sc.mc.seed,
            sc.mc.atmosphere
        )
    }

    fn design(&self, ctx: &Context<'_, LinkScenario>) -> Result<McSetup, StudyError> {
        let sc = ctx.scenario;
        let (eph, entry) = design::ephemeris(sc).map_err(|e| StudyError::input("ephemeris", e))?;
        let d = design::run_parts(sc, &eph, entry, design::LaunchPeriod::Skip)
            .map_err(|e| design_error("nominal design", e))?;
        let entry = d.entry_tdb_s;
        McSetup::new(sc, d, eph, entry).map_err(|e| StudyError::analysis("Monte Carlo set-up", e))
    }

    /// The case's streams come from the set-up's seed, which is the plan's (`mc.seed`).
    fn check_record(&self, record: &CaseResult) -> Result<(), String> {
        crate::mc::record::check(record)
    }

    fn trial(&self, run: Run<'_, Self>, _: u64, index: u64) -> Result<CaseResult, StudyError> {
        run.design
            .run_case(index)
            .map_err(|e| StudyError::analysis("Monte Carlo case", e))
    }

    fn results(&self, run: Run<'_, Self>, records: &[CaseResult]) -> Result<McResults, StudyError> {
        Ok(crate::mc::results_of(
            run.scenario,
            run.design.design(),
            records,
        ))
    }

    fn report(&self, _: &LinkScenario, r: &McResults) -> String {
        report::mc_report(r)
    }

    fn write(&self, done: Done<'_, Self>, out: &mut Outputs<'_>) -> Result<(), StudyError> {
        let (sc, setup, r, records) = (done.scenario, done.design, done.results, done.records);
        let names: Vec<String> = setup
            .design()
            .assets
            .iter()
            .map(|a| a.asset.name.clone())
            .collect();
        let stations: Vec<String> = r.doppler.stations.iter().map(|s| s.name.clone()).collect();
        out.csv("traces.csv", &tables::traces_csv(r))?;
        out.csv("metrics.csv", &tables::metrics_csv(r))?;
        out.csv("doppler_traces.csv", &tables::mc_doppler_csv(r))?;
        let columns = record::Columns {
            assets: &names,
            stations: &stations,
            orbiters: sc.orbiters.len(),
            flybys: sc.flybys.len(),
        };
        out.bytes("cases.csv", record::to_csv(columns, records).as_bytes())?;
        out.bytes("case_traces.f32", &record::traces_bytes(records))?;
        out.bytes("case_doppler.f32", &record::doppler_bytes(records))?;
        foxglove_log::write_mc(out.mcap(), r, records, &[report::mc_headline(r)])?;
        plots::mc::mc(&out.plots_dir(), r)?;
        plots::mc_doppler::mc_doppler(&out.plots_dir(), r, setup.design(), records)?;
        Ok(())
    }
}
