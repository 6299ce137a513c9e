//! `tcm design` and `tcm mc` as engine studies ([`marsnet_engine::Study`]): the engine owns the
//! scenario, the output folder, samples, seeds, shards, merge, summary.json and the run.mcap
//! header; these impls compute and write the analysis.
//!
//! * [`Design`]: the whole design ([`crate::selection::run_with`]); results
//!   [`DesignSummary`]; files tcms.csv, trajectory.csv, `/tcm/scene` and `/log`, Fig. 7.
//! * [`Mc`]: the design without the contour selection ([`Scope::MonteCarlo`]), its
//!   [`Chain`] and [`McContext`] once; one [`mc::sample`] per trial; results
//!   [`McResults`]; files samples.csv, `/tcm/sample`, `/tcm/bplane/<tcm>` and `/log`, the ΔV
//!   histograms and B-plane scatters.

use marsnet_dynamics::ephemeris::TabulatedEphemeris;
use marsnet_engine::{
    Context, Done, Outputs, Run, Study, StudyError, StudyInfo, all_within, finite,
};

use crate::budget::{self, BudgetResults};
use crate::chain::Chain;
use crate::design::{self, Scope, TcmDesign};
use crate::mc;
use crate::mc::record::SampleRecord;
use crate::mc::results::{self, McContext, McResults};
use crate::scenario::TcmScenario;
use crate::summary::{DesignSummary, design_summary};
use crate::{foxglove_log, plots, report, selection, tables};

/// `tcm design`: Tables 4-5 and Fig. 7.
#[derive(Debug, Clone, Copy, Default)]
pub struct Design;

/// What `tcm design` writes from: the design and the ephemeris it was computed on (the scene
/// draws the planets' paths from it).
#[derive(Debug)]
pub struct DesignRun {
    /// The ephemeris of the design.
    pub ephemeris: TabulatedEphemeris,
    /// The design.
    pub design: TcmDesign,
}

/// The ephemeris of a scenario; a kernel that cannot be read is the input's fault.
fn ephemeris(sc: &TcmScenario) -> Result<(TabulatedEphemeris, f64, f64), StudyError> {
    design::ephemeris(sc).map_err(|e| StudyError::input("setting up the ephemeris", e))
}

impl Study for Design {
    type Scenario = TcmScenario;
    type Design = DesignRun;
    type Record = ();
    type Results = DesignSummary;

    const INFO: StudyInfo = StudyInfo::design("tcm", "design");

    fn announce(&self, ctx: &Context<'_, TcmScenario>) -> String {
        let sc = ctx.scenario;
        format!(
            "tcm design: scenario {}, launch {}, arrival {}, {} TCMs",
            ctx.scenario_name,
            sc.trajectory.launch_utc,
            sc.trajectory.arrival_utc,
            sc.tcms.len()
        )
    }

    fn design(&self, ctx: &Context<'_, TcmScenario>) -> Result<DesignRun, StudyError> {
        let sc = ctx.scenario;
        let (eph, launch, arrival) = ephemeris(sc)?;
        let d = selection::run_with(sc, &eph, launch, arrival)
            .map_err(|e| StudyError::analysis("designing the trajectory", e))?;
        Ok(DesignRun {
            ephemeris: eph,
            design: d,
        })
    }

    fn results(&self, run: Run<'_, Self>, _: &[()]) -> Result<DesignSummary, StudyError> {
        Ok(design_summary(run.scenario, &run.design.design))
    }

    fn report(&self, _: &TcmScenario, results: &DesignSummary) -> String {
        report::design(results).text
    }

    fn write(&self, done: Done<'_, Self>, out: &mut Outputs<'_>) -> Result<(), StudyError> {
        let (run, results) = (done.design, done.results);
        let d = &run.design;
        out.csv("tcms.csv", &tables::tcms_csv(results))?;
        out.csv("trajectory.csv", &tables::trajectory_csv(d))?;
        let lines = report::design(results).summary_lines;
        foxglove_log::write_design(out.mcap(), d, &run.ephemeris, &lines)
            .map_err(StudyError::output)?;
        plots::design(&out.plots_dir(), d)?;
        Ok(())
    }
}

/// `tcm mc`: Tables 6, 10 and 11.
#[derive(Debug, Clone, Copy, Default)]
pub struct Mc;

/// The Monte Carlo design of a scenario and the ephemeris it was computed on: what the points
/// of a trade share when they differ only in keys the design does not read ([`design_key`]).
struct SharedDesign {
    eph: TabulatedEphemeris,
    design: TcmDesign,
}

/// The part of `sc` that [`design::run_with`] (Monte Carlo scope) reads, as a key: everything
/// but `[mc]`, `[gates]`, `[budget]`, the `[[retarget]]` cases and the launch vehicle's
/// command-shutdown keys, which only the chain, the Monte Carlo and `tcm design` read.
fn design_key(sc: &TcmScenario) -> String {
    let mut k = sc.clone();
    k.mc = Default::default();
    k.gates = Default::default();
    k.budget = Default::default();
    k.retargets.clear();
    let inj = crate::scenario::InjectionConfig::default();
    k.injection.pcs = inj.pcs;
    k.injection.capability_sigma_m_s = inj.capability_sigma_m_s;
    k.injection.perigee_altitude_km = inj.perigee_altitude_km;
    // Debug prints every field, f64s in their shortest round-trip form: equal keys, equal
    // design inputs.
    format!("tcm mc design {k:?}")
}

/// What every sample of `tcm mc` shares.
#[derive(Debug)]
pub struct McDesign {
    /// The design (no aimpoint selection).
    pub design: TcmDesign,
    /// The linear chain of the design.
    pub chain: Chain,
    /// The inputs of the statistics (deterministic chain, LinCov, Table 11).
    pub context: McContext,
}

impl Study for Mc {
    type Scenario = TcmScenario;
    type Design = McDesign;
    type Record = SampleRecord;
    type Results = McResults;

    const INFO: StudyInfo = StudyInfo::monte_carlo("tcm", "mc", "mc.samples", "mc.seed");
    /// Measured 9.1: 5.2 KB a sample in memory against 576 B encoded.
    const MEMORY_PER_RECORD_BYTE: u64 = 10;

    fn announce(&self, ctx: &Context<'_, TcmScenario>) -> String {
        let sc = ctx.scenario;
        format!(
            "tcm mc: scenario {}, {} samples{}, seed {}, TCM-1/2 joint optimization {}",
            ctx.scenario_name,
            sc.mc.samples,
            ctx.shard_suffix(),
            sc.mc.seed,
            if sc.mc.joint_tcm12 { "on" } else { "off" }
        )
    }

    fn design(&self, ctx: &Context<'_, TcmScenario>) -> Result<McDesign, StudyError> {
        let sc = ctx.scenario;
        let shared = ctx.shared_or_compute(
            || design_key(sc),
            || -> Result<SharedDesign, StudyError> {
                let (eph, launch, arrival) = ephemeris(sc)?;
                let design = design::run_with(sc, &eph, launch, arrival, Scope::MonteCarlo)
                    .map_err(|e| StudyError::analysis("designing the trajectory", e))?;
                Ok(SharedDesign { eph, design })
            },
        )?;
        let (eph, mut d) = (&shared.eph, shared.design.clone());
        d.mc_retarget = crate::retarget::mc_case(sc, eph, &d).map_err(|e| {
            StudyError::analysis(
                format!("retargeting the landing site at {}", sc.mc.retarget.tcm),
                e,
            )
        })?;
        let chain =
            Chain::new(sc, &d).map_err(|e| StudyError::analysis("setting up the TCM chain", e))?;
        let context = mc::context(sc, &d, &chain)
            .map_err(|e| StudyError::analysis("the deterministic chain and LinCov", e))?;
        Ok(McDesign {
            design: d,
            chain,
            context,
        })
    }

    /// Each TCM's commanded and executed ΔV components within 10 km/s (a correction, not a
    /// transfer); its delivery and flight-path angle deviations are linear-map values (after
    /// TCM-1 they reach 10⁶ km and 10⁴ deg in the default run), so only finite.
    fn check_record(&self, record: &SampleRecord) -> Result<(), String> {
        record.tcms.iter().enumerate().try_for_each(|(k, t)| {
            let name = |f: &str| format!("tcms[{k}].{f}");
            all_within(&name("dv_m_s"), &t.dv_m_s, -1e4, 1e4)?;
            all_within(&name("executed_m_s"), &t.executed_m_s, -1e4, 1e4)?;
            for (i, d) in t.delivery.iter().enumerate() {
                finite(&format!("{}[{i}]", name("delivery")), *d)?;
            }
            finite(&name("dfpa_deg"), t.dfpa_deg)
        })
    }

    fn trial(&self, run: Run<'_, Self>, seed: u64, index: u64) -> Result<SampleRecord, StudyError> {
        mc::sample(&run.design.chain, seed, index)
            .map_err(|e| StudyError::analysis(format!("sample {index}: joint TCM optimization"), e))
    }

    fn results(
        &self,
        run: Run<'_, Self>,
        records: &[SampleRecord],
    ) -> Result<McResults, StudyError> {
        results::results(&run.design.context, records)
            .map_err(|e| StudyError::analysis("statistics", e))
    }

    fn report(&self, sc: &TcmScenario, results: &McResults) -> String {
        report::mc(results, sc.mc.seed)
    }

    fn write(&self, done: Done<'_, Self>, out: &mut Outputs<'_>) -> Result<(), StudyError> {
        let (sc, results, records) = (done.scenario, done.results, done.records);
        out.csv(
            "samples.csv",
            &tables::samples_csv(&results.context.names, records),
        )?;
        let lines: Vec<String> = report::mc(results, sc.mc.seed)
            .lines()
            .map(str::to_string)
            .collect();
        foxglove_log::write_mc(out.mcap(), results, records, &lines).map_err(StudyError::output)?;
        plots::mc(&out.plots_dir(), results, records)?;
        Ok(())
    }
}

/// `tcm budget`: Raofi Table 7, the mission ΔV budget ([`crate::budget`]). A design run: every
/// Monte Carlo of every trajectory runs inside [`Study::design`] (each on rayon).
pub struct Budget;

impl Study for Budget {
    type Scenario = TcmScenario;
    type Design = BudgetResults;
    type Record = ();
    type Results = BudgetResults;

    const INFO: StudyInfo = StudyInfo::design("tcm", "budget");

    fn announce(&self, ctx: &Context<'_, TcmScenario>) -> String {
        let b = &ctx.scenario.budget;
        let n = b.trajectories.len().max(1);
        let runs = 1 + usize::from(!b.retarget.is_off()) + usize::from(!b.delayed_tcm.is_empty());
        format!(
            "tcm budget: scenario {}, {n} {} x {runs} Monte Carlo runs",
            ctx.scenario_name,
            if n == 1 { "trajectory" } else { "trajectories" }
        )
    }

    fn design(&self, ctx: &Context<'_, TcmScenario>) -> Result<BudgetResults, StudyError> {
        let sc = ctx.scenario;
        let list = budget::trajectories(sc, ctx.scenario_name)
            .map_err(|e| StudyError::input("reading the budget's trajectories", e))?;
        let cancelled = || ctx.check_cancel().is_err();
        let mut columns = Vec::with_capacity(list.len());
        for (name, t) in &list {
            ctx.check_cancel()?;
            let c = budget::column(name, t, &cancelled).map_err(|e| match e {
                budget::BudgetError::Interrupted => StudyError::Interrupted,
                e => StudyError::analysis("the budget", e),
            })?;
            columns.push(c);
        }
        Ok(budget::results(columns, sc.mc.dv_allocation_m_s))
    }

    fn results(&self, run: Run<'_, Self>, _: &[()]) -> Result<BudgetResults, StudyError> {
        Ok(run.design.clone())
    }

    fn report(&self, _: &TcmScenario, results: &BudgetResults) -> String {
        report::budget(results)
    }

    fn write(&self, done: Done<'_, Self>, out: &mut Outputs<'_>) -> Result<(), StudyError> {
        out.csv("budget.csv", &tables::budget_csv(done.results))?;
        let lines: Vec<String> = report::budget(done.results)
            .lines()
            .map(str::to_string)
            .collect();
        foxglove_log::write_budget(out.mcap(), &lines).map_err(StudyError::output)?;
        plots::budget(&out.plots_dir(), done.results)?;
        Ok(())
    }
}
