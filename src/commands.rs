//! Dispatch: each subcommand is one study of an analysis crate, run or merged by the engine.

use std::path::{Path, PathBuf};

use marsnet_engine::{RunRequest, ScenarioChoice};
use marsnet_link::study as link;
use marsnet_probes::study as target;
use marsnet_tcm::study as tcm;

use crate::cli::{LinkCommand, McFlags, RunArgs, TargetCommand, TcmCommand};
use crate::exit::Failure;
use crate::run::{execute, failure, merged};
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
    }
}

/// `marsnet target ...`.
pub fn target(cmd: &TargetCommand, ui: &Ui) -> Result<(), Failure> {
    match cmd {
        TargetCommand::Sweep(a) => execute(&target::Sweep, &request(a, None, None), ui),
        TargetCommand::Design(a) => execute(&target::Design, &request(a, None, None), ui),
        TargetCommand::Mc(a) => execute(&target::Mc, &request(&a.run, a.trials, Some(&a.mc)), ui),
    }
}

/// `marsnet tcm ...`.
pub fn tcm(cmd: &TcmCommand, ui: &Ui) -> Result<(), Failure> {
    match cmd {
        TcmCommand::Design(a) => execute(&tcm::Design, &request(a, None, None), ui),
        TcmCommand::Mc(a) => execute(&tcm::Mc, &request(&a.run, a.samples, Some(&a.mc)), ui),
    }
}

/// `marsnet link ...`.
pub fn link(cmd: &LinkCommand, ui: &Ui) -> Result<(), Failure> {
    match cmd {
        LinkCommand::Design(a) => execute(&link::Design, &request(a, None, None), ui),
        LinkCommand::Mc(a) => execute(&link::Mc, &request(&a.run, a.cases, Some(&a.mc)), ui),
    }
}

/// `marsnet merge DIR... --out DIR`: the first shard's manifest names the study; the engine
/// verifies every shard and writes the files of the unsharded run.
pub fn merge(dirs: &[PathBuf], out: &Path, force: bool, ui: &Ui) -> Result<(), Failure> {
    let Some(first) = dirs.first() else {
        return Err(Failure::Input(anyhow::anyhow!("merge needs shard folders")));
    };
    let m = marsnet_engine::read_manifest(first).map_err(failure)?;
    match m.command.as_str() {
        "target mc" => merged(&target::Mc, dirs, out, force, ui),
        "tcm mc" => merged(&tcm::Mc, dirs, out, force, ui),
        "link mc" => merged(&link::Mc, dirs, out, force, ui),
        other => Err(Failure::Input(anyhow::anyhow!(
            "`{}` is a shard of `{other}`, which has no merge (only `target mc`, `tcm mc` and `link mc`)",
            first.display()
        ))),
    }
}
