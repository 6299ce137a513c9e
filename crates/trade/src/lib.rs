//! `marsnet trade`: run any analysis command over a grid of scenario values and collect chosen
//! result metrics at every point.
//!
//! # Model
//!
//! A trade names an analysis command (`tcm mc`, `target mc`, `link design`, ...), its base
//! scenario (an embedded one or a file, with fixed `set` overrides and an optional trial count
//! and seed), one or more varied keys and the metrics to collect:
//!
//! - each varied key `k_j` takes a list of values `v_j,0 … v_j,(n_j − 1)`, or a range
//!   `from … to` with `count` values `from + (to − from)·i/(count − 1)` (both ends included;
//!   `count = 1` is `from`);
//! - the points are the grid of every combination, `N = Π n_j` of them, numbered row-major
//!   (the first key varies slowest): point `p` takes value index
//!   `i_j = ⌊p / Π_{l>j} n_l⌋ mod n_j` of key `j`;
//! - point `p` is the run of the command on the base scenario with the overrides
//!   `k_j = v_j,i_j` applied after the fixed ones, exactly as
//!   `marsnet COMMAND --set … --set k_j=v_j,i_j` would make it (same seed: a point does not
//!   draw from the trade's streams), computed in memory;
//! - a metric is a path into that run's summary.json `results`: dotted keys, `[i]` for an
//!   array element and `[NAME]` for the element whose `name` is NAME
//!   (`tcms[TCM-6].dv_m_s.p99`); a number, or a boolean as 0/1.
//!
//! A varied key may address one table of an array of tables by its name or index
//! (`tcm[TCM-1].time`, see [`marsnet_scenario::Override::apply`]).
//!
//! The points are the trade's trials: the engine runs them in parallel, in index order, and
//! shards and merges them like any Monte Carlo, so a trade's points equal the same runs made
//! one by one for any thread count and sharding.

mod grid;
mod metric;
mod plots;
mod results;
mod runner;
mod scenario;
mod study;

pub use grid::{Grid, Param};
pub use metric::{MetricError, MetricPath};
pub use results::{ParameterOut, PointOut, TradeResults};
pub use runner::{PointRunner, Runner};
pub use scenario::{MAX_METRICS, MAX_POINTS, MAX_VARIED, TradeFile, TradeScenario, Vary};
pub use study::{MakeRunner, PointRecord, Trade, TradeDesign};
