//! marsnet's analysis engine: one trait that every analysis implements ([`Study`]) and one
//! driver that runs it ([`run`]), shards it and merges the shards ([`merge`]).
//!
//! # Data flow
//!
//! ```text
//! scenario (embedded | --config FILE) ← --set K=V ← --trials/--seed
//!   │ marsnet_scenario::load          (typed, validated, resolved config.toml)
//!   ▼
//! Study::design(context)              once: what every trial shares
//!   ▼
//! Study::trial(run, seed, index)      for the indices of --shard K/N, on rayon, each from its
//!   │                                 own stream (seed, index); results in index order
//!   ▼
//! Study::results(run, records)        typed results: everything a user sees as a result
//!   ▼
//! Study::write(done, Outputs)         CSV tables, run.mcap topics, plots (sinks of typed data)
//!   ▼
//! engine: config.toml, summary.json (header + results), run.mcap header/metadata/attachment,
//!         shard.json + records.msgpack for a shard; the staged folder is committed, then
//!         Study::report(results) is returned for the caller to print
//! ```
//!
//! `merge` reads the shards' manifests ([`ShardManifest`]), verifies them (same command,
//! version, scenario hash and seed; shards exactly 1..N; the SHA-256 of every record file and
//! config.toml), re-runs [`Study::design`] from the shards' config.toml, concatenates the
//! records by index and calls the same `results` and `write`: a merged run writes exactly the
//! files of the unsharded run.
//!
//! # Reproducibility contract
//!
//! A trial is a pure function of `(design, seed, index)`: [`Study::trial`] builds its own
//! random stream from `(seed, index)`. The driver hands `results` the records in index order, so
//! every statistic is independent of the thread count and of the sharding.
//!
//! # Adding an analysis
//!
//! One crate with a scenario type (serde + [`marsnet_scenario::Validate`]), a design, a record
//! and a results type, and one `impl Study`; the binary adds a subcommand that calls [`run`]
//! with it and a `merge` arm. See `tests/toy_drop.rs` for a complete analysis in one file.

mod compute;
mod error;
mod manifest;
mod memory;
mod merge;
mod outputs;
mod record_check;
mod records;
mod request;
mod run;
mod shared;
mod study;

pub use compute::{Computed, compute, plan};
pub use error::{EngineError, StudyError, error_chain};
pub use manifest::{MANIFEST_FILE, ShardManifest, read_manifest};
pub use marsnet_output::dir::{MARKER_FILE, remove_staging_on_signals};
pub use merge::{MAX_RECORD_BYTES, MAX_TRIALS, Verify, merge};
pub use outputs::Outputs;
pub use record_check::{all_within, finite, within};
pub use records::RECORDS_FILE;
pub use request::{RunRequest, ScenarioChoice, Ui};
pub use run::{Finished, run};
pub use shared::SharedStore;
pub use study::{Context, Done, Plan, Run, Study, StudyInfo, TrialKeys, plan_at_keys};

/// The marsnet version written into every output (the workspace version).
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
