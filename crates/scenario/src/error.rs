//! Scenario errors.

use std::path::PathBuf;

use crate::read::ReadError;

/// Why a scenario could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read (missing, unreadable, not UTF-8, or more than
    /// [`MAX_TABLE_FILE_BYTES`](crate::table::MAX_TABLE_FILE_BYTES)).
    #[error("cannot read scenario file `{}`", path.display())]
    Io {
        /// The path.
        path: PathBuf,
        /// The cause.
        #[source]
        source: ReadError,
    },
    /// A syntax, unknown-key or type error in the file.
    #[error("scenario `{origin}`{}{}: {message}", line.map(|l| format!(", line {l}")).unwrap_or_default(), key.as_ref().map(|k| format!(", key `{k}`")).unwrap_or_default())]
    File {
        /// The file (or embedded scenario) name.
        origin: String,
        /// 1-based line, when known.
        line: Option<usize>,
        /// The key on that line, when known.
        key: Option<String>,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A `--set` argument that is malformed or gives a bad key or value.
    #[error("--set {arg}: {message}")]
    Override {
        /// The argument as given.
        arg: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// Values out of their allowed ranges (one line each).
    #[error("{}", .0.join("\n"))]
    Invalid(Vec<String>),
    /// No embedded scenario of that name.
    #[error("no embedded scenario `{name}`; available: {}", available.join(", "))]
    UnknownEmbedded {
        /// The name asked for.
        name: String,
        /// The names that exist.
        available: Vec<String>,
    },
    /// An embedded scenario exists but belongs to another command.
    #[error("embedded scenario `{name}` is for `marsnet {command}`, not `marsnet {wanted}`")]
    WrongCommand {
        /// Scenario name.
        name: String,
        /// The command it belongs to.
        command: String,
        /// The command that asked for it.
        wanted: String,
    },
    /// The resolved scenario could not be written back as TOML.
    #[error("cannot serialise the resolved scenario: {0}")]
    Serialize(String),
}
