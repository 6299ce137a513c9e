//! `target design` (Section V, Table 2, Figs. 3, 4, 6) as a [`Study`] without trials.

use marsnet_engine::{Context, Done, Outputs, Run, Study, StudyError, StudyInfo};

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

    const INFO: StudyInfo = StudyInfo::design("target", "design");

    fn announce(&self, ctx: &Context<'_, TargetScenario>) -> String {
        let cfg = &ctx.scenario.design;
        format!(
            "target design: scenario {}, {} pairs, {} jettison times per curve, V_j = {} m/s",
            ctx.scenario_name,
            cfg.pairs.len(),
            cfg.curve_points,
            cfg.jettison_speed_m_s
        )
    }

    fn design(&self, ctx: &Context<'_, TargetScenario>) -> Result<DesignRun, StudyError> {
        let sc = ctx.scenario;
        let models = sc
            .models()
            .map_err(|e| StudyError::input("building the models", e))?;
        let report = report(&models, &sc.design)
            .map_err(|e| StudyError::analysis("designing the network", e))?;
        Ok(DesignRun { models, report })
    }

    fn results(&self, run: Run<'_, Self>, _: &[()]) -> Result<DesignSummary, StudyError> {
        Ok(DesignSummary::of(&run.design.report))
    }

    fn report(&self, _: &TargetScenario, results: &DesignSummary) -> String {
        tables::design::text(results)
    }

    fn write(&self, done: Done<'_, Self>, out: &mut Outputs<'_>) -> Result<(), StudyError> {
        let (sc, design, results) = (done.scenario, done.design, done.results);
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
