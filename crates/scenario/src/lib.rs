//! Scenario files: TOML with units in the key names, layered as
//! *defaults* (each analysis's `Default`) ← *file* (`--config FILE` or an embedded scenario) ←
//! *overrides* (`--set key=value`, applied in order).
//!
//! Every error names where the bad value came from — the file and line, or the `--set`
//! argument — the key, and what is allowed:
//!
//! ```text
//! scenario `my.toml`, line 7, key `probe.beta_kg_m2`: must be finite and > 0 (got -10)
//! scenario `my.toml`, line 3: unknown field `bta_kg_m2`, expected one of `beta_kg_m2`, ...
//! --set probe.beta_kg_m2=abc: invalid type: string "abc", expected f64
//! ```
//!
//! Analyses define their scenario as a serde struct with `#[serde(default, deny_unknown_fields)]`
//! and implement [`Validate`] for value ranges, one line per check on a [`Checks`] collector.
//!
//! Numeric table files (atmosphere tables, antenna patterns) are read by [`table`]: one reader
//! with the same located errors (file, line, column, what is allowed) and a file-size cap.
//!
//! Modules: [`read`] (bounded reads of regular files), `load` (layering), `overrides` (`--set`), `locate` (key → line), `validate`
//! ([`Validate`], [`Invalid`], [`Checks`], [`Rule`], [`resolve_path`]), `embedded` (compiled-in
//! scenarios), `error`, [`table`] (numeric text tables).

mod embedded;
mod error;
mod load;
mod locate;
mod overrides;
pub mod read;
pub mod table;
mod validate;

pub use embedded::{EmbeddedScenario, embedded, embedded_for, embedded_scenarios};
pub use error::ScenarioError;
pub use load::{Loaded, Origin, Source, load, load_embedded, unsigned_at};
pub use locate::line_of_key;
pub use overrides::{Override, OverrideError};
pub use read::ReadError;
pub use table::{TableError, TableLayout, TextTable};
pub use validate::{CheckedValue, Checks, Invalid, Rule, Validate, resolve_path};
