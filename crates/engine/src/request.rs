//! What the command line asks of a run.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use marsnet_scenario::{Override, ScenarioError, Source, embedded_for};
use marsnet_stats::Shard;

/// Which scenario a run takes.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum ScenarioChoice {
    /// The command's own embedded default (the paper's case).
    #[default]
    Default,
    /// An embedded scenario by name (`--scenario NAME`).
    Embedded(String),
    /// A scenario file (`--config FILE`).
    File(PathBuf),
    /// Scenario text composed by the caller (`name` for messages): a trade described on the
    /// command line.
    Text {
        /// The name in messages and summary.json.
        name: String,
        /// The TOML text.
        text: String,
    },
}

impl ScenarioChoice {
    /// The scenario text this choice names for `command` (`target`, `tcm`, `link`): the file,
    /// the embedded scenario (refused when it belongs to another command), or the command's
    /// own default.
    ///
    /// # Errors
    /// An unreadable file, an unknown embedded name or one of another command.
    pub fn source(&self, command: &str) -> Result<Source, ScenarioError> {
        match self {
            Self::File(path) => Source::from_path(path),
            Self::Embedded(name) => Source::embedded(name, command),
            Self::Text { name, text } => Ok(Source::from_text(name, text.clone())),
            Self::Default => {
                let name = embedded_for(command).map_or(command, |e| e.name);
                Source::embedded(name, command)
            }
        }
    }
}

/// A run as the command line asks for it.
#[derive(Debug, Clone, Default)]
pub struct RunRequest {
    /// The scenario.
    pub scenario: ScenarioChoice,
    /// `--set` overrides, in order.
    pub overrides: Vec<Override>,
    /// `--out` (default `marsnet-out/<command>-<subcommand>`, with `-shard-K-of-N` for a shard;
    /// a previous marsnet run at the default is replaced).
    pub out: Option<PathBuf>,
    /// `--force`: replace a non-empty `--out` that a marsnet run wrote (never another folder).
    pub force: bool,
    /// `--trials` / `--samples` / `--cases`.
    pub trials: Option<u64>,
    /// `--seed`.
    pub seed: Option<u64>,
    /// `--shard K/N`.
    pub shard: Option<Shard>,
    /// Raised by the caller to stop the run (a Python caller's Ctrl-C): the engine stops after
    /// the trial or step in progress, writes nothing and returns an interrupted error
    /// ([`crate::EngineError::is_interrupted`]).
    pub cancel: Option<Arc<AtomicBool>>,
}

/// What the user asked to see on stderr.
#[derive(Debug, Clone, Copy, Default)]
pub struct Ui {
    /// `--quiet`: no notes, no progress bars.
    pub quiet: bool,
    /// `-v`: more detail.
    pub verbose: bool,
}

impl Ui {
    /// A short note on stderr (suppressed by `--quiet`; dropped when stderr cannot take it).
    pub fn note(&self, msg: impl AsRef<str>) {
        if !self.quiet {
            marsnet_output::console::note(msg.as_ref());
        }
    }
}
