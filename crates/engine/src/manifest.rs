//! The shard manifest `shard.json`: what a shard is and the hashes that `merge` verifies.

use std::path::Path;

use marsnet_stats::Shard;
use serde::{Deserialize, Serialize};

use crate::error::EngineError;

/// File name of the manifest in a shard folder.
pub const MANIFEST_FILE: &str = "shard.json";

/// The manifest format this engine writes and reads.
pub const MANIFEST_FORMAT: u32 = 1;

/// What one shard of a Monte Carlo run holds.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShardManifest {
    /// Manifest format ([`MANIFEST_FORMAT`]).
    pub format: u32,
    /// The command, e.g. `target mc`.
    pub command: String,
    /// marsnet version that wrote the shard.
    pub marsnet_version: String,
    /// The scenario's name (embedded name or file).
    pub scenario: String,
    /// SHA-256 of the shard's config.toml.
    pub config_sha256: String,
    /// Seed of the per-trial streams.
    pub seed: u64,
    /// This shard, `K/N`.
    pub shard: Shard,
    /// Trials of the whole run.
    pub total_trials: u64,
    /// Records in this shard.
    pub records: u64,
    /// The record file's name.
    pub records_file: String,
    /// SHA-256 of the record file.
    pub records_sha256: String,
}

/// The most bytes a manifest may have (one is a few hundred).
const MAX_MANIFEST_BYTES: u64 = 64 * 1024;

/// Read and parse `dir/shard.json` (a regular file of at most 64 KiB).
///
/// # Errors
/// [`EngineError::Shard`] naming the folder when the file is missing or malformed.
pub fn read_manifest(dir: &Path) -> Result<ShardManifest, EngineError> {
    let path = dir.join(MANIFEST_FILE);
    let bad = |message: String| EngineError::Shard {
        dir: dir.to_path_buf(),
        message,
    };
    let text =
        marsnet_scenario::read::read_text_capped(&path, MAX_MANIFEST_BYTES).map_err(|e| {
            bad(format!(
                "cannot read {MANIFEST_FILE} ({e}); is this the output of a `--shard K/N` run?"
            ))
        })?;
    let m: ShardManifest = serde_json::from_str(&text)
        .map_err(|e| bad(format!("{MANIFEST_FILE} is not a shard manifest: {e}")))?;
    if m.format != MANIFEST_FORMAT {
        return Err(bad(format!(
            "{MANIFEST_FILE} has format {}, this marsnet reads format {MANIFEST_FORMAT}",
            m.format
        )));
    }
    Ok(m)
}
