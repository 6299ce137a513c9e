//! Errors: [`StudyError`] from an analysis, [`EngineError`] from the driver. Both say whether
//! the input was at fault (exit 2) or the analysis (exit 1).

use std::path::PathBuf;

/// A boxed cause.
pub type Cause = Box<dyn std::error::Error + Send + Sync + 'static>;

/// What an analysis reports to the engine.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The scenario asks for something the analysis cannot do (exit 2).
    #[error("{context}")]
    Input {
        /// What was being done.
        context: String,
        /// The cause.
        #[source]
        source: Cause,
    },
    /// The analysis could not complete (exit 1).
    #[error("{context}")]
    Analysis {
        /// What was being done.
        context: String,
        /// The cause.
        #[source]
        source: Cause,
    },
    /// An output file could not be written (exit 1).
    #[error("writing outputs")]
    Output(#[source] Cause),
    /// The caller asked the run to stop ([`crate::Context::cancel`]); nothing was written.
    #[error("interrupted; no output was written")]
    Interrupted,
}

impl StudyError {
    /// An input problem: `context` says what was being done.
    pub fn input(context: impl Into<String>, source: impl Into<Cause>) -> Self {
        Self::Input {
            context: context.into(),
            source: source.into(),
        }
    }

    /// An analysis failure: `context` says what was being done.
    pub fn analysis(context: impl Into<String>, source: impl Into<Cause>) -> Self {
        Self::Analysis {
            context: context.into(),
            source: source.into(),
        }
    }

    /// An output that could not be written.
    pub fn output(source: impl Into<Cause>) -> Self {
        Self::Output(source.into())
    }

    /// Whether the input is at fault (exit 2).
    pub fn is_input(&self) -> bool {
        matches!(self, Self::Input { .. })
    }

    /// Whether the run was interrupted by its caller.
    pub fn is_interrupted(&self) -> bool {
        matches!(self, Self::Interrupted)
    }
}

impl From<marsnet_output::OutputError> for StudyError {
    fn from(e: marsnet_output::OutputError) -> Self {
        Self::output(e)
    }
}

impl From<marsnet_output::McapError> for StudyError {
    fn from(e: marsnet_output::McapError) -> Self {
        Self::output(e)
    }
}

impl From<marsnet_output::plot::PlotError> for StudyError {
    fn from(e: marsnet_output::plot::PlotError) -> Self {
        Self::output(e)
    }
}

/// What the driver reports to the binary.
#[derive(Debug, thiserror::Error)]
pub enum EngineError {
    /// The scenario file, an override or a flag (exit 2).
    #[error(transparent)]
    Scenario(#[from] marsnet_scenario::ScenarioError),
    /// A flag or value the study cannot take (exit 2).
    #[error("{0}")]
    Usage(String),
    /// The output folder (exit 2 when it is the user's choice that is wrong).
    #[error(transparent)]
    Output(#[from] marsnet_output::OutputError),
    /// The run.mcap log (exit 1).
    #[error(transparent)]
    Mcap(#[from] marsnet_output::McapError),
    /// The study failed.
    #[error("{command}")]
    Study {
        /// `target mc`, ...
        command: String,
        /// The cause.
        #[source]
        source: StudyError,
    },
    /// A shard folder given to `merge` is not usable (exit 2).
    #[error("shard `{}`: {message}", dir.display())]
    Shard {
        /// The folder.
        dir: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The shards do not form one run (exit 2).
    #[error("{0}")]
    Merge(String),
    /// summary.json could not be formed.
    #[error("building summary.json")]
    Summary(#[source] serde_json::Error),
}

impl EngineError {
    /// Whether the input is at fault: exit code 2 rather than 1.
    pub fn is_input(&self) -> bool {
        match self {
            Self::Scenario(_) | Self::Usage(_) | Self::Shard { .. } | Self::Merge(_) => true,
            Self::Output(e) => e.is_input(),
            Self::Study { source, .. } => source.is_input(),
            Self::Mcap(_) | Self::Summary(_) => false,
        }
    }

    /// Whether the run was interrupted by its caller ([`RunRequest::cancel`]).
    ///
    /// [`RunRequest::cancel`]: crate::RunRequest::cancel
    pub fn is_interrupted(&self) -> bool {
        matches!(
            self,
            Self::Study {
                source: StudyError::Interrupted,
                ..
            }
        )
    }
}

/// `e` and its causes, one readable message: the error, then a `  caused by: …` line per
/// cause (what the binary prints after `error: `, and a Python exception's text).
pub fn error_chain(e: &(dyn std::error::Error + 'static)) -> String {
    let mut s = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        s.push_str(&format!("\n  caused by: {c}"));
        cause = c.source();
    }
    s
}
