//! `target design` (Section V, Table 2, Figs. 3, 4, 6) as a [`Study`] without trials.

use marsnet_engine::{Context, Outputs, Plan, Study, StudyError, StudyInfo};
use marsnet_stats::Shard;

use crate::delivery::Delivery;
use crate::design_report::{DesignReport, DesignSummary, report};
use crate::scenario::{Models, TargetScenario};
use crate::{foxglove_log, plots, tables};

/// `marsnet target design`.
#[derive(Debug, Clone, Copy, Default)]
pub struct Design;

/// What a design run computes: its models and the design, demonstration and linearity study.
#[derive(Debug)]
pub struct DesignRun {
    /// The scenario's models.
    pub models: Models,
    /// Network, Fig. 3 and Fig. 4.
    pub report: DesignReport,
}

impl Study for Design {
    type Scenario = TargetScenario;
    type Design = DesignRun;
    type Record = ();
    type Results = DesignSummary;

    fn info(&self) -> StudyInfo {
        StudyInfo {
            command: "target",
            subcommand: "design",
            trials: None,
        }
    }

    fn plan(&self, _: &TargetScenario) -> Option<Plan> {
        None
    }

    fn announce(&self, sc: &TargetScenario, scenario_name: &str, _: Shard) -> String {
        let cfg = &sc.design;
        format!(
            "target design: scenario {scenario_name}, {} pairs, {} jettison times per curve, V_j = {} m/s",
            cfg.pairs.len(),
            cfg.curve_points,
            cfg.jettison_speed_m_s
        )
    }

    fn design(&self, sc: &TargetScenario, _: &Context) -> Result<DesignRun, StudyError> {
        let models = sc
            .models()
            .map_err(|e| StudyError::input("building the models", e))?;
        let report = report(&models, &sc.design)
            .map_err(|e| StudyError::analysis("designing the network", e))?;
        Ok(DesignRun { models, report })
    }

    fn trial(&self, _: &TargetScenario, _: &DesignRun, _: u64, _: u64) -> Result<(), StudyError> {
        Ok(())
    }

    fn results(
        &self,
        _: &TargetScenario,
        design: &DesignRun,
        _: &[()],
    ) -> Result<DesignSummary, StudyError> {
        Ok(DesignSummary::of(&design.report))
    }

    fn report(&self, _: &TargetScenario, results: &DesignSummary) -> String {
        tables::design::text(results)
    }

    fn write(
        &self,
        sc: &TargetScenario,
        design: &DesignRun,
        results: &DesignSummary,
        _: &[()],
        out: &mut Outputs<'_>,
    ) -> Result<(), StudyError> {
        let r = &design.report;
        out.csv("table2.csv", &tables::design::table2_csv(r))?;
        out.csv("fig3_demo.csv", &tables::design::demo_csv(r))?;
        out.csv("fig4_linearity.csv", &tables::design::linearity_csv(r))?;
        out.csv("fig6_curves.csv", &tables::design::curves_csv(r))?;
        let models = &design.models;
        let d = Delivery::new(models).with_tolerances(sc.design.tolerances(&models.tolerances));
        foxglove_log::write_design(out.mcap(), &d, &r.network).map_err(StudyError::output)?;
        plots::design(
            &out.plots_dir(),
            r,
            &results.linearity_limits,
            sc.design.jettison_speed_m_s,
        )?;
        Ok(())
    }
}
