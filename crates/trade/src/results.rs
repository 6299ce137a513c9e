//! The typed results of a trade (summary.json `results`), shared by the study and its figures.

use serde::Serialize;
use serde_json::{Map, Value};

/// One varied key and its values, in summary.json.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParameterOut {
    /// The key.
    pub key: String,
    /// Its values.
    pub values: Vec<Value>,
}

/// One point in summary.json.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointOut {
    /// Its index (row-major over the keys, the first varying slowest).
    pub index: u64,
    /// Its value of each varied key.
    pub values: Map<String, Value>,
    /// Its value of each metric.
    pub metrics: Map<String, Value>,
}

/// The results of a trade (summary.json `results`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TradeResults {
    /// The analysis command of every point.
    pub command: String,
    /// The varied keys and their values.
    pub parameters: Vec<ParameterOut>,
    /// The metric paths.
    pub metrics: Vec<String>,
    /// Every point, in index order.
    pub points: Vec<PointOut>,
}
