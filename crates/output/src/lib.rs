//! marsnet outputs: the run's output directory and the files every run writes.
//!
//! * [`dir`] — the output directory, written into a temporary sibling and renamed into place
//!   only when the run succeeds, so a failed run leaves nothing half-written.
//! * [`summary`] — `summary.json` with the run header every command shares.
//! * [`csv`] — CSV tables with a header row carrying units.
//! * [`text`] — aligned text tables for stdout.
//! * [`console`] — notes on stderr that never fail a run.
//! * [`names`] — user-given names as they enter file, column and topic names.
//!
//! * [`mcap_log`] — `run.mcap` for Foxglove.
//! * [`plot`] — figures as SVG and PNG.
//! * [`scene`] — Foxglove message building blocks (scene entities, timestamps, `/log`).

// The plot tests share their figure data with the examples, written against this crate's
// public paths (`marsnet_output::plot::…`).
#[cfg(test)]
extern crate self as marsnet_output;

pub mod console;
pub mod csv;
pub mod dir;
pub mod mcap_log;
pub mod names;
pub mod plot;
pub mod scene;
pub mod summary;
pub mod text;

pub use csv::CsvTable;
pub use dir::{OutputDir, OutputError};
pub use mcap_log::{McapError, McapLog, RunMetadata};
pub use summary::{RunInfo, sha256_hex};
pub use text::TextTable;
