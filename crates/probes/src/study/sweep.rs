//! `target sweep` (Table 1, Figs. 1–2) as a [`Study`] without trials.

use marsnet_engine::{Context, Outputs, Plan, Study, StudyError, StudyInfo};
use marsnet_stats::Shard;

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

    fn info(&self) -> StudyInfo {
        StudyInfo {
            command: "target",
            subcommand: "sweep",
            trials: None,
        }
    }

    fn plan(&self, _: &TargetScenario) -> Option<Plan> {
        None
    }

    fn announce(&self, sc: &TargetScenario, scenario_name: &str, _: Shard) -> String {
        format!(
            "target sweep: scenario {scenario_name}, {} cases x 4 probes",
            cases(&sc.sweep).len()
        )
    }

    fn design(&self, sc: &TargetScenario, _: &Context) -> Result<SweepRun, StudyError> {
        let models = sc
            .models()
            .map_err(|e| StudyError::input("building the models", e))?;
        let result =
            run(&models, &sc.sweep).map_err(|e| StudyError::analysis("running the sweep", e))?;
        Ok(SweepRun { models, result })
    }

    fn trial(&self, _: &TargetScenario, _: &SweepRun, _: u64, _: u64) -> Result<(), StudyError> {
        Ok(())
    }

    fn results(
        &self,
        _: &TargetScenario,
        design: &SweepRun,
        _: &[()],
    ) -> Result<SweepSummary, StudyError> {
        Ok(SweepSummary::of(&design.result))
    }

    fn report(&self, _: &TargetScenario, results: &SweepSummary) -> String {
        tables::sweep::text(results)
    }

    fn write(
        &self,
        sc: &TargetScenario,
        design: &SweepRun,
        _: &SweepSummary,
        _: &[()],
        out: &mut Outputs<'_>,
    ) -> Result<(), StudyError> {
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
