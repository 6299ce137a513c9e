//! Runs: the `marsnet` command line in this process, and one run of an analysis by its
//! command name with the GIL released and Ctrl-C honoured.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::Duration;

use marsnet_engine::{EngineError, Finished, RunRequest, ScenarioChoice, Ui};
use marsnet_scenario::Override;
use pyo3::prelude::*;

use crate::errors;

/// How often a waiting run looks for a pending Ctrl-C.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// Run the `marsnet` command line `argv` (the program name first) in this process, as the
/// binary does, and return its exit code.
#[pyfunction]
pub fn cli(py: Python<'_>, argv: Vec<String>) -> i32 {
    py.detach(|| marsnet::main(argv))
}

/// Every command name with its trial flag (`trials`, `samples`, `cases`; `None` for a design
/// run).
#[pyfunction]
pub fn commands() -> Vec<(String, Option<String>)> {
    marsnet_catalog::COMMANDS
        .iter()
        .map(|c| {
            let label = marsnet_catalog::info(c)
                .ok()
                .and_then(|i| i.trials.map(|_| i.label().to_string()));
            (c.to_string(), label)
        })
        .collect()
}

/// Parse `--set` strings.
pub fn overrides(sets: &[String]) -> PyResult<Vec<Override>> {
    sets.iter()
        .map(|s| {
            s.parse::<Override>().map_err(|e| {
                errors::ScenarioError::new_err(format!("invalid value '{s}' for set: {e}"))
            })
        })
        .collect()
}

/// The scenario a call names: a file, an embedded scenario, or the command's default.
pub fn choice(scenario: Option<String>, config: Option<PathBuf>) -> PyResult<ScenarioChoice> {
    match (scenario, config) {
        (Some(_), Some(_)) => Err(errors::ScenarioError::new_err(
            "scenario and config cannot be used together (an embedded scenario or a file)",
        )),
        (Some(name), None) => Ok(ScenarioChoice::Embedded(name)),
        (None, Some(path)) => Ok(ScenarioChoice::File(path)),
        (None, None) => Ok(ScenarioChoice::Default),
    }
}

/// Run `command` (`"tcm mc"`, ...) into `out` and return `(folder, report)`.
///
/// The run is the CLI's: the same catalogue, engine and outputs. The GIL is released while it
/// runs; a Ctrl-C stops it after the trial in progress, leaves nothing at `out` and raises
/// `KeyboardInterrupt`.
#[pyfunction]
#[pyo3(signature = (command, *, out, scenario=None, config=None, sets=Vec::new(), trials=None, seed=None, threads=None, force=false, quiet=false))]
#[allow(clippy::too_many_arguments)]
pub fn run(
    py: Python<'_>,
    command: String,
    out: PathBuf,
    scenario: Option<String>,
    config: Option<PathBuf>,
    sets: Vec<String>,
    trials: Option<u64>,
    seed: Option<u64>,
    threads: Option<usize>,
    force: bool,
    quiet: bool,
) -> PyResult<(String, String)> {
    let threads = match threads {
        Some(n) => Some(n),
        None => marsnet::threads_from_env()
            .map_err(|e| errors::ScenarioError::new_err(format!("{e}")))?,
    };
    let pool = match threads {
        None => None,
        Some(n) if (1..=marsnet::MAX_THREADS).contains(&n) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| errors::analysis(&e))?,
        ),
        Some(n) => {
            return Err(errors::ScenarioError::new_err(format!(
                "threads = {n}: must be a whole number in 1..={}",
                marsnet::MAX_THREADS
            )));
        }
    };
    let cancel = Arc::new(AtomicBool::new(false));
    let req = RunRequest {
        scenario: choice(scenario, config)?,
        overrides: overrides(&sets)?,
        out: Some(out),
        force,
        trials,
        seed,
        shard: None,
        cancel: Some(cancel.clone()),
    };
    let ui = Ui {
        quiet,
        verbose: false,
    };
    let (tx, rx) = mpsc::channel::<Result<Finished, EngineError>>();
    let worker = std::thread::Builder::new()
        .name("marsnet-run".into())
        .spawn(move || {
            let go = || marsnet_catalog::run(&command, &req, &ui);
            let done = match &pool {
                Some(p) => p.install(go),
                None => go(),
            };
            // The receiver is gone only when the caller has already returned.
            let _ = tx.send(done);
        })
        .map_err(|e| errors::analysis(&e))?;
    // A Receiver is not Sync; the lock only lets the GIL-free closure borrow it.
    let rx = std::sync::Mutex::new(rx);
    let outcome = loop {
        let waited = py.detach(|| match rx.lock() {
            Ok(r) => r.recv_timeout(SIGNAL_POLL),
            Err(_) => Err(mpsc::RecvTimeoutError::Disconnected),
        });
        match waited {
            Ok(done) => break done,
            Err(mpsc::RecvTimeoutError::Timeout) => {
                if let Err(interrupt) = py.check_signals() {
                    cancel.store(true, Ordering::Relaxed);
                    // Wait for the engine to stop and remove its staging folder.
                    let _ = py.detach(|| worker.join());
                    return Err(interrupt);
                }
            }
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err(errors::AnalysisError::new_err(
                    "the run's worker thread stopped without an answer (a bug: please report it)",
                ));
            }
        }
    };
    let _ = py.detach(|| worker.join());
    let f = outcome.map_err(|e| errors::engine(&e))?;
    Ok((f.dir.display().to_string(), f.report))
}
