//! `merge`: the shards of one Monte Carlo run back into the result of the unsharded run.
//!
//! Verified, not trusted: every shard's manifest must name this study, this marsnet version,
//! the same scenario hash, seed, shard count and trial count; the shards must be exactly
//! 1..N; each shard's config.toml and record file must hash to what its manifest says; each
//! shard must hold exactly its trials (`t mod N = K − 1`); every record must pass the study's
//! [`Study::check_record`] (finite, physical values). Then the design is recomputed from the
//! shards' config.toml, the first, middle and last trial of every shard are computed again and
//! compared bit for bit with their records (a forged hash does not hide an edited record),
//! and the same `results` and `write` as an unsharded run are called.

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

fn read(dir: &Path, name: &str) -> Result<Vec<u8>, EngineError> {
    std::fs::read(dir.join(name)).map_err(|e| EngineError::Shard {
        dir: dir.to_path_buf(),
        message: format!("cannot read {name}: {e}"),
    })
}

/// Check that the manifests describe the shards 1..N of one run of `command`.
fn check_run(command: &str, shards: &[(PathBuf, ShardManifest)]) -> Result<(), EngineError> {
    let Some((first_dir, first)) = shards.first() else {
        return Err(EngineError::Usage(
            "merge needs at least one shard folder".into(),
        ));
    };
    for (dir, m) in shards {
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

/// Which shards are missing, and the commands that run them again: the present shard's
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
    let mut text = format!(
        "{noun} {} {verb} missing; run {pronoun} again, then merge every shard:",
        list.join(", ")
    );
    for &k in missing {
        text.push_str(&format!(
            "\n  marsnet -q {command} --config {} --shard {k}/{n} --out {}",
            present.join("config.toml").display(),
            out_for(k).display()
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
    let config = read(dir, "config.toml")?;
    if sha256_hex(&config) != m.config_sha256 {
        return Err(bad(
            "config.toml does not match the hash in shard.json (edited after the run?)".into(),
        ));
    }
    let bytes = read(dir, &m.records_file)?;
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

/// The trials of a shard that `merge` computes again and compares bit for bit with the
/// shard's records: its first, middle and last (a trial is a pure function of the design, the
/// seed and its index, so a record that differs was not written by this run).
fn spot_trials(expected: &[u64]) -> Vec<u64> {
    let mut picks: Vec<u64> = [0, expected.len() / 2, expected.len().saturating_sub(1)]
        .iter()
        .filter_map(|&k| expected.get(k).copied())
        .collect();
    picks.dedup();
    picks
}

/// Compute the spot trials of every shard again and compare them with the records.
fn spot_check<S: Study>(
    study: &S,
    run: Run<'_, S>,
    seed: u64,
    shards: &[(PathBuf, ShardManifest)],
    all: &[(u64, S::Record)],
) -> Result<(), EngineError> {
    let encode = |r: &S::Record| rmp_serde::to_vec(r).ok();
    for (dir, m) in shards {
        for i in spot_trials(&m.shard.trials(m.total_trials)) {
            let again = study.trial(run, seed, i).map_err(study_error(&S::INFO))?;
            // `all` holds trials 0..total in order (checked above), so trial i is at i.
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
        }
    }
    Ok(())
}

fn same_path(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// Merge the shard folders `dirs` of a `study` run into `out`.
///
/// # Errors
/// [`EngineError`]: a shard that is not one of this run's, fails its hashes or holds other
/// trials (exit 2), or a failure of the analysis (exit 1).
pub fn merge<S: Study>(
    study: &S,
    dirs: &[PathBuf],
    out: &Path,
    force: bool,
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
    let mut all: Vec<(u64, S::Record)> = Vec::new();
    for (dir, m) in &shards {
        all.extend(shard_records(study, dir, m)?);
    }
    all.sort_by_key(|(i, _)| *i);
    let (first_dir, first) = &shards[0];
    // Each shard holds exactly its trials, and the shards are exactly 1..N: the union is
    // 0..total, each once.
    let config = read(first_dir, "config.toml")?;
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
    spot_check(study, run, first.seed, &shards, &all)?;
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
