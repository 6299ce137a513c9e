//! Notes on stderr, honouring --quiet and -v; what a command prints on stdout.

use crate::exit::Failure;

/// Write `what` on stdout; a closed pipe (`marsnet ... | head`) ends quietly.
pub fn write_stdout(bytes: &[u8], what: &str) -> Result<(), Failure> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(bytes).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(Failure::Analysis(
            anyhow::Error::from(e).context(format!("writing {what} to stdout")),
        )),
    }
}

/// What the user asked to see on stderr.
#[derive(Debug, Clone, Copy)]
pub struct Ui {
    /// --quiet.
    pub quiet: bool,
    /// -v.
    pub verbose: bool,
}

impl Ui {
    /// The engine's view of the same flags.
    pub fn engine(&self) -> marsnet_engine::Ui {
        marsnet_engine::Ui {
            quiet: self.quiet,
            verbose: self.verbose,
        }
    }

    /// A short note (suppressed by --quiet).
    pub fn note(&self, msg: impl AsRef<str>) {
        if !self.quiet {
            marsnet_output::console::note(msg.as_ref());
        }
    }

    /// Detail shown only with -v.
    pub fn detail(&self, msg: impl AsRef<str>) {
        if self.verbose && !self.quiet {
            marsnet_output::console::note(msg.as_ref());
        }
    }

    /// With -v, list the files of an output directory with their sizes.
    pub fn report_files(&self, dir: &std::path::Path) {
        let list = marsnet_output::dir::listing(dir);
        self.detail(format!("files in {}:\n{list}", dir.display()));
    }
}
