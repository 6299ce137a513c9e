//! Dispatch: each subcommand is one study of the catalogue ([`marsnet_catalog`]), run or
//! merged by the engine.

use marsnet_engine::{RunRequest, ScenarioChoice};

use crate::cli::{LinkCommand, McFlags, RunArgs, TargetCommand, TcmCommand, TradeArgs};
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
        TcmCommand::Budget(a) => execute("tcm budget", &request(a, None, None), ui),
    }
}

/// `marsnet link ...`.
pub fn link(cmd: &LinkCommand, ui: &Ui) -> Result<(), Failure> {
    match cmd {
        LinkCommand::Design(a) => execute("link design", &request(a, None, None), ui),
        LinkCommand::Mc(a) => execute("link mc", &request(&a.run, a.cases, Some(&a.mc)), ui),
    }
}

/// `marsnet trade ...`: a study file (`--config`, `--set` overriding its keys), or the trade
/// described by the flags (`--set` overriding the points' scenario).
pub fn trade(a: &TradeArgs, ui: &Ui) -> Result<(), Failure> {
    let described = !a.command.is_empty() || !a.vary.is_empty() || !a.metric.is_empty();
    let (scenario, overrides) = match &a.config {
        Some(_) if described => {
            return Err(Failure::Input(anyhow::anyhow!(
                "marsnet trade: describe the trade in the study file or with COMMAND --vary --metric, not both"
            )));
        }
        Some(file) => (ScenarioChoice::File(file.clone()), a.overrides.clone()),
        None => {
            let trade = marsnet_trade::TradeScenario {
                command: a.command.join(" "),
                scenario: a.scenario.clone(),
                config: a.scenario_file.as_ref().map(|p| p.display().to_string()),
                set: a.overrides.iter().map(|o| o.arg.clone()).collect(),
                trials: a.trials,
                seed: a.seed,
                vary: a.vary.clone(),
                metrics: a.metric.clone(),
            };
            let choice = trade.choice().map_err(|e| Failure::Analysis(e.into()))?;
            (choice, Vec::new())
        }
    };
    let study_file = a.config.is_some();
    let req = RunRequest {
        scenario,
        overrides,
        // A study file's trial count and seed: the engine sets `trade.trials`, `trade.seed`.
        trials: a.trials.filter(|_| study_file),
        seed: a.seed.filter(|_| study_file),
        out: a.out.clone(),
        force: a.force,
        shard: a.shard,
        ..RunRequest::default()
    };
    execute("trade", &req, ui)
}
