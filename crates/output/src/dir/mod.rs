//! The output directory of a run: staged, committed atomically, replaced only when it is
//! marsnet's own.
//!
//! `--out DIR` (default `marsnet-out/<command>-<subcommand>`). The contract (README, "Safety"):
//! - DIR is checked before any computation: it must name a folder (not `.`, `..` or `/`), must
//!   not be a symbolic link (dangling or not), and must be absent, empty, or, under `--force`,
//!   a folder marsnet wrote (it holds the marker file [`MARKER_FILE`]); any other folder is
//!   refused. The staging folder is created beside it at once, so an unwritable location fails
//!   before the run.
//! - Files are written into a hidden staging sibling `.marsnet-partial-<pid>-<n>` (marked);
//!   [`OutputDir::commit`] renames it to DIR. Onto an absent or empty DIR the rename is atomic
//!   and fails if a non-empty DIR appeared during the run (nothing is replaced then); a DIR
//!   marsnet wrote is first renamed aside to a fresh `.marsnet-old-<pid>-<n>`, checked to be
//!   the marked folder, and removed after the new folder is in place.
//! - Dropping an uncommitted `OutputDir`, SIGINT, SIGTERM and SIGHUP (with
//!   [`remove_staging_on_signals`]) remove the staging folder; folders left by a killed process
//!   are removed by the next run in the same parent folder.

mod staging;

use std::fs;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::csv::CsvTable;

pub use staging::{MARKER_FILE, remove_staging_on_signals};

/// The files of a run folder and of its `plots/`, one line each with its size, sorted (what
/// `-v` prints after a run).
pub fn listing(dir: &Path) -> String {
    let mut files: Vec<String> = Vec::new();
    for sub in ["", "plots"] {
        let Ok(rd) = std::fs::read_dir(dir.join(sub)) else {
            continue;
        };
        for e in rd.flatten().filter(|e| e.path().is_file()) {
            let size = e.metadata().map(|m| m.len()).unwrap_or(0);
            let name = Path::new(sub).join(e.file_name());
            files.push(format!("  {:<40} {size:>10} bytes", name.display()));
        }
    }
    files.sort();
    files.join("\n")
}

/// Output-directory errors.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The directory exists with content and `--force` was not given.
    #[error("output directory `{}` exists and is not empty (use --force to replace it)", .0.display())]
    NotEmpty(PathBuf),
    /// `--force` on a folder marsnet did not write.
    #[error(
        "output directory `{}` was not written by marsnet (it has no {MARKER_FILE} file); \
         --force replaces only marsnet output folders: choose another --out or remove it yourself",
        .0.display()
    )]
    NotMarsnet(PathBuf),
    /// The path exists and is not a directory.
    #[error("output path `{}` exists and is not a directory", .0.display())]
    NotADirectory(PathBuf),
    /// The path is a symbolic link.
    #[error("output path `{}` is a symbolic link; give the folder it should be (marsnet does not write through links)", .0.display())]
    Symlink(PathBuf),
    /// The path does not end in a folder name.
    #[error("output path `{}` must end in a folder name (not `.`, `..` or `/`)", .0.display())]
    NoName(PathBuf),
    /// The folder cannot be created there.
    #[error("cannot write an output folder at `{}`", path.display())]
    Location {
        /// The output path.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// The output path changed during the run.
    #[error(
        "output directory `{}` was created or changed by something else during the run; \
         nothing was replaced (re-run with another --out)",
        .0.display()
    )]
    Changed(PathBuf),
    /// A file-system operation failed.
    #[error("{what} `{}`", path.display())]
    Io {
        /// What was being done.
        what: &'static str,
        /// The path.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// JSON serialisation failed.
    #[error("cannot serialise `{name}` as JSON")]
    Json {
        /// File name.
        name: String,
        /// The cause.
        #[source]
        source: serde_json::Error,
    },
    /// A relative file name escapes the directory.
    #[error("output file name `{0}` must be relative and stay inside the output directory")]
    BadName(String),
}

impl OutputError {
    /// Whether the error is about the output location the user chose (exit 2), not a failure
    /// while writing.
    pub fn is_input(&self) -> bool {
        !matches!(self, Self::Io { .. } | Self::Json { .. })
    }
}

fn io<'a>(what: &'static str, path: &'a Path) -> impl FnOnce(std::io::Error) -> OutputError + 'a {
    move |source| OutputError::Io {
        what,
        path: path.to_path_buf(),
        source,
    }
}

/// What stood at the output path when the run started.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Found {
    /// Nothing, or an empty folder.
    Vacant,
    /// A folder marsnet wrote, to be replaced (`--force`).
    Previous,
}

/// A run's output directory, staged in a temporary sibling until committed.
#[derive(Debug)]
pub struct OutputDir {
    final_dir: PathBuf,
    staging: PathBuf,
    found: Found,
    committed: bool,
}

/// `dir` as its parent folder and itself (without a trailing `/.`); `.`, `..` and `/` as the
/// last part are refused.
fn split(dir: &Path) -> Result<(PathBuf, PathBuf), OutputError> {
    let name = match dir.components().next_back() {
        Some(std::path::Component::Normal(n)) => n.to_os_string(),
        _ => return Err(OutputError::NoName(dir.to_path_buf())),
    };
    Ok(match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => (p.to_path_buf(), p.join(name)),
        _ => (PathBuf::from("."), PathBuf::from(name)),
    })
}

/// What is at `dir`, and whether a run may write there.
fn inspect(dir: &Path, force: bool) -> Result<Found, OutputError> {
    let meta = match fs::symlink_metadata(dir) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Found::Vacant),
        Err(source) => {
            return Err(OutputError::Location {
                path: dir.to_path_buf(),
                source,
            });
        }
    };
    if meta.file_type().is_symlink() {
        return Err(OutputError::Symlink(dir.to_path_buf()));
    }
    if !meta.is_dir() {
        return Err(OutputError::NotADirectory(dir.to_path_buf()));
    }
    let empty = fs::read_dir(dir)
        .map_err(|source| OutputError::Location {
            path: dir.to_path_buf(),
            source,
        })?
        .next()
        .is_none();
    if empty {
        Ok(Found::Vacant)
    } else if !force {
        Err(OutputError::NotEmpty(dir.to_path_buf()))
    } else if staging::is_marked(dir) {
        Ok(Found::Previous)
    } else {
        Err(OutputError::NotMarsnet(dir.to_path_buf()))
    }
}

impl OutputDir {
    /// Check `dir` (see the module docs) and create the marked staging folder beside it.
    /// `force` allows replacing a folder marsnet wrote.
    ///
    /// # Errors
    /// [`OutputError`]; every refusal of the location is [`OutputError::is_input`].
    pub fn create(dir: &Path, force: bool) -> Result<Self, OutputError> {
        let (parent, final_dir) = split(dir)?;
        // First put back a previous output that a killed commit left aside, so the check below
        // sees what the user last had.
        staging::sweep_stale(&parent);
        let found = inspect(&final_dir, force)?;
        let location = |source| OutputError::Location {
            path: final_dir.clone(),
            source,
        };
        fs::create_dir_all(&parent).map_err(location)?;
        let staging = staging::fresh_name(&parent, false);
        fs::create_dir(&staging).map_err(location)?;
        staging::register(&staging);
        let out = Self {
            final_dir,
            staging,
            found,
            committed: false,
        };
        out.write_bytes(MARKER_FILE, staging::MARKER_TEXT.as_bytes())?;
        Ok(out)
    }

    /// Where files are being written now (the staging directory).
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// Where the files will be after [`Self::commit`].
    pub fn final_path(&self) -> &Path {
        &self.final_dir
    }

    fn file(&self, rel: &str) -> Result<PathBuf, OutputError> {
        let p = Path::new(rel);
        if p.is_absolute()
            || p.components()
                .any(|c| matches!(c, std::path::Component::ParentDir))
        {
            return Err(OutputError::BadName(rel.to_string()));
        }
        let full = self.staging.join(p);
        if let Some(parent) = full.parent() {
            fs::create_dir_all(parent).map_err(io("cannot create directory", parent))?;
        }
        Ok(full)
    }

    /// Write raw bytes to `rel`.
    pub fn write_bytes(&self, rel: &str, bytes: &[u8]) -> Result<(), OutputError> {
        let p = self.file(rel)?;
        fs::write(&p, bytes).map_err(io("cannot write", &p))
    }

    /// Write pretty-printed JSON to `rel`.
    pub fn write_json(&self, rel: &str, value: &impl Serialize) -> Result<(), OutputError> {
        let mut text = serde_json::to_string_pretty(value).map_err(|source| OutputError::Json {
            name: rel.to_string(),
            source,
        })?;
        text.push('\n');
        self.write_bytes(rel, text.as_bytes())
    }

    /// Write a CSV table to `rel`.
    pub fn write_csv(&self, rel: &str, table: &CsvTable) -> Result<(), OutputError> {
        self.write_bytes(rel, table.to_csv_string().as_bytes())
    }

    /// Move the staged files into place and return the final directory.
    ///
    /// At every instant either the previous output or the new one stands at the output path:
    /// a previous output is swapped with the staging folder in one rename (`RENAME_EXCHANGE`),
    /// then removed. Where the file system cannot exchange, the previous output is renamed
    /// aside carrying the name to restore it as, and a run that finds it after a kill puts it
    /// back ([`staging::sweep_stale`]).
    ///
    /// # Errors
    /// [`OutputError::Changed`] when the output path no longer is what the run found at its
    /// start (nothing is replaced); [`OutputError::Io`] when a rename fails.
    pub fn commit(mut self) -> Result<PathBuf, OutputError> {
        let mut registry = staging::lock();
        let replaced = match self.found {
            Found::Vacant => {
                fs::rename(&self.staging, &self.final_dir).map_err(|e| self.rename_error(e))?;
                None
            }
            Found::Previous => Some(self.replace_previous()?),
        };
        self.committed = true;
        registry.committed(&self.staging, &self.final_dir, replaced.as_deref());
        if let Some(old) = replaced {
            // A folder that cannot be removed is marked and swept by a later run.
            staging::remove_tree(&old);
            registry.removed(&old);
        }
        Ok(self.final_dir.clone())
    }

    /// A failed rename onto the output path: something else put a folder or file there.
    fn rename_error(&self, source: std::io::Error) -> OutputError {
        match source.raw_os_error() {
            Some(code)
                if [
                    rustix::io::Errno::NOTEMPTY.raw_os_error(),
                    rustix::io::Errno::EXIST.raw_os_error(),
                    rustix::io::Errno::NOTDIR.raw_os_error(),
                    rustix::io::Errno::ISDIR.raw_os_error(),
                    rustix::io::Errno::NOENT.raw_os_error(),
                ]
                .contains(&code) =>
            {
                OutputError::Changed(self.final_dir.clone())
            }
            _ => OutputError::Io {
                what: "cannot move output into place at",
                path: self.final_dir.clone(),
                source,
            },
        }
    }

    /// Put the staged folder at the output path in place of the previous output (found marked
    /// at the start and checked again): one exchanging rename, or two renames where the file
    /// system has no exchange. Returns where the previous output is now, to be removed.
    fn replace_previous(&self) -> Result<PathBuf, OutputError> {
        if !staging::is_marked(&self.final_dir) {
            return Err(OutputError::Changed(self.final_dir.clone()));
        }
        let exchanged = rustix::fs::renameat_with(
            rustix::fs::CWD,
            &self.staging,
            rustix::fs::CWD,
            &self.final_dir,
            rustix::fs::RenameFlags::EXCHANGE,
        );
        match exchanged {
            Ok(()) => {
                // The staging name now holds what stood at the output path.
                if staging::is_marked(&self.staging) {
                    Ok(self.staging.clone())
                } else {
                    let _ = rustix::fs::renameat_with(
                        rustix::fs::CWD,
                        &self.staging,
                        rustix::fs::CWD,
                        &self.final_dir,
                        rustix::fs::RenameFlags::EXCHANGE,
                    );
                    Err(OutputError::Changed(self.final_dir.clone()))
                }
            }
            Err(e)
                if [
                    rustix::io::Errno::INVAL,
                    rustix::io::Errno::NOSYS,
                    rustix::io::Errno::OPNOTSUPP,
                ]
                .contains(&e) =>
            {
                self.replace_in_two_renames()
            }
            Err(e) => Err(self.rename_error(e.into())),
        }
    }

    /// [`Self::replace_previous`] without an exchanging rename: the previous output is told its
    /// own name ([`staging::RESTORE_FILE`]), renamed aside, checked to be the marked folder, and
    /// the staged folder renamed into place (the previous one put back if that fails).
    fn replace_in_two_renames(&self) -> Result<PathBuf, OutputError> {
        let parent = self.staging.parent().unwrap_or(Path::new("."));
        let name = self.final_dir.file_name().unwrap_or_default();
        let restore = self.final_dir.join(staging::RESTORE_FILE);
        fs::write(&restore, name.as_encoded_bytes()).map_err(io(
            "cannot prepare the replacement of the previous output",
            &restore,
        ))?;
        let aside = staging::fresh_name(parent, true);
        if let Err(e) = fs::rename(&self.final_dir, &aside) {
            let _ = fs::remove_file(&restore);
            return Err(if e.kind() == std::io::ErrorKind::NotFound {
                OutputError::Changed(self.final_dir.clone())
            } else {
                OutputError::Io {
                    what: "cannot move aside the previous output",
                    path: self.final_dir.clone(),
                    source: e,
                }
            });
        }
        let put_back = || {
            if fs::rename(&aside, &self.final_dir).is_ok() {
                let _ = fs::remove_file(&restore);
            }
        };
        if !staging::is_marked(&aside) {
            put_back();
            return Err(OutputError::Changed(self.final_dir.clone()));
        }
        if let Err(e) = fs::rename(&self.staging, &self.final_dir) {
            put_back();
            return Err(self.rename_error(e));
        }
        Ok(aside)
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if !self.committed {
            let mut registry = staging::lock();
            staging::remove_tree(&self.staging);
            staging::forget(&mut registry, &self.staging);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commit_moves_files_and_drop_cleans_up() {
        let root = tempfile::tempdir().expect("tempdir");
        let out = root.path().join("run");
        {
            let d = OutputDir::create(&out, false).expect("create");
            d.write_bytes("a.txt", b"x").expect("write");
            assert!(!out.exists(), "nothing visible before commit");
        } // dropped uncommitted
        assert!(!out.exists());
        assert_eq!(
            fs::read_dir(root.path()).expect("read").count(),
            0,
            "staging removed"
        );
        let d = OutputDir::create(&out, false).expect("create");
        d.write_bytes("plots/b.txt", b"y").expect("write");
        d.commit().expect("commit");
        assert_eq!(fs::read(out.join("plots/b.txt")).expect("read"), b"y");
        // Refuses a non-empty directory without force; replaces it with force.
        let e = OutputDir::create(&out, false).expect_err("must refuse");
        assert!(e.to_string().contains("--force"), "{e}");
        let d = OutputDir::create(&out, true).expect("force");
        d.write_bytes("c.txt", b"z").expect("write");
        d.commit().expect("commit");
        assert!(out.join("c.txt").exists() && !out.join("plots").exists());
        assert!(
            OutputDir::create(&out, true)
                .expect("ok")
                .write_bytes("../x", b"")
                .is_err()
        );
    }
}

/// The hostile cases of issue 20 (items 2, 3 and 9) at the library level.
#[cfg(test)]
mod safety_tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .expect("read")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_folder_created_during_the_run_is_never_deleted() {
        let root = tempfile::tempdir().expect("tempdir");
        let out = root.path().join("race");
        let run = OutputDir::create(&out, false).expect("create");
        run.write_bytes("summary.json", b"{}").expect("write");
        fs::create_dir(&out).expect("the user makes the folder");
        fs::write(out.join("userfile.txt"), b"x").expect("user file");
        let e = run
            .commit()
            .expect_err("must not replace the user's folder");
        assert!(matches!(e, OutputError::Changed(_)), "{e}");
        assert_eq!(names(&out), ["userfile.txt"]);
        assert_eq!(names(root.path()), ["race"], "staging removed");
    }

    #[test]
    fn two_runs_on_one_new_folder_keep_the_first_and_fail_the_second() {
        let root = tempfile::tempdir().expect("tempdir");
        let out = root.path().join("both");
        let a = OutputDir::create(&out, false).expect("a");
        let b = OutputDir::create(&out, false).expect("b");
        a.write_bytes("who", b"a").expect("write");
        b.write_bytes("who", b"b").expect("write");
        a.commit().expect("first commit");
        let e = b.commit().expect_err("second must fail");
        assert!(matches!(e, OutputError::Changed(_)), "{e}");
        assert_eq!(fs::read(out.join("who")).expect("read"), b"a");
        assert_eq!(names(root.path()), ["both"]);
    }

    #[test]
    fn force_replaces_only_a_marked_folder() {
        let root = tempfile::tempdir().expect("tempdir");
        let study = root.path().join("study");
        fs::create_dir(&study).expect("mkdir");
        fs::write(study.join("study.toml"), b"[mc]").expect("user file");
        let e = OutputDir::create(&study, true).expect_err("user folder");
        assert!(
            matches!(e, OutputError::NotMarsnet(_)) && e.is_input(),
            "{e}"
        );
        assert!(e.to_string().contains(MARKER_FILE), "{e}");
        assert_eq!(names(&study), ["study.toml"]);
        // A marsnet output is replaced, and the folder swapped for a user's during the run is not.
        let out = root.path().join("out");
        OutputDir::create(&out, false)
            .expect("c")
            .commit()
            .expect("commit");
        assert!(
            out.join(MARKER_FILE).is_file(),
            "committed folders carry the marker"
        );
        let run = OutputDir::create(&out, true).expect("force over marsnet's own");
        fs::remove_dir_all(&out).expect("rm");
        fs::create_dir(&out).expect("mkdir");
        fs::write(out.join("mine.txt"), b"x").expect("user file");
        let e = run.commit().expect_err("swapped folder");
        assert!(matches!(e, OutputError::Changed(_)), "{e}");
        assert_eq!(names(&out), ["mine.txt"]);
    }

    #[test]
    fn links_dots_and_files_are_refused_before_anything_is_written() {
        let root = tempfile::tempdir().expect("tempdir");
        let target = root.path().join("real");
        fs::create_dir(&target).expect("mkdir");
        let link = root.path().join("link");
        let dangling = root.path().join("dangling");
        std::os::unix::fs::symlink(&target, &link).expect("symlink");
        std::os::unix::fs::symlink(root.path().join("nowhere"), &dangling).expect("symlink");
        let file = root.path().join("file");
        fs::write(&file, b"x").expect("file");
        for (path, force) in [(&link, false), (&link, true), (&dangling, true)] {
            let e = OutputDir::create(path, force).expect_err("link");
            assert!(matches!(e, OutputError::Symlink(_)) && e.is_input(), "{e}");
        }
        let e = OutputDir::create(&file, true).expect_err("file");
        assert!(matches!(e, OutputError::NotADirectory(_)), "{e}");
        for p in [".", "..", "/", "a/.."] {
            let e = OutputDir::create(Path::new(p), true).expect_err(p);
            assert!(
                matches!(e, OutputError::NoName(_)) && e.is_input(),
                "{p}: {e}"
            );
        }
        assert_eq!(names(root.path()), ["dangling", "file", "link", "real"]);
    }

    #[test]
    fn a_long_name_and_an_unwritable_parent_are_input_errors() {
        let root = tempfile::tempdir().expect("tempdir");
        let long = root.path().join("x".repeat(250));
        let run = OutputDir::create(&long, false).expect("250-byte name");
        run.commit().expect("commit");
        assert!(long.join(MARKER_FILE).exists());
        let e = OutputDir::create(Path::new("/proc/marsnet-out"), false).expect_err("/proc");
        assert!(
            matches!(e, OutputError::Location { .. }) && e.is_input(),
            "{e}"
        );
    }
}
