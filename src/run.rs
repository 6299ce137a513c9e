//! Glue shared by every analysis run: scenario loading, the output directory, summary.json.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context;
use marsnet_output::{OutputDir, RunInfo, sha256_hex};
use marsnet_scenario::{Loaded, Source, Validate, embedded_for, load};
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::cli::RunArgs;
use crate::exit::Failure;
use crate::ui::Ui;

/// A run in progress: its scenario, output directory and clock.
pub struct Run<T> {
    /// The loaded scenario.
    pub loaded: Loaded<T>,
    /// Staged output directory.
    pub out: OutputDir,
    command: String,
    started: Instant,
}

/// The run arguments of a Monte Carlo command: `--trials`/`--samples`/`--seed` become
/// scenario overrides (so they enter config.toml and its hash), and a shard run without
/// `--out` writes to `marsnet-out/<slug>-shard-K-of-N`.
pub fn mc_run_args(
    args: &RunArgs,
    overrides: &[(&str, Option<String>)],
    shard: marsnet_stats::Shard,
    slug: &str,
) -> Result<RunArgs, Failure> {
    let mut run_args = RunArgs {
        scenario: args.scenario.clone(),
        config: args.config.clone(),
        overrides: args.overrides.clone(),
        out: args.out.clone(),
        force: args.force,
    };
    for (k, v) in overrides {
        if let Some(v) = v {
            let o = format!("{k}={v}")
                .parse()
                .map_err(|e: String| Failure::Input(anyhow::anyhow!(e)))?;
            run_args.overrides.push(o);
        }
    }
    if run_args.out.is_none() && shard != marsnet_stats::Shard::whole() {
        run_args.out = Some(
            format!(
                "marsnet-out/{slug}-shard-{}-of-{}",
                shard.index, shard.count
            )
            .into(),
        );
    }
    Ok(run_args)
}

/// Load the scenario for `command` (e.g. "target") and stage the output directory.
pub fn start<T>(command: &str, subcommand: &str, args: &RunArgs) -> Result<Run<T>, Failure>
where
    T: DeserializeOwned + Serialize + Validate,
{
    let source = match (&args.config, &args.scenario) {
        (Some(path), _) => Source::from_path(path),
        (None, Some(name)) => Source::embedded(name, command),
        (None, None) => {
            let name = embedded_for(command).map(|e| e.name).unwrap_or(command);
            Source::embedded(name, command)
        }
    }
    .map_err(|e| Failure::Input(e.into()))?;
    let loaded = load::<T>(&source, &args.overrides).map_err(|e| Failure::Input(e.into()))?;
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("marsnet-out/{command}-{subcommand}")));
    let out = OutputDir::create(&dir, args.force).map_err(|e| match e {
        marsnet_output::OutputError::NotEmpty(_)
        | marsnet_output::OutputError::NotADirectory(_) => Failure::Input(e.into()),
        other => Failure::Analysis(other.into()),
    })?;
    Ok(Run {
        loaded,
        out,
        command: format!("{command} {subcommand}"),
        started: Instant::now(),
    })
}

impl<T> Run<T> {
    /// Open `run.mcap` in the staged directory with the run's metadata and config attachment.
    pub fn open_mcap(&self, seed: Option<u64>) -> anyhow::Result<marsnet_output::McapLog> {
        let config = self.loaded.resolved_toml.as_bytes();
        let meta = marsnet_output::RunMetadata {
            version: env!("CARGO_PKG_VERSION").to_string(),
            command: self.command.clone(),
            seed,
            argv: std::env::args().collect(),
            config_sha256: sha256_hex(config),
        };
        Ok(marsnet_output::McapLog::create(
            &self.out.path().join("run.mcap"),
            &meta,
            config,
        )?)
    }

    /// Write config.toml and summary.json, then move the directory into place.
    pub fn finish(self, seed: Option<u64>, results: &impl Serialize) -> anyhow::Result<PathBuf> {
        let config = self.loaded.resolved_toml.as_bytes();
        self.out.write_bytes("config.toml", config)?;
        let info = RunInfo {
            marsnet_version: env!("CARGO_PKG_VERSION").to_string(),
            command: self.command.clone(),
            scenario: self.loaded.name.clone(),
            config_sha256: sha256_hex(config),
            seed,
            threads: rayon::current_num_threads(),
            wall_s: self.started.elapsed().as_secs_f64(),
        };
        let summary = info.summary(results).context("building summary.json")?;
        self.out.write_json("summary.json", &summary)?;
        Ok(self.out.commit()?)
    }
}

/// `results` of a shard run carry `shard: {index, count, total_trials}` (what `marsnet merge`
/// checks); an unsharded run's are left as they are.
pub fn mark_shard(results: &mut serde_json::Value, shard: marsnet_stats::Shard, total: usize) {
    if shard != marsnet_stats::Shard::whole()
        && let Some(obj) = results.as_object_mut()
    {
        obj.insert(
            "shard".into(),
            serde_json::json!({"index": shard.index, "count": shard.count, "total_trials": total}),
        );
    }
}

/// An engine error as a failure with its exit code (2 for bad input, 1 otherwise).
pub fn failure(e: marsnet_engine::EngineError) -> Failure {
    if e.is_input() {
        Failure::Input(e.into())
    } else {
        Failure::Analysis(e.into())
    }
}

/// What the shared run flags ask of the engine; `trials`, `seed` and `shard` are the Monte
/// Carlo flags (`--trials`/`--samples`/`--cases`, `--seed`, `--shard`).
pub fn request(
    args: &RunArgs,
    trials: Option<usize>,
    seed: Option<u64>,
    shard: Option<marsnet_stats::Shard>,
) -> marsnet_engine::RunRequest {
    use marsnet_engine::ScenarioChoice;
    marsnet_engine::RunRequest {
        scenario: match (&args.config, &args.scenario) {
            (Some(p), _) => ScenarioChoice::File(p.clone()),
            (None, Some(n)) => ScenarioChoice::Embedded(n.clone()),
            (None, None) => ScenarioChoice::Default,
        },
        overrides: args.overrides.clone(),
        out: args.out.clone(),
        force: args.force,
        trials: trials.map(|t| t as u64),
        seed,
        shard,
    }
}

/// Print the report on stdout; a closed pipe (`marsnet ... | head`) ends quietly.
fn print_report(text: &str) -> Result<(), Failure> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(Failure::Analysis(
            anyhow::Error::from(e).context("writing the report to stdout"),
        )),
    }
}

fn finished(f: &marsnet_engine::Finished, ui: &Ui) -> Result<(), Failure> {
    print_report(&f.report)?;
    ui.note(format!("wrote {}", f.dir.display()));
    ui.report_files(&f.dir);
    Ok(())
}

/// Run `study` through the engine, then print its report (the outputs are committed first).
pub fn execute<S: marsnet_engine::Study>(
    study: &S,
    req: &marsnet_engine::RunRequest,
    ui: &Ui,
) -> Result<(), Failure> {
    let f = marsnet_engine::run(study, req, &ui.engine()).map_err(failure)?;
    finished(&f, ui)
}

/// Merge the shard folders of a `study` run, then print its report.
pub fn merged<S: marsnet_engine::Study>(
    study: &S,
    dirs: &[PathBuf],
    out: &std::path::Path,
    force: bool,
    ui: &Ui,
) -> Result<(), Failure> {
    let f = marsnet_engine::merge(study, dirs, out, force, &ui.engine()).map_err(failure)?;
    finished(&f, ui)
}
