//! `marsnet`: the command-line front end. Thin: arguments, I/O and glue; the analyses live in
//! the library crates under `crates/`.

mod cli;
mod commands;
mod exit;
mod run;
mod scenarios;
mod ui;

use clap::Parser;

use crate::cli::{Cli, Command};
use crate::exit::Failure;

fn main() {
    let cli = Cli::parse();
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
    if let Err(f) = run(&cli, &ui) {
        eprintln!("{}", f.message());
        std::process::exit(f.code());
    }
}

fn run(cli: &Cli, ui: &ui::Ui) -> Result<(), Failure> {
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
        Command::Merge { dirs, out, force } => commands::merge(dirs, out, *force, ui),
    }
}
