//! The driver: one run of a [`Study`] (unsharded or one shard), and the commit step shared
//! with [`crate::merge`].

use std::path::PathBuf;
use std::time::Instant;

use marsnet_output::{McapLog, OutputDir, RunInfo, RunMetadata, sha256_hex};
use marsnet_scenario::{Override, load};
use marsnet_stats::Shard;

use crate::compute::{compute, plan};
use crate::error::EngineError;
use crate::manifest::{MANIFEST_FILE, MANIFEST_FORMAT, ShardManifest};
use crate::outputs::Outputs;
use crate::records::{self, RECORDS_FILE};
use crate::request::{RunRequest, Ui};
use crate::study::{Context, Done, Study, StudyInfo};

/// A committed run.
#[derive(Debug, Clone)]
pub struct Finished {
    /// The output folder, in place.
    pub dir: PathBuf,
    /// The human report for stdout (printed by the caller, after the commit).
    pub report: String,
}

/// `--trials N` and `--seed S` as scenario overrides, so they enter config.toml and its hash.
fn overrides(info: &StudyInfo, req: &RunRequest) -> Result<Vec<Override>, EngineError> {
    let mut all = req.overrides.clone();
    let flags = [(req.trials, "trials"), (req.seed, "seed")];
    match info.trials {
        Some(keys) => {
            for (value, key) in [(req.trials, keys.count_key), (req.seed, keys.seed_key)] {
                if let Some(v) = value {
                    if i64::try_from(v).is_err() {
                        let flag = if key == keys.seed_key {
                            "seed"
                        } else {
                            info.label()
                        };
                        return Err(EngineError::Usage(format!(
                            "--{flag} {v}: at most {} (scenario integers are TOML's 64-bit signed integers)",
                            i64::MAX
                        )));
                    }
                    all.push(
                        format!("{key}={v}")
                            .parse()
                            .map_err(|e: String| EngineError::Usage(e))?,
                    );
                }
            }
        }
        None => {
            if let Some((_, flag)) = flags.iter().find(|(v, _)| v.is_some()) {
                return Err(EngineError::Usage(format!(
                    "`{}` has no trials: --{flag} does not apply",
                    info.name()
                )));
            }
            if req.shard.is_some() {
                return Err(EngineError::Usage(format!(
                    "`{}` has no trials: --shard does not apply",
                    info.name()
                )));
            }
        }
    }
    Ok(all)
}

pub(crate) fn study_error(info: &StudyInfo) -> impl Fn(crate::StudyError) -> EngineError + '_ {
    move |source| EngineError::Study {
        command: info.name(),
        source,
    }
}

/// Run `study` as `req` asks: load the scenario, design, run the trials of the shard, form the
/// results, write every output into a staged folder and commit it.
///
/// # Errors
/// [`EngineError`]; [`EngineError::is_input`] tells a bad input (exit 2) from a failed
/// analysis (exit 1). Nothing is left at `--out` on failure.
pub fn run<S: Study>(study: &S, req: &RunRequest, ui: &Ui) -> Result<Finished, EngineError> {
    let info = S::INFO;
    let loaded = load::<S::Scenario>(&req.scenario.source(info.command)?, &overrides(&info, req)?)?;
    let plan = plan::<S>(&loaded.scenario).map_err(study_error(&info))?;
    let shard = req.shard.unwrap_or_else(Shard::whole);
    // Without --out, the default folder is marsnet's own: a previous run there (marked) is
    // replaced, as if --force were given; any other folder there is still refused.
    let force = req.force || req.out.is_none();
    let out_path = req.out.clone().unwrap_or_else(|| {
        let base = format!("marsnet-out/{}", info.folder());
        if shard == Shard::whole() {
            PathBuf::from(base)
        } else {
            PathBuf::from(format!("{base}-shard-{}-of-{}", shard.index, shard.count))
        }
    });
    if let Some(p) = plan
        && shard.count as u64 > p.trials
    {
        return Err(EngineError::Usage(format!(
            "--shard {shard}: {} {} cannot be split into {} shards (N must be at most the {})",
            p.trials,
            info.label(),
            shard.count,
            info.label()
        )));
    }
    let out = OutputDir::create(&out_path, force)?;
    let ctx = Context {
        scenario: &loaded.scenario,
        scenario_name: &loaded.name,
        shard,
        progress: !ui.quiet,
        cancel: req.cancel.as_deref(),
        shared: None,
    };
    ui.note(study.announce(&ctx));
    let started = Instant::now();
    let c = compute(study, &ctx).map_err(study_error(&info))?;
    ctx.check_cancel().map_err(study_error(&info))?;
    let shard_part = match c.plan {
        Some(p) if shard != Shard::whole() => Some(ShardPart {
            shard,
            total: p.trials,
            indices: &c.indices,
        }),
        _ => None,
    };
    commit(
        study,
        Staged {
            out,
            command: info.name(),
            scenario: loaded.name.clone(),
            config: loaded.resolved_toml.as_bytes(),
            seed: c.plan.map(|p| p.seed),
            started,
        },
        Done {
            scenario: &loaded.scenario,
            design: &c.design,
            records: &c.records,
            results: &c.results,
        },
        shard_part,
    )
}

/// A staged output folder and the run header.
pub(crate) struct Staged<'a> {
    pub out: OutputDir,
    pub command: String,
    pub scenario: String,
    pub config: &'a [u8],
    pub seed: Option<u64>,
    pub started: Instant,
}

/// What a shard adds to its folder.
pub(crate) struct ShardPart<'a> {
    pub shard: Shard,
    pub total: u64,
    pub indices: &'a [u64],
}

/// Write the study's files, run.mcap, config.toml, summary.json (and a shard's manifest and
/// records), commit the folder, then form the report.
pub(crate) fn commit<S: Study>(
    study: &S,
    staged: Staged<'_>,
    done: Done<'_, S>,
    shard: Option<ShardPart<'_>>,
) -> Result<Finished, EngineError> {
    let Staged {
        out,
        command,
        scenario,
        config,
        seed,
        started,
    } = staged;
    let config_sha256 = sha256_hex(config);
    let meta = RunMetadata {
        version: crate::VERSION.to_string(),
        command: command.clone(),
        seed,
        // Lossy: a non-UTF-8 argument (a path) is recorded with U+FFFD, never a panic.
        argv: std::env::args_os()
            .map(|a| a.to_string_lossy().into_owned())
            .collect(),
        config_sha256: config_sha256.clone(),
    };
    let mut log = McapLog::create(&out.path().join("run.mcap"), &meta, config)?;
    let Done {
        scenario: sc,
        records,
        results,
        ..
    } = done;
    study
        .write(done, &mut Outputs::new(&out, &mut log))
        .map_err(|source| EngineError::Study {
            command: command.clone(),
            source,
        })?;
    log.finish()?;
    out.write_bytes("config.toml", config)?;
    if let Some(part) = shard {
        let bytes = records::encode(part.indices, records).map_err(|e| EngineError::Study {
            command: command.clone(),
            source: crate::StudyError::output(e),
        })?;
        out.write_bytes(RECORDS_FILE, &bytes)?;
        let manifest = ShardManifest {
            format: MANIFEST_FORMAT,
            command: command.clone(),
            marsnet_version: crate::VERSION.to_string(),
            scenario: scenario.clone(),
            config_sha256: config_sha256.clone(),
            seed: seed.unwrap_or_default(),
            shard: part.shard,
            total_trials: part.total,
            records: records.len() as u64,
            records_file: RECORDS_FILE.to_string(),
            records_sha256: sha256_hex(&bytes),
        };
        out.write_json(MANIFEST_FILE, &manifest)?;
    }
    let info = RunInfo {
        marsnet_version: crate::VERSION.to_string(),
        command,
        scenario,
        config_sha256,
        seed,
        threads: rayon::current_num_threads(),
        wall_s: started.elapsed().as_secs_f64(),
    };
    let summary = info.summary(results).map_err(EngineError::Summary)?;
    out.write_json("summary.json", &summary)?;
    let report = study.report(sc, results);
    let dir = out.commit()?;
    Ok(Finished { dir, report })
}
