//! Dispatch: each subcommand is one study of the catalogue ([`crate::studies`]), run or
//! merged by the engine.

use marsnet_engine::{RunRequest, ScenarioChoice};

use crate::cli::{LinkCommand, McFlags, RunArgs, TargetCommand, TcmCommand};
use crate::exit::Failure;
use crate::run::execute;
use crate::ui::Ui;

/// What the shared flags ask of the engine; `trials` is `--trials`/`--samples`/`--cases`.
fn request(args: &RunArgs, trials: Option<usize>, mc: Option<&McFlags>) -> RunRequest {
    RunRequest {
        scenario: match (&args.config, &args.scenario) {
            (Some(p), _) => ScenarioChoice::File(p.clone()),
            (None, Some(n)) => ScenarioChoice::Embedded(n.clone()),
            (None, None) => ScenarioChoice::Default,
        },
        overrides: args.overrides.clone(),
        out: args.out.clone(),
        force: args.force,
        trials: trials.map(|t| t as u64),
        seed: mc.and_then(|m| m.seed),
        shard: mc.and_then(|m| m.shard),
        cancel: None,
    }
}

/// `marsnet target ...`.
pub fn target(cmd: &TargetCommand, ui: &Ui) -> Result<(), Failure> {
    match cmd {
        TargetCommand::Sweep(a) => execute("target sweep", &request(a, None, None), ui),
        TargetCommand::Design(a) => execute("target design", &request(a, None, None), ui),
        TargetCommand::Mc(a) => execute("target mc", &request(&a.run, a.trials, Some(&a.mc)), ui),
    }
}

/// `marsnet tcm ...`.
pub fn tcm(cmd: &TcmCommand, ui: &Ui) -> Result<(), Failure> {
    match cmd {
        TcmCommand::Design(a) => execute("tcm design", &request(a, None, None), ui),
        TcmCommand::Mc(a) => execute("tcm mc", &request(&a.run, a.samples, Some(&a.mc)), ui),
    }
}

/// `marsnet link ...`.
pub fn link(cmd: &LinkCommand, ui: &Ui) -> Result<(), Failure> {
    match cmd {
        LinkCommand::Design(a) => execute("link design", &request(a, None, None), ui),
        LinkCommand::Mc(a) => execute("link mc", &request(&a.run, a.cases, Some(&a.mc)), ui),
    }
}
