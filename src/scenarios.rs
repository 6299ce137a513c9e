//! `marsnet scenarios [show NAME]`.

use marsnet_scenario::{embedded, embedded_scenarios};

use crate::cli::ScenariosAction;
use crate::exit::Failure;
use crate::ui::write_stdout;

/// List the embedded scenarios, or print one.
pub fn run(action: &Option<ScenariosAction>) -> Result<(), Failure> {
    match action {
        None => {
            let w = embedded_scenarios()
                .iter()
                .map(|s| s.name.len())
                .max()
                .unwrap_or(0);
            let mut list = String::new();
            for s in embedded_scenarios() {
                let tag = if s.default { " (default)" } else { "" };
                list.push_str(&format!(
                    "{:<w$}  {:<7} {}{}\n",
                    s.name,
                    s.command,
                    s.summary(),
                    tag,
                    w = w
                ));
            }
            write_stdout(list.as_bytes(), "the scenario list")
        }
        Some(ScenariosAction::Show { name }) => {
            let s = embedded(name).map_err(|e| Failure::Input(e.into()))?;
            write_stdout(s.text.as_bytes(), "the scenario")
        }
    }
}
