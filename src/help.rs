//! `marsnet completions SHELL` and `marsnet man [COMMAND...]`: generated from the same clap
//! definition as the parser (clap_complete, clap_mangen), so they never drift from it.

use clap::CommandFactory;

use crate::cli::Cli;
use crate::exit::Failure;
use crate::ui::write_stdout;

/// The completion script of `shell`.
pub fn completions(shell: clap_complete::Shell) -> Result<(), Failure> {
    let mut cmd = Cli::command();
    let mut buf = Vec::new();
    clap_complete::generate(shell, &mut cmd, "marsnet", &mut buf);
    write_stdout(&buf, "the completions")
}

/// The man page of `marsnet` or of the command `words` names (`marsnet-tcm-mc(1)`).
pub fn man(words: &[String]) -> Result<(), Failure> {
    let mut cmd = Cli::command();
    cmd.build();
    let mut page = cmd;
    let mut name = String::from("marsnet");
    for w in words {
        let Some(sub) = page.find_subcommand(w).cloned() else {
            let known: Vec<String> = page
                .get_subcommands()
                .map(|s| s.get_name().to_string())
                .filter(|s| s != "help")
                .collect();
            return Err(Failure::Input(anyhow::anyhow!(
                "`marsnet man {}`: `{name}` has no command `{w}` (it has {})",
                words.join(" "),
                if known.is_empty() {
                    "none".to_string()
                } else {
                    known.join(", ")
                }
            )));
        };
        name = format!("{name}-{w}");
        page = sub.name(name.clone());
    }
    let mut buf = Vec::new();
    clap_mangen::Man::new(page)
        .render(&mut buf)
        .map_err(|e| Failure::Analysis(anyhow::Error::from(e).context("rendering the man page")))?;
    write_stdout(&buf, "the man page")
}
