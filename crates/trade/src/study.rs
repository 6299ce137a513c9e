//! `marsnet trade` as a [`Study`]: the grid points are its trials, so the engine runs them in
//! parallel, shards and merges them.

use marsnet_engine::{
    Context, Done, Outputs, Plan, Run, ScenarioChoice, Study, StudyError, StudyInfo,
};
use marsnet_output::scene::log_message;
use marsnet_output::{CsvTable, TextTable};
use marsnet_scenario::Override;
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::grid::{Grid, inline};
use crate::metric::MetricPath;
use crate::results::{ParameterOut, PointOut, TradeResults};
use crate::runner::PointRunner;
use crate::scenario::{MAX_METRICS, MAX_TRADE_TRIALS, TradeFile};

/// Builds the runner of an analysis command (`"tcm mc"`) on a base scenario: the catalogue of
/// the binary, which knows every study.
pub type MakeRunner = fn(&str, &ScenarioChoice) -> Result<Box<dyn PointRunner>, String>;

/// `marsnet trade`.
#[derive(Clone, Copy)]
pub struct Trade {
    make: MakeRunner,
}

impl Trade {
    /// A trade whose points are run by the runners `make` builds.
    pub const fn new(make: MakeRunner) -> Self {
        Self { make }
    }
}

/// What every point shares: the runner, the grid, the fixed overrides and the metrics.
pub struct TradeDesign {
    /// Runs the command at a point.
    pub runner: Box<dyn PointRunner>,
    /// The points.
    pub grid: Grid,
    /// The overrides of every point (the fixed `set`, then the trial count and seed).
    pub base: Vec<Override>,
    /// The metrics.
    pub metrics: Vec<MetricPath>,
}

/// One point: its index and metric values (in the order of the trade's metrics).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointRecord {
    /// The point's index in the grid.
    pub point: u64,
    /// The metric values (NaN where the results hold `null`).
    pub metrics: Vec<f64>,
}

fn json(v: &toml::Value) -> Value {
    serde_json::to_value(v).unwrap_or(Value::Null)
}

fn number(x: f64) -> Value {
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}

impl TradeDesign {
    /// `key=value, …` of point `p`, for messages and the MCAP log.
    pub fn describe(&self, p: usize) -> String {
        self.grid
            .params
            .iter()
            .zip(self.grid.values(p))
            .map(|(param, v)| format!("{}={}", param.key, inline(v)))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl Study for Trade {
    type Scenario = TradeFile;
    type Design = TradeDesign;
    type Record = PointRecord;
    type Results = TradeResults;

    /// `--trials`/`--seed` (and Python's `trials=`/`seed=`) set the points' trial count and
    /// seed (`trade.trials`, `trade.seed`); the trade's own plan is its grid ([`Study::plan`]).
    const INFO: StudyInfo = StudyInfo::monte_carlo("trade", "", "trade.trials", "trade.seed");

    fn plan(sc: &TradeFile) -> Result<Option<Plan>, StudyError> {
        Ok(Some(Plan {
            trials: sc.trade.points(),
            seed: sc.trade.seed.unwrap_or(0),
        }))
    }

    fn announce(&self, ctx: &Context<'_, TradeFile>) -> String {
        let t = &ctx.scenario.trade;
        let keys: Vec<String> = t
            .vary
            .iter()
            .map(|v| format!("{} ({})", v.key, v.len()))
            .collect();
        format!(
            "trade: `{}` over {} points ({}), {} metric{}{}",
            t.command,
            t.points(),
            keys.join(" x "),
            t.metrics.len(),
            if t.metrics.len() == 1 { "" } else { "s" },
            ctx.shard_suffix()
        )
    }

    fn design(&self, ctx: &Context<'_, TradeFile>) -> Result<TradeDesign, StudyError> {
        let t = &ctx.scenario.trade;
        let command = t.command.split_whitespace().collect::<Vec<_>>().join(" ");
        let choice = match (&t.scenario, &t.config) {
            (_, Some(path)) => ScenarioChoice::File(path.into()),
            (Some(name), None) => ScenarioChoice::Embedded(name.clone()),
            (None, None) => ScenarioChoice::Default,
        };
        let runner =
            (self.make)(&command, &choice).map_err(|e| StudyError::input("trade.command", e))?;
        let mut base: Vec<Override> = t
            .set
            .iter()
            .map(|s| Override::new(s).map_err(|e| StudyError::input(format!("trade.set `{s}`"), e)))
            .collect::<Result<_, _>>()?;
        for (value, which) in [(t.trials, 0), (t.seed, 1)] {
            let Some(v) = value else { continue };
            let Some(keys) = runner.trial_keys() else {
                return Err(StudyError::input(
                    if which == 0 {
                        "trade.trials"
                    } else {
                        "trade.seed"
                    },
                    format!("`{command}` has no trials"),
                ));
            };
            let key = if which == 0 { keys.0 } else { keys.1 };
            base.push(
                Override::new(&format!("{key}={v}"))
                    .map_err(|e| StudyError::input("trade.trials", e))?,
            );
        }
        if let Some(per_point) = runner.trials_at(&base)? {
            let total = t.points().saturating_mul(per_point);
            if total > MAX_TRADE_TRIALS {
                return Err(StudyError::input(
                    "trade.trials",
                    format!(
                        "{} points × {per_point} trials = {total} trials; at most \
                         {MAX_TRADE_TRIALS} in one trade (fewer points or trials)",
                        t.points()
                    ),
                ));
            }
        }
        let metrics = t
            .metrics
            .iter()
            .map(|m| {
                m.parse::<MetricPath>()
                    .map_err(|e| StudyError::input("trade.metrics", e))
            })
            .collect::<Result<_, _>>()?;
        Ok(TradeDesign {
            runner,
            grid: Grid::of(t),
            base,
            metrics,
        })
    }

    fn trial(&self, run: Run<'_, Self>, _seed: u64, index: u64) -> Result<PointRecord, StudyError> {
        let d = run.design;
        let p = usize::try_from(index).map_err(|e| StudyError::analysis("point index", e))?;
        let what = || format!("point {index} ({})", d.describe(p));
        let mut overrides = d.base.clone();
        overrides.extend(
            d.grid
                .overrides(p)
                .map_err(|e| StudyError::input(what(), e))?,
        );
        let results = d.runner.run(&overrides).map_err(|e| match e {
            StudyError::Input { .. } => StudyError::input(what(), e),
            e => StudyError::analysis(what(), e),
        })?;
        let metrics = d
            .metrics
            .iter()
            .map(|m| m.get(&results))
            .collect::<Result<Vec<f64>, _>>()
            .map_err(|e| StudyError::input(what(), e))?;
        Ok(PointRecord {
            point: index,
            metrics,
        })
    }

    fn check_record(&self, r: &PointRecord) -> Result<(), String> {
        if r.metrics.is_empty() || r.metrics.len() > MAX_METRICS {
            return Err(format!(
                "metrics: {} values, a trade has 1 to {MAX_METRICS}",
                r.metrics.len()
            ));
        }
        Ok(())
    }

    fn results(
        &self,
        run: Run<'_, Self>,
        records: &[PointRecord],
    ) -> Result<TradeResults, StudyError> {
        let d = run.design;
        let names: Vec<String> = d.metrics.iter().map(|m| m.as_str().to_string()).collect();
        let points = records
            .iter()
            .map(|r| {
                let p = usize::try_from(r.point).unwrap_or(usize::MAX);
                if p >= d.grid.len() || r.metrics.len() != names.len() {
                    return Err(StudyError::analysis(
                        "collecting the points",
                        format!("point {} does not belong to this trade's grid", r.point),
                    ));
                }
                let values = d
                    .grid
                    .params
                    .iter()
                    .zip(d.grid.values(p))
                    .map(|(param, v)| (param.key.clone(), json(v)))
                    .collect();
                let metrics = names
                    .iter()
                    .zip(&r.metrics)
                    .map(|(n, &x)| (n.clone(), number(x)))
                    .collect();
                Ok(PointOut {
                    index: r.point,
                    values,
                    metrics,
                })
            })
            .collect::<Result<_, _>>()?;
        Ok(TradeResults {
            command: d.runner.command(),
            parameters: d
                .grid
                .params
                .iter()
                .map(|p| ParameterOut {
                    key: p.key.clone(),
                    values: p.values.iter().map(json).collect(),
                })
                .collect(),
            metrics: names,
            points,
        })
    }

    fn report(&self, _: &TradeFile, r: &TradeResults) -> String {
        let keys: Vec<&str> = r.parameters.iter().map(|p| p.key.as_str()).collect();
        let header: Vec<String> = std::iter::once("point".to_string())
            .chain(keys.iter().map(|k| k.to_string()))
            .chain(r.metrics.iter().cloned())
            .collect();
        let mut t = TextTable::new(
            format!("trade of `{}`: {} points", r.command, r.points.len()),
            header,
        );
        for p in &r.points {
            let cells: Vec<String> = std::iter::once(p.index.to_string())
                .chain(keys.iter().map(|k| cell(&p.values[*k])))
                .chain(r.metrics.iter().map(|m| cell(&p.metrics[m])))
                .collect();
            t.push(cells);
        }
        t.to_string()
    }

    fn write(&self, done: Done<'_, Self>, out: &mut Outputs<'_>) -> Result<(), StudyError> {
        let r = done.results;
        let header: Vec<String> = std::iter::once("point".to_string())
            .chain(r.parameters.iter().map(|p| p.key.clone()))
            .chain(r.metrics.iter().cloned())
            .collect();
        let mut csv = CsvTable::new(header);
        for p in &r.points {
            let mut row: Vec<marsnet_output::csv::Cell> = vec![(p.index as i64).into()];
            for param in &r.parameters {
                row.push(match &p.values[&param.key] {
                    Value::Number(n) => n.as_f64().unwrap_or(f64::NAN).into(),
                    Value::String(s) => s.clone().into(),
                    other => other.to_string().into(),
                });
            }
            for m in &r.metrics {
                row.push(p.metrics[m].as_f64().unwrap_or(f64::NAN).into());
            }
            csv.push(row);
        }
        out.csv("trade.csv", &csv)?;
        for p in &r.points {
            let t_ns = p.index * 1_000_000_000;
            let text = serde_json::to_string(&serde_json::json!({
                "point": p.index, "values": p.values, "metrics": p.metrics
            }))
            .map_err(StudyError::output)?;
            out.mcap()
                .write("/trade/point", t_ns, &log_message(t_ns, true, text))?;
        }
        crate::plots::write(&out.plots_dir(), r)?;
        Ok(())
    }
}

fn cell(v: &Value) -> String {
    match v {
        Value::Number(n) => {
            let x = n.as_f64().unwrap_or(f64::NAN);
            if x == x.trunc() && x.abs() < 1e9 {
                format!("{x}")
            } else {
                format!("{x:.6}")
            }
        }
        Value::String(s) => s.clone(),
        Value::Null => "—".into(),
        other => other.to_string(),
    }
}
