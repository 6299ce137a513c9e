//! Running a study through the engine: the exit code of its error, the report on stdout (after
//! the outputs are committed) and the `-v` file list.

use std::path::{Path, PathBuf};

use marsnet_engine::{EngineError, Finished, RunRequest, Verify};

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

fn finished(f: &Finished, ui: &Ui) -> Result<(), Failure> {
    crate::ui::write_stdout(f.report.as_bytes(), "the report")?;
    ui.note(format!("wrote {}", f.dir.display()));
    ui.report_files(&f.dir);
    Ok(())
}

/// Run `command` through the engine, then print its report (the outputs are committed first).
pub fn execute(command: &str, req: &RunRequest, ui: &Ui) -> Result<(), Failure> {
    let f = marsnet_catalog::run(command, req, &ui.engine()).map_err(failure)?;
    finished(&f, ui)
}

/// Merge the shard folders of one run, then print its report.
pub fn merged(
    dirs: &[PathBuf],
    out: &Path,
    force: bool,
    verify: Verify,
    ui: &Ui,
) -> Result<(), Failure> {
    let f = marsnet_catalog::merge(dirs, out, force, verify, &ui.engine()).map_err(failure)?;
    finished(&f, ui)
}
