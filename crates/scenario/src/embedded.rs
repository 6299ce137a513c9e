//! The scenarios compiled into the binary from `configs/scenarios/`.
//!
//! Each file's first line is `# <one-line summary>`; the registry names the command it is for.

use crate::error::ScenarioError;

/// An embedded default scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EmbeddedScenario {
    /// Name used with `--scenario`.
    pub name: &'static str,
    /// The command it configures (`target`, `tcm`, `link`).
    pub command: &'static str,
    /// Whether it is the default of its command.
    pub default: bool,
    /// The TOML text.
    pub text: &'static str,
}

impl EmbeddedScenario {
    /// The one-line summary (the file's first comment line).
    pub fn summary(&self) -> &'static str {
        self.text
            .lines()
            .next()
            .and_then(|l| l.strip_prefix('#'))
            .map(str::trim)
            .unwrap_or("")
    }
}

/// An [`EmbeddedScenario`] whose text is `configs/scenarios/<name>.toml`.
macro_rules! scenario {
    ($name:literal, $command:literal, default: $default:literal) => {
        EmbeddedScenario {
            name: $name,
            command: $command,
            default: $default,
            text: include_str!(concat!("../../../configs/scenarios/", $name, ".toml")),
        }
    };
}

const SCENARIOS: &[EmbeddedScenario] = &[
    scenario!("cerberus-network", "target", default: true),
    scenario!("phoenix-open", "tcm", default: true),
    scenario!("phoenix-day16", "tcm", default: false),
    scenario!("phoenix-close", "tcm", default: false),
    scenario!("insight-2018", "link", default: true),
];

/// All embedded scenarios.
pub fn embedded_scenarios() -> &'static [EmbeddedScenario] {
    SCENARIOS
}

/// The embedded scenario called `name`.
pub fn embedded(name: &str) -> Result<&'static EmbeddedScenario, ScenarioError> {
    SCENARIOS
        .iter()
        .find(|s| s.name == name)
        .ok_or_else(|| ScenarioError::UnknownEmbedded {
            name: name.to_string(),
            available: SCENARIOS.iter().map(|s| s.name.to_string()).collect(),
        })
}

/// The default embedded scenario of `command`, if it has one.
pub fn embedded_for(command: &str) -> Option<&'static EmbeddedScenario> {
    SCENARIOS.iter().find(|s| s.command == command && s.default)
}
