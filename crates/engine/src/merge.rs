//! `merge`: the shards of one Monte Carlo run back into the result of the unsharded run.
//!
//! Verified, not trusted: every shard's manifest must name this study, this marsnet version,
//! the same scenario hash, seed, shard count and trial count; the shards must be exactly
//! 1..N; each shard's config.toml and record file must hash to what its manifest says; each
//! shard must hold exactly its trials (`t mod N = K − 1`); every record must pass the study's
//! [`Study::check_record`] (finite, physical values). Then the design is recomputed from the
//! shards' config.toml and the trials are computed again and compared bit for bit with their
//! records ([`Verify`]: every trial by default, so a forged hash hides no edited record; or a
//! random sample of each shard for a merge that must cost less than the run), and the same
//! `results` and `write` as an unsharded run are called.
//!
//! Every file is read as a regular file with a size bound: shard.json and config.toml at most
//! the scenario-file limit, the records at most [`MAX_RECORD_BYTES`] per record the manifest
//! declares; shard counts are bounded by [`Shard::MAX_COUNT`] and trial counts by
//! [`MAX_TRIALS`], so no manifest can make a merge allocate without bound.

use std::path::{Path, PathBuf};
use std::time::Instant;

use marsnet_output::{OutputDir, sha256_hex};
use marsnet_scenario::{Origin, Source, load};
use marsnet_stats::Shard;

use crate::compute::plan;
use crate::error::EngineError;
use crate::manifest::{ShardManifest, read_manifest};
use crate::records;
use crate::request::Ui;
use crate::run::{Finished, Staged, commit, study_error};
use crate::study::{Context, Done, Run, Study};

/// The most trials a merged run may have (the largest trial count any analysis accepts).
pub const MAX_TRIALS: u64 = 10_000_000;

/// The most bytes one encoded record may take in a shard's record file.
pub const MAX_RECORD_BYTES: u64 = 1 << 20;

/// How much of a shard's records `merge` computes again and compares bit for bit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Verify {
    /// Every record (the default): one edited record in any shard is found.
    #[default]
    All,
    /// A random sample of this many records of each shard (all when a shard has fewer): one
    /// edited record among n is found with probability min(1, m/n), a fraction f of them
    /// with probability at least 1 − (1 − f)^m. The sample is drawn afresh on every merge, so
    /// it cannot be known in advance.
    Sample(u64),
}

impl std::str::FromStr for Verify {
    type Err = EngineError;

    /// `all` or `sample=M` (M ≥ 1).
    fn from_str(s: &str) -> Result<Self, EngineError> {
        let bad = || {
            EngineError::Usage(format!(
                "--verify {s}: expected `all` or `sample=M` with M a whole number >= 1"
            ))
        };
        match s.trim() {
            "all" => Ok(Self::All),
            other => match other.strip_prefix("sample=").map(str::parse::<u64>) {
                Some(Ok(m)) if m >= 1 => Ok(Self::Sample(m)),
                _ => Err(bad()),
            },
        }
    }
}

fn read(dir: &Path, name: &str, limit: u64) -> Result<Vec<u8>, EngineError> {
    marsnet_scenario::read::read_bytes(&dir.join(name), limit).map_err(|e| EngineError::Shard {
        dir: dir.to_path_buf(),
        message: format!("cannot read {name}: {e}"),
    })
}

/// The size bound of shard.json and config.toml.
const TEXT_LIMIT: u64 = marsnet_scenario::table::MAX_TABLE_FILE_BYTES;

/// How many of `0..total` shard `s` holds (without listing them).
fn shard_len(s: Shard, total: u64) -> u64 {
    let (k, n) = (s.index as u64, s.count as u64);
    if total < k { 0 } else { (total - k) / n + 1 }
}

/// Check that the manifests describe the shards 1..N of one run of `command`.
fn check_run(command: &str, shards: &[(PathBuf, ShardManifest)]) -> Result<(), EngineError> {
    let Some((first_dir, first)) = shards.first() else {
        return Err(EngineError::Usage(
            "merge needs at least one shard folder".into(),
        ));
    };
    for (dir, m) in shards {
        let bad = |message: String| EngineError::Shard {
            dir: dir.clone(),
            message,
        };
        Shard::new(m.shard.index, m.shard.count)
            .map_err(|e| bad(format!("shard.json names no valid shard: {e}")))?;
        if m.total_trials == 0 || m.total_trials > MAX_TRIALS {
            return Err(bad(format!(
                "shard.json has {} trials; a run has 1 to {MAX_TRIALS}",
                m.total_trials
            )));
        }
        if m.records != shard_len(m.shard, m.total_trials) {
            return Err(bad(format!(
                "shard.json declares {} records, not the {} trials of shard {} of {}",
                m.records,
                shard_len(m.shard, m.total_trials),
                m.shard,
                m.total_trials
            )));
        }
        if m.command != command {
            return Err(EngineError::Shard {
                dir: dir.clone(),
                message: format!("is a `{}` shard, not `{command}`", m.command),
            });
        }
        if m.marsnet_version != crate::VERSION {
            return Err(EngineError::Shard {
                dir: dir.clone(),
                message: format!(
                    "was written by marsnet {}, this is {}; re-run the shard",
                    m.marsnet_version,
                    crate::VERSION
                ),
            });
        }
        for (same, what) in [
            (
                m.config_sha256 == first.config_sha256,
                "scenarios (config.toml hashes)",
            ),
            (m.seed == first.seed, "seeds"),
            (m.total_trials == first.total_trials, "trial counts"),
            (m.shard.count == first.shard.count, "shard counts"),
        ] {
            if !same {
                return Err(EngineError::Merge(format!(
                    "`{}` and `{}` are shards of different runs: different {what}",
                    first_dir.display(),
                    dir.display()
                )));
            }
        }
    }
    let n = first.shard.count;
    let mut seen = vec![false; n];
    for (dir, m) in shards {
        let k = m.shard.index;
        if k == 0 || k > n || seen[k - 1] {
            return Err(EngineError::Merge(format!(
                "shard {} given twice or out of range (`{}`)",
                m.shard,
                dir.display()
            )));
        }
        seen[k - 1] = true;
    }
    let missing: Vec<usize> = (1..=n).filter(|k| !seen[k - 1]).collect();
    if !missing.is_empty() {
        return Err(EngineError::Merge(missing_message(
            command, first_dir, first, &missing,
        )));
    }
    Ok(())
}

/// How many missing shards a message lists by name (and with its command).
const MISSING_SHOWN: usize = 10;

/// Which shards are missing (the first [`MISSING_SHOWN`], then a count), and the commands that
/// run them again: the present shard's
/// config.toml holds the scenario, trial count and seed, so `--config` it with `--shard K/N`.
/// The output folder follows the present one's name (`…-shard-K-of-N`, `…K`), else
/// `shard-K-of-N` beside it.
fn missing_message(command: &str, present: &Path, m: &ShardManifest, missing: &[usize]) -> String {
    let n = m.shard.count;
    let k0 = m.shard.index;
    let name = present
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default();
    let out_for = |k: usize| {
        let ours = format!("-shard-{k0}-of-{n}");
        let renamed = if let Some(stem) = name.strip_suffix(&ours) {
            format!("{stem}-shard-{k}-of-{n}")
        } else if let Some(stem) = name.strip_suffix(&k0.to_string()) {
            format!("{stem}{k}")
        } else {
            format!("shard-{k}-of-{n}")
        };
        present.with_file_name(renamed)
    };
    let list: Vec<String> = missing.iter().map(|k| format!("{k}/{n}")).collect();
    let (noun, verb, pronoun) = if missing.len() == 1 {
        ("shard", "is", "it")
    } else {
        ("shards", "are", "them")
    };
    let shown = &list[..list.len().min(MISSING_SHOWN)];
    let more = if list.len() > shown.len() {
        format!(
            " and {} more ({} missing of {n})",
            list.len() - shown.len(),
            list.len()
        )
    } else {
        String::new()
    };
    let mut text = format!(
        "{noun} {}{more} {verb} missing; run {pronoun} again, then merge every shard:",
        shown.join(", ")
    );
    for &k in &missing[..shown.len()] {
        text.push_str(&format!(
            "\n  marsnet -q {command} --config {} --shard {k}/{n} --out {}",
            present.join("config.toml").display(),
            out_for(k).display()
        ));
    }
    if !more.is_empty() {
        text.push_str(&format!(
            "\n  … and the same with --shard K/{n} for each missing K"
        ));
    }
    text
}

/// The records of one shard, verified against its manifest and checked by the study.
fn shard_records<S: Study>(
    study: &S,
    dir: &Path,
    m: &ShardManifest,
) -> Result<Vec<(u64, S::Record)>, EngineError> {
    let bad = |message: String| EngineError::Shard {
        dir: dir.to_path_buf(),
        message,
    };
    let config = read(dir, "config.toml", TEXT_LIMIT)?;
    if sha256_hex(&config) != m.config_sha256 {
        return Err(bad(
            "config.toml does not match the hash in shard.json (edited after the run?)".into(),
        ));
    }
    if Path::new(&m.records_file).components().count() != 1
        || !matches!(
            Path::new(&m.records_file).components().next(),
            Some(std::path::Component::Normal(_))
        )
    {
        return Err(bad(format!(
            "shard.json names the record file `{}`; it must be a file name in the shard folder",
            m.records_file
        )));
    }
    let limit = m.records.saturating_mul(MAX_RECORD_BYTES);
    let bytes = read(dir, &m.records_file, limit)?;
    if sha256_hex(&bytes) != m.records_sha256 {
        return Err(bad(format!(
            "{} does not match the hash in shard.json (edited after the run?)",
            m.records_file
        )));
    }
    let recs: Vec<(u64, S::Record)> = records::decode(&bytes)
        .map_err(|e| bad(format!("{} cannot be read: {e}", m.records_file)))?;
    let expected = m.shard.trials(m.total_trials);
    if recs.len() as u64 != m.records
        || recs.len() != expected.len()
        || recs.iter().zip(&expected).any(|((i, _), e)| i != e)
    {
        return Err(bad(format!(
            "holds {} records, not the {} trials of shard {} of {}",
            recs.len(),
            expected.len(),
            m.shard,
            m.total_trials
        )));
    }
    for (i, r) in &recs {
        study
            .check_record(r)
            .map_err(|e| bad(format!("{}, trial {i}: {e}", m.records_file)))?;
    }
    Ok(recs)
}

/// The trials of a shard that `merge` computes again: all of them, or a random sample of `m`
/// (ascending; drawn from the process's random hasher keys, so no two merges pick alike).
fn trials_to_verify(expected: Vec<u64>, verify: Verify) -> Vec<u64> {
    match verify {
        Verify::All => expected,
        Verify::Sample(m) if m >= expected.len() as u64 => expected,
        Verify::Sample(m) => {
            use std::hash::BuildHasher;
            let keys = std::collections::hash_map::RandomState::new();
            // Rank every trial by a random key and keep the m lowest.
            let mut ranked: Vec<(u64, u64)> =
                expected.iter().map(|&t| (keys.hash_one(t), t)).collect();
            let m = usize::try_from(m).unwrap_or(usize::MAX);
            ranked.select_nth_unstable(m);
            let mut picks: Vec<u64> = ranked[..m].iter().map(|&(_, t)| t).collect();
            picks.sort_unstable();
            picks
        }
    }
}

/// Compute the trials of every shard that `verify` asks for again (in parallel) and compare
/// them with the records: a trial is a pure function of the design, the seed and its index, so
/// a record that differs was not written by this run. The lowest differing trial is reported.
fn verify_records<S: Study>(
    study: &S,
    run: Run<'_, S>,
    seed: u64,
    shards: &[(PathBuf, ShardManifest)],
    all: &[(u64, S::Record)],
    verify: Verify,
    progress: bool,
) -> Result<(), EngineError> {
    let encode = |r: &S::Record| rmp_serde::to_vec(r).ok();
    for (dir, m) in shards {
        let picks = trials_to_verify(m.shard.trials(m.total_trials), verify);
        let options = marsnet_stats::ProgressOptions {
            enabled: progress,
            label: format!("verifying {}", dir.display()),
        };
        marsnet_stats::run_trials(&picks, &options, |i| {
            let again = study.trial(run, seed, i).map_err(study_error(&S::INFO))?;
            // `all` holds trials 0..total in order (checked before), so trial i is at i.
            let stored = usize::try_from(i).ok().and_then(|k| all.get(k));
            if stored.is_none_or(|(_, r)| encode(r).is_none() || encode(r) != encode(&again)) {
                return Err(EngineError::Shard {
                    dir: dir.clone(),
                    message: format!(
                        "{}: trial {i} differs from the same trial computed again \
                         (edited, or written by another build); re-run the shard",
                        m.records_file
                    ),
                });
            }
            Ok(())
        })?;
    }
    Ok(())
}

fn same_path(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// Merge the shard folders `dirs` of a `study` run into `out`, computing again the records
/// `verify` names.
///
/// # Errors
/// [`EngineError`]: a shard that is not one of this run's, fails its hashes or holds other
/// trials (exit 2), or a failure of the analysis (exit 1).
pub fn merge<S: Study>(
    study: &S,
    dirs: &[PathBuf],
    out: &Path,
    force: bool,
    verify: Verify,
    ui: &Ui,
) -> Result<Finished, EngineError> {
    let started = Instant::now();
    let info = S::INFO;
    let command = info.name();
    let shards: Vec<(PathBuf, ShardManifest)> = dirs
        .iter()
        .map(|d| read_manifest(d).map(|m| (d.clone(), m)))
        .collect::<Result<_, _>>()?;
    check_run(&command, &shards)?;
    if let Some(d) = dirs.iter().find(|d| same_path(d, out)) {
        return Err(EngineError::Usage(format!(
            "--out `{}` is one of the shards being merged; choose another folder",
            d.display()
        )));
    }
    // Each record file within its own bound first, then all of them within the memory here.
    let mut encoded = 0u64;
    for (dir, m) in &shards {
        let len = std::fs::metadata(dir.join(&m.records_file)).map_or(0, |f| f.len());
        let limit = m.records.saturating_mul(MAX_RECORD_BYTES);
        if len > limit {
            return Err(EngineError::Shard {
                dir: dir.clone(),
                message: format!(
                    "cannot read {}: it holds more than {limit} bytes, {MAX_RECORD_BYTES} for each \
                     of the {} records shard.json declares",
                    m.records_file, m.records
                ),
            });
        }
        encoded = encoded.saturating_add(len);
    }
    let trials = shards[0].1.total_trials;
    if let Some(problem) =
        crate::memory::exceeds(encoded, trials, info.label(), S::MEMORY_PER_RECORD_BYTE)
    {
        return Err(EngineError::Merge(format!("cannot merge here: {problem}")));
    }
    let mut all: Vec<(u64, S::Record)> = Vec::new();
    for (dir, m) in &shards {
        all.extend(shard_records(study, dir, m)?);
    }
    all.sort_by_key(|(i, _)| *i);
    let (first_dir, first) = &shards[0];
    // Each shard holds exactly its trials, and the shards are exactly 1..N: the union is
    // 0..total, each once.
    let config = read(first_dir, "config.toml", TEXT_LIMIT)?;
    let text = String::from_utf8(config.clone()).map_err(|_| EngineError::Shard {
        dir: first_dir.clone(),
        message: "config.toml is not UTF-8".into(),
    })?;
    let source = Source {
        origin: Origin::File(first_dir.join("config.toml")),
        text,
    };
    let loaded = load::<S::Scenario>(&source, &[])?;
    let sc = &loaded.scenario;
    match plan::<S>(sc).map_err(study_error(&info))? {
        Some(p) if p.trials == first.total_trials && p.seed == first.seed => {}
        _ => {
            return Err(EngineError::Shard {
                dir: first_dir.clone(),
                message: "config.toml's trial count or seed differs from shard.json".into(),
            });
        }
    }
    let out_dir = OutputDir::create(out, force)?;
    let ctx = Context {
        scenario: sc,
        scenario_name: &loaded.name,
        shard: Shard::whole(),
        progress: !ui.quiet,
        cancel: None,
        shared: None,
    };
    let err = study_error(&info);
    let design = study.design(&ctx).map_err(&err)?;
    let run = Run::<S> {
        scenario: sc,
        design: &design,
    };
    verify_records(study, run, first.seed, &shards, &all, verify, !ui.quiet)?;
    let records: Vec<S::Record> = all.into_iter().map(|(_, r)| r).collect();
    let results = study.results(run, &records).map_err(err)?;
    ui.note(format!(
        "merged {} shards ({} {}) into {}",
        shards.len(),
        records.len(),
        info.label(),
        out.display()
    ));
    commit(
        study,
        Staged {
            out: out_dir,
            command: command.clone(),
            scenario: first.scenario.clone(),
            config: &config,
            seed: Some(first.seed),
            started,
        },
        Done {
            scenario: sc,
            design: &design,
            records: &records,
            results: &results,
        },
        None,
    )
}
