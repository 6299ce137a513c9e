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

const SCENARIOS: &[EmbeddedScenario] = &[
    EmbeddedScenario {
        name: "cerberus-network",
        command: "target",
        default: true,
        text: include_str!("../../../configs/scenarios/cerberus-network.toml"),
    },
    EmbeddedScenario {
        name: "phoenix-open",
        command: "tcm",
        default: true,
        text: include_str!("../../../configs/scenarios/phoenix-open.toml"),
    },
    EmbeddedScenario {
        name: "phoenix-day16",
        command: "tcm",
        default: false,
        text: include_str!("../../../configs/scenarios/phoenix-day16.toml"),
    },
    EmbeddedScenario {
        name: "phoenix-close",
        command: "tcm",
        default: false,
        text: include_str!("../../../configs/scenarios/phoenix-close.toml"),
    },
    EmbeddedScenario {
        name: "insight-2018",
        command: "link",
        default: true,
        text: include_str!("../../../configs/scenarios/insight-2018.toml"),
    },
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
