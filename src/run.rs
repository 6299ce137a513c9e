//! Running a study through the engine: the exit code of its error, the report on stdout (after
//! the outputs are committed) and the `-v` file list.

use std::path::{Path, PathBuf};

use marsnet_engine::{EngineError, Finished, RunRequest, Study};

use crate::exit::Failure;
use crate::ui::Ui;

/// An engine error as a failure with its exit code (2 for bad input, 1 otherwise).
pub fn failure(e: EngineError) -> Failure {
    if e.is_input() {
        Failure::Input(e.into())
    } else {
        Failure::Analysis(e.into())
    }
}

/// Print the report on stdout; a closed pipe (`marsnet ... | head`) ends quietly.
fn print_report(text: &str) -> Result<(), Failure> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(Failure::Analysis(
            anyhow::Error::from(e).context("writing the report to stdout"),
        )),
    }
}

fn finished(f: &Finished, ui: &Ui) -> Result<(), Failure> {
    print_report(&f.report)?;
    ui.note(format!("wrote {}", f.dir.display()));
    ui.report_files(&f.dir);
    Ok(())
}

/// Run `study` through the engine, then print its report (the outputs are committed first).
pub fn execute<S: Study>(study: &S, req: &RunRequest, ui: &Ui) -> Result<(), Failure> {
    let f = marsnet_engine::run(study, req, &ui.engine()).map_err(failure)?;
    finished(&f, ui)
}

/// Merge the shard folders of a `study` run, then print its report.
pub fn merged<S: Study>(
    study: &S,
    dirs: &[PathBuf],
    out: &Path,
    force: bool,
    ui: &Ui,
) -> Result<(), Failure> {
    let f = marsnet_engine::merge(study, dirs, out, force, &ui.engine()).map_err(failure)?;
    finished(&f, ui)
}
