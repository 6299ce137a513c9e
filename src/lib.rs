//! `marsnet`: the command-line front end as a library, so that the `marsnet` binary and the
//! Python package's `marsnet` command are one program. Thin: arguments, I/O and dispatch
//! ([`marsnet_catalog`]); the analyses live in the library crates under `crates/`.

mod cli;
mod commands;
mod exit;
mod help;
mod run;
mod scenarios;
mod ui;

use std::ffi::OsString;

use clap::Parser;

pub use crate::cli::MAX_THREADS;
use crate::cli::{Cli, Command};
use crate::exit::Failure;

/// Run the command line `args` (the program name first) as the `marsnet` binary does: print
/// the report, notes and errors, and return the process exit code (0 success, 1 analysis
/// failure, 2 usage or input error).
///
/// Installs the signal handlers that remove a run's staging folder on Ctrl-C, SIGTERM and
/// SIGHUP (and end the process), and sizes the global rayon pool from `--threads`: call it once
/// per process.
pub fn main<I, T>(args: I) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            // --help and --version print on stdout and succeed; usage errors exit 2.
            let _ = e.print();
            return e.exit_code();
        }
    };
    // Ctrl-C, SIGTERM (timeout, a batch scheduler) and SIGHUP remove the run's staging folder.
    if let Err(e) = marsnet_engine::remove_staging_on_signals() {
        eprintln!(
            "warning: cannot install signal handlers ({e}); an interrupted run may leave a .marsnet-partial folder"
        );
    }
    let ui = ui::Ui {
        quiet: cli.quiet,
        verbose: cli.verbose,
    };
    let code = match dispatch(&cli, &ui) {
        Ok(()) => 0,
        Err(f) => {
            eprintln!("{}", f.message());
            f.code()
        }
    };
    use std::io::Write;
    let _ = std::io::stdout().flush();
    code
}

fn dispatch(cli: &Cli, ui: &ui::Ui) -> Result<(), Failure> {
    if let Some(n) = cli.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .map_err(|e| Failure::Input(anyhow::anyhow!("cannot start {n} worker threads: {e}")))?;
    }
    match &cli.command {
        Command::Target(cmd) => commands::target(cmd, ui),
        Command::Tcm(cmd) => commands::tcm(cmd, ui),
        Command::Link(cmd) => commands::link(cmd, ui),
        Command::Scenarios { action } => scenarios::run(action),
        Command::Trade(a) => commands::trade(a, ui),
        Command::Merge { dirs, out, force } => run::merged(dirs, out, *force, ui),
        Command::Completions { shell } => help::completions(*shell),
        Command::Man { command } => help::man(command),
    }
}
