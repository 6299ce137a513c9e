//! The trade's scenario: a study file's `[trade]` table (or the same built from the command
//! line).

use marsnet_scenario::{Checks, Invalid, Validate, resolve_path};
use serde::{Deserialize, Serialize};

/// The most varied keys of one trade.
pub const MAX_VARIED: usize = 4;
/// The most points of one trade (the product of the value counts).
pub const MAX_POINTS: u64 = 10_000;
/// The most values of one varied key.
pub const MAX_VALUES: u64 = 1_000;
/// The most metrics of one trade.
pub const MAX_METRICS: usize = 50;
/// The most characters of a metric path (it names a plot file).
pub const MAX_METRIC_CHARS: usize = 128;
/// The most fixed overrides.
pub const MAX_SETS: usize = 200;
/// The most trials of one trade, all points together (the largest single Monte Carlo run).
pub const MAX_TRADE_TRIALS: u64 = 10_000_000;

/// A study file: its `[trade]` table.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TradeFile {
    /// The trade.
    pub trade: TradeScenario,
}

/// One trade: the command, its base scenario, the varied keys and the metrics.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TradeScenario {
    /// The analysis command, e.g. `"tcm mc"`.
    pub command: String,
    /// An embedded scenario by name (default: the command's own).
    pub scenario: Option<String>,
    /// A scenario file (relative to the study file).
    pub config: Option<String>,
    /// Fixed overrides of every point, `key=value` as `--set` takes them.
    pub set: Vec<String>,
    /// The command's trial count (`--trials`/`--samples`/`--cases`) at every point.
    pub trials: Option<u64>,
    /// The command's seed at every point.
    pub seed: Option<u64>,
    /// The varied keys.
    pub vary: Vec<Vary>,
    /// The metrics: paths into each point's summary.json `results`.
    pub metrics: Vec<String>,
}

/// One varied key: a list of values, or a range with a count.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Vary {
    /// The scenario key, e.g. `mc.vj_uniform_fraction` or `tcm[TCM-1].time`.
    pub key: String,
    /// The values (any TOML values: numbers, strings, booleans, arrays).
    pub values: Option<Vec<toml::Value>>,
    /// Range start (with `to` and `count`).
    pub from: Option<f64>,
    /// Range end, included.
    pub to: Option<f64>,
    /// Number of values of the range, ends included.
    pub count: Option<u64>,
}

impl Vary {
    /// The number of values (0 when malformed; validation says why).
    pub fn len(&self) -> u64 {
        match (&self.values, self.count) {
            (Some(v), None) => v.len() as u64,
            (None, Some(n)) => n,
            _ => 0,
        }
    }

    /// Whether the key has no values.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

impl std::str::FromStr for Vary {
    type Err = String;

    /// `KEY=[v1, v2, …]` (a TOML array of values) or `KEY=FROM..TO:COUNT` (a range, ends
    /// included), as `--vary` takes it.
    fn from_str(s: &str) -> Result<Self, String> {
        let usage =
            "write KEY=[v1, v2, ...] (values) or KEY=FROM..TO:COUNT (a range, ends included)";
        let o = marsnet_scenario::Override::new(s).map_err(|e| format!("{e}; {usage}"))?;
        let key = o.key();
        match o.value {
            toml::Value::Array(values) => Ok(Self {
                key,
                values: Some(values),
                ..Self::default()
            }),
            toml::Value::String(spec) => {
                let range = spec.split_once("..").and_then(|(from, rest)| {
                    // `10...12` is not a range from 10 to .12: the ends are plain numbers.
                    if rest.starts_with('.') || from.trim_end().ends_with('.') {
                        return None;
                    }
                    let (to, count) = rest.split_once(':')?;
                    Some((
                        from.trim().parse::<f64>().ok()?,
                        to.trim().parse::<f64>().ok()?,
                        count.trim().parse::<u64>().ok()?,
                    ))
                });
                match range {
                    Some((from, to, count)) => Ok(Self {
                        key,
                        from: Some(from),
                        to: Some(to),
                        count: Some(count),
                        ..Self::default()
                    }),
                    None => Err(format!("`{s}`: {usage}")),
                }
            }
            _ => Err(format!("`{s}`: {usage}")),
        }
    }
}

impl TradeScenario {
    /// This trade as the engine's scenario: a study file's text (a `[trade]` table) that the
    /// engine loads and validates like any file (a trade described on the command line).
    ///
    /// # Errors
    /// A value TOML cannot write.
    pub fn choice(&self) -> Result<marsnet_engine::ScenarioChoice, toml::ser::Error> {
        Ok(marsnet_engine::ScenarioChoice::Text {
            name: "the trade's flags (COMMAND, --vary, --metric, --set, --trials, --seed)".into(),
            text: toml::to_string(&TradeFile {
                trade: self.clone(),
            })?,
        })
    }

    /// The number of grid points (0 when a key has no values).
    pub fn points(&self) -> u64 {
        self.vary
            .iter()
            .map(Vary::len)
            .try_fold(1u64, |acc, n| acc.checked_mul(n))
            .unwrap_or(u64::MAX)
    }
}

impl Validate for TradeFile {
    fn validate(&self) -> Vec<Invalid> {
        Checks::collect(|c| {
            let mut c = c.section("trade");
            let t = &self.trade;
            if t.command.split_whitespace().count() == 0 {
                c.push(
                    "command",
                    "name the analysis command, e.g. \"tcm mc\", \"target mc\", \"link design\"",
                );
            }
            if t.scenario.is_some() && t.config.is_some() {
                c.push(
                    "config",
                    "give scenario (an embedded name) or config (a file), not both",
                );
            }
            if t.set.len() > MAX_SETS {
                c.push("set", format!("at most {MAX_SETS} overrides"));
            }
            if t.vary.is_empty() || t.vary.len() > MAX_VARIED {
                c.push("vary", format!("vary 1 to {MAX_VARIED} keys"));
            }
            for (i, v) in t.vary.iter().enumerate() {
                let mut c = c.section(format!("vary[{i}]"));
                if v.key.trim().is_empty() || v.key.contains('=') {
                    c.push("key", "a dotted scenario key, e.g. mc.vj_uniform_fraction");
                }
                match (&v.values, v.from, v.to, v.count) {
                    (Some(values), None, None, None) => {
                        if values.is_empty() || values.len() as u64 > MAX_VALUES {
                            c.push("values", format!("1 to {MAX_VALUES} values"));
                        }
                    }
                    (None, Some(from), Some(to), Some(count)) => {
                        if !from.is_finite() || !to.is_finite() {
                            c.push("from", "from and to are finite numbers");
                        }
                        if count == 0 || count > MAX_VALUES {
                            c.push("count", format!("1 to {MAX_VALUES} values"));
                        }
                    }
                    _ => c.push(
                        "values",
                        "give values = [...], or from, to and count (a range, ends included)",
                    ),
                }
                if t.vary[..i].iter().any(|w| w.key == v.key) {
                    c.push("key", format!("`{}` is varied twice", v.key));
                }
            }
            if t.points() > MAX_POINTS {
                c.push(
                    "vary",
                    format!("{} points; at most {MAX_POINTS}", t.points()),
                );
            }
            if t.metrics.is_empty() || t.metrics.len() > MAX_METRICS {
                c.push(
                    "metrics",
                    format!("1 to {MAX_METRICS} paths into results, e.g. \"total_dv_m_s.p99\""),
                );
            }
            let mut stems = std::collections::BTreeSet::new();
            for (i, m) in t.metrics.iter().enumerate() {
                if let Err(e) = m.parse::<crate::MetricPath>() {
                    c.push(format!("metrics[{i}]"), e.to_string());
                } else if m.chars().count() > MAX_METRIC_CHARS {
                    c.push(
                        format!("metrics[{i}]"),
                        format!("at most {MAX_METRIC_CHARS} characters (it names a plot file)"),
                    );
                } else if !stems.insert(crate::plots::slug(m)) {
                    c.push(
                        format!("metrics[{i}]"),
                        format!("`{m}` names the same plot file as an earlier metric"),
                    );
                }
            }
            if let Some(n) = t.trials
                && (n == 0 || i64::try_from(n).is_err())
            {
                c.push("trials", "a whole number ≥ 1");
            } else if let Some(n) = t.trials
                && t.points().saturating_mul(n) > MAX_TRADE_TRIALS
            {
                c.push(
                    "trials",
                    format!(
                        "{} points × {n} trials = {} trials; at most {MAX_TRADE_TRIALS} in one trade",
                        t.points(),
                        t.points().saturating_mul(n)
                    ),
                );
            }
            if let Some(s) = t.seed
                && i64::try_from(s).is_err()
            {
                c.push("seed", format!("at most {}", i64::MAX));
            }
        })
    }

    fn resolve_paths(&mut self, base: &std::path::Path) {
        resolve_path(&mut self.trade.config, base);
    }
}
