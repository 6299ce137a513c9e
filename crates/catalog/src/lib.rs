//! marsnet's catalogue: every analysis it runs, by its command name (`target mc`, ...), and
//! `trade` over them. The command line and the Python module dispatch through it, so a
//! command means the same study from both doors.

use std::path::{Path, PathBuf};

use marsnet_engine::{
    EngineError, Finished, RunRequest, ScenarioChoice, Study, StudyInfo, Ui, Verify,
};
use marsnet_link::study as link;
use marsnet_probes::study as target;
use marsnet_scenario::Source;
use marsnet_tcm::study as tcm;
use marsnet_trade::{PointRunner, Runner, Trade};

/// Every command name, in the order `--help` lists them.
pub const COMMANDS: [&str; 8] = [
    "target sweep",
    "target design",
    "target mc",
    "tcm design",
    "tcm mc",
    "tcm budget",
    "link design",
    "link mc",
];

/// What a caller does with the study a command names (the studies are different types).
pub trait Visit {
    /// The visit's answer.
    type Output;
    /// Called with the named study.
    fn visit<S: Study + Send + 'static>(self, study: S) -> Self::Output;
}

/// `marsnet trade`, whose points run the analyses of this catalogue.
pub const TRADE: Trade = Trade::new(point_runner);

/// The runner of an analysis command's points on the base scenario `choice` names (a
/// trade's).
///
/// # Errors
/// An unknown command, `trade` itself, or a scenario that cannot be read.
pub fn point_runner(
    command: &str,
    choice: &ScenarioChoice,
) -> Result<Box<dyn PointRunner>, String> {
    struct Make(Source);
    impl Visit for Make {
        type Output = Box<dyn PointRunner>;
        fn visit<S: Study + Send + 'static>(self, study: S) -> Self::Output {
            Box::new(Runner::new(study, self.0))
        }
    }
    if !COMMANDS.contains(&command) {
        return Err(format!(
            "`{command}` is not an analysis command; a trade runs one of {}",
            COMMANDS.join(", ")
        ));
    }
    let word = command.split(' ').next().unwrap_or_default();
    let source = choice
        .source(word)
        .map_err(|e| marsnet_engine::error_chain(&e))?;
    with_study(command, Make(source)).map_err(|e| e.to_string())
}

/// Call `v` with the study `command` names (an analysis of [`COMMANDS`], or `trade`).
///
/// # Errors
/// [`EngineError::Usage`] for a name that is not one of [`COMMANDS`], listing them.
pub fn with_study<V: Visit>(command: &str, v: V) -> Result<V::Output, EngineError> {
    let words: Vec<&str> = command.split_whitespace().collect();
    Ok(match words.as_slice() {
        ["target", "sweep"] => v.visit(target::Sweep),
        ["target", "design"] => v.visit(target::Design),
        ["target", "mc"] => v.visit(target::Mc),
        ["tcm", "design"] => v.visit(tcm::Design),
        ["tcm", "mc"] => v.visit(tcm::Mc),
        ["tcm", "budget"] => v.visit(tcm::Budget),
        ["link", "design"] => v.visit(link::Design),
        ["link", "mc"] => v.visit(link::Mc),
        ["trade"] => v.visit(TRADE),
        _ => {
            return Err(EngineError::Usage(format!(
                "unknown command `{command}`; the commands are {}",
                COMMANDS.join(", ")
            )));
        }
    })
}

/// The [`StudyInfo`] of `command` (its trial label, whether it has trials).
///
/// # Errors
/// As [`with_study`].
pub fn info(command: &str) -> Result<StudyInfo, EngineError> {
    struct Info;
    impl Visit for Info {
        type Output = StudyInfo;
        fn visit<S: Study + Send + 'static>(self, _: S) -> StudyInfo {
            S::INFO
        }
    }
    with_study(command, Info)
}

/// Run `command` as `req` asks (on the current rayon pool) and commit its outputs.
///
/// # Errors
/// [`EngineError`]: an unknown command, a bad scenario or flag, a failed analysis.
pub fn run(command: &str, req: &RunRequest, ui: &Ui) -> Result<Finished, EngineError> {
    struct Go<'a>(&'a RunRequest, &'a Ui);
    impl Visit for Go<'_> {
        type Output = Result<Finished, EngineError>;
        fn visit<S: Study + Send + 'static>(self, study: S) -> Self::Output {
            marsnet_engine::run(&study, self.0, self.1)
        }
    }
    with_study(command, Go(req, ui))?
}

/// Merge the shard folders `dirs` of one run into `out`: the first shard's manifest names the
/// study; the engine verifies every shard (computing again the records `verify` names) and
/// writes the files of the unsharded run.
///
/// # Errors
/// [`EngineError`]: no folders, a shard of a study without merge, shards that do not form one
/// run.
pub fn merge(
    dirs: &[PathBuf],
    out: &Path,
    force: bool,
    verify: Verify,
    ui: &Ui,
) -> Result<Finished, EngineError> {
    struct Merge<'a>(&'a [PathBuf], &'a Path, bool, Verify, &'a Ui);
    impl Visit for Merge<'_> {
        type Output = Result<Finished, EngineError>;
        fn visit<S: Study + Send + 'static>(self, study: S) -> Self::Output {
            marsnet_engine::merge(&study, self.0, self.1, self.2, self.3, self.4)
        }
    }
    let Some(first) = dirs.first() else {
        return Err(EngineError::Usage("merge needs shard folders".into()));
    };
    let m = marsnet_engine::read_manifest(first)?;
    if info(&m.command).is_ok_and(|i| i.trials.is_some()) {
        with_study(&m.command, Merge(dirs, out, force, verify, ui))?
    } else {
        Err(EngineError::Usage(format!(
            "`{}` is a shard of `{}`, which has no merge (only `target mc`, `tcm mc`, `link mc` and `trade`)",
            first.display(),
            m.command
        )))
    }
}
