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

use crate::cli::{Cli, Command};
pub use crate::cli::{MAX_THREADS, threads_from_env};
use crate::exit::Failure;
use marsnet_output::console::note;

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
        Err(e) => return clap_exit(&e),
    };
    // Ctrl-C, SIGTERM (timeout, a batch scheduler) and SIGHUP remove the run's staging folder.
    if let Err(e) = marsnet_engine::remove_staging_on_signals() {
        note(&format!(
            "warning: cannot install signal handlers ({e}); an interrupted run may leave a .marsnet-partial folder"
        ));
    }
    let ui = ui::Ui {
        quiet: cli.quiet,
        verbose: cli.verbose,
    };
    let code = match dispatch(&cli, &ui) {
        Ok(()) => 0,
        Err(f) => {
            note(&f.message());
            f.code()
        }
    };
    use std::io::Write;
    let _ = std::io::stdout().flush();
    code
}

/// The exit code of what clap stopped at: `--help` and `--version` print on stdout and succeed
/// (exit 1 when stdout cannot take them, said on stderr); usage errors print on stderr and
/// exit 2 whether or not stderr can take the message.
fn clap_exit(e: &clap::Error) -> i32 {
    use clap::error::ErrorKind;
    let on_stdout = matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion);
    let printed = e.print().and_then(|()| {
        use std::io::Write;
        std::io::stdout().flush()
    });
    match printed {
        Err(err) if on_stdout && err.kind() != std::io::ErrorKind::BrokenPipe => {
            note(&format!(
                "error: writing {} to stdout: {err}",
                if e.kind() == ErrorKind::DisplayVersion {
                    "the version"
                } else {
                    "the help"
                }
            ));
            1
        }
        _ => e.exit_code(),
    }
}

fn dispatch(cli: &Cli, ui: &ui::Ui) -> Result<(), Failure> {
    let threads = match cli.threads {
        Some(n) => Some(n),
        None => cli::threads_from_env().map_err(Failure::Input)?,
    };
    if let Some(n) = threads {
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
        Command::Merge {
            dirs,
            out,
            force,
            verify,
        } => run::merged(dirs, out, *force, *verify, ui),
        Command::Completions { shell } => help::completions(*shell),
        Command::Man { command } => help::man(command),
    }
}
