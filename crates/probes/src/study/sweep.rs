//! `target sweep` (Table 1, Figs. 1–2) as a [`Study`] without trials.

use marsnet_engine::{Context, Done, Outputs, Run, Study, StudyError, StudyInfo};

use crate::scenario::{Models, TargetScenario};
use crate::sweep::{SweepResult, SweepSummary, cases, run};
use crate::{foxglove_log, plots, tables};

/// `marsnet target sweep`.
#[derive(Debug, Clone, Copy, Default)]
pub struct Sweep;

/// What a sweep computes: its models and the landing sites of every case.
#[derive(Debug)]
pub struct SweepRun {
    /// The scenario's models.
    pub models: Models,
    /// The sweep.
    pub result: SweepResult,
}

impl Study for Sweep {
    type Scenario = TargetScenario;
    type Design = SweepRun;
    type Record = ();
    type Results = SweepSummary;

    const INFO: StudyInfo = StudyInfo::design("target", "sweep");

    fn announce(&self, ctx: &Context<'_, TargetScenario>) -> String {
        format!(
            "target sweep: scenario {}, {} cases x 4 probes",
            ctx.scenario_name,
            cases(&ctx.scenario.sweep).len()
        )
    }

    fn design(&self, ctx: &Context<'_, TargetScenario>) -> Result<SweepRun, StudyError> {
        let sc = ctx.scenario;
        let models = sc
            .models()
            .map_err(|e| StudyError::input("building the models", e))?;
        let result =
            run(&models, &sc.sweep).map_err(|e| StudyError::analysis("running the sweep", e))?;
        Ok(SweepRun { models, result })
    }

    fn results(&self, run: Run<'_, Self>, _: &[()]) -> Result<SweepSummary, StudyError> {
        Ok(SweepSummary::of(&run.design.result))
    }

    fn report(&self, _: &TargetScenario, results: &SweepSummary) -> String {
        tables::sweep::text(results)
    }

    fn write(&self, done: Done<'_, Self>, out: &mut Outputs<'_>) -> Result<(), StudyError> {
        let (sc, design) = (done.scenario, done.design);
        let r = &design.result;
        out.csv("table1.csv", &tables::sweep::table1_csv(r))?;
        out.csv("landing_sites.csv", &tables::sweep::sites_csv(r))?;
        // The scene shows the first case (the defaults if the sweep has none).
        let (days, cm_s) = r
            .rows
            .first()
            .map(|r| (r.case.separation_days, r.case.vj_cm_s))
            .unwrap_or((1.0, 10.0));
        foxglove_log::write_sweep(out.mcap(), &design.models, r, days, cm_s)
            .map_err(StudyError::output)?;
        plots::sweep(
            &out.plots_dir(),
            r,
            sc.sweep.speeds_separation_days,
            sc.sweep.separations_speed_cm_s,
        )?;
        Ok(())
    }
}
