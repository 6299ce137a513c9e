//! Staging folders: their names, the marker that makes a folder marsnet's own, the registry of
//! this process's staging folders (removed on SIGINT/SIGTERM/SIGHUP), and the sweep of folders
//! left behind by processes that are gone (SIGKILL, power loss).
//!
//! Names are short and fixed (`.marsnet-partial-<pid>-<n>`, `.marsnet-old-<pid>-<n>`), so they
//! fit the 255-byte name limit whatever `--out` is called, and two runs never share one.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard, PoisonError};

/// The file that marks a folder as a marsnet output (or staging) folder: `--force` replaces only
/// folders that hold it, and the stale sweep removes only folders that hold it.
pub const MARKER_FILE: &str = ".marsnet-output";

/// What the marker file says (for a user who finds it).
pub(crate) const MARKER_TEXT: &str = "This folder was written by marsnet. `marsnet ... --force` \
may replace it; delete this file to protect the folder from that.\n";

/// Name prefix of a folder being written.
const PARTIAL: &str = ".marsnet-partial-";
/// Name prefix of a replaced output folder on its way out.
const OLD: &str = ".marsnet-old-";

/// What this process has on disk in the middle of a run, for the signal handler: the staging
/// folders not committed yet, the replaced outputs still to remove, and the folder a commit put
/// in place.
#[derive(Debug, Default)]
pub(crate) struct Registry {
    /// Staging folders of uncommitted runs (removed on a signal: nothing was written).
    pending: Vec<PathBuf>,
    /// Previous outputs a commit replaced, not yet removed (removed on a signal too).
    replaced: Vec<PathBuf>,
    /// The output folder the last commit put in place.
    committed: Option<PathBuf>,
}

impl Registry {
    /// A staging folder is committed to `final_dir`; what was there before (if anything) is
    /// now at `replaced`, still to remove.
    pub(crate) fn committed(&mut self, staging: &Path, final_dir: &Path, replaced: Option<&Path>) {
        self.pending.retain(|d| d != staging);
        self.replaced.extend(replaced.map(Path::to_path_buf));
        self.committed = Some(final_dir.to_path_buf());
    }

    /// A replaced output folder is gone.
    pub(crate) fn removed(&mut self, replaced: &Path) {
        self.replaced.retain(|d| d != replaced);
    }
}

/// This process's [`Registry`].
static REGISTRY: Mutex<Registry> = Mutex::new(Registry {
    pending: Vec::new(),
    replaced: Vec::new(),
    committed: None,
});
static SEQUENCE: AtomicU64 = AtomicU64::new(0);

/// The registry, held for a commit (the signal cleanup waits for it, so a commit is never cut
/// half-way).
pub(crate) fn lock() -> MutexGuard<'static, Registry> {
    REGISTRY.lock().unwrap_or_else(PoisonError::into_inner)
}

/// A fresh name for a staging (`partial`) or replaced (`old`) folder in `parent`.
pub(crate) fn fresh_name(parent: &Path, old: bool) -> PathBuf {
    let n = SEQUENCE.fetch_add(1, Ordering::Relaxed);
    let prefix = if old { OLD } else { PARTIAL };
    parent.join(format!("{prefix}{}-{n}", std::process::id()))
}

/// Record a staging folder for the signal cleanup.
pub(crate) fn register(dir: &Path) {
    lock().pending.push(dir.to_path_buf());
}

/// Forget a staging folder that was removed.
pub(crate) fn forget(registry: &mut Registry, dir: &Path) {
    registry.pending.retain(|d| d != dir);
}

/// Whether `dir` is a real folder (not a link) holding the marker file.
pub(crate) fn is_marked(dir: &Path) -> bool {
    let real_dir = fs::symlink_metadata(dir).is_ok_and(|m| m.is_dir());
    real_dir && fs::symlink_metadata(dir.join(MARKER_FILE)).is_ok_and(|m| m.is_file())
}

/// The process id in a staging or replaced folder's name.
fn owner_pid(name: &str) -> Option<i32> {
    let rest = name
        .strip_prefix(PARTIAL)
        .or_else(|| name.strip_prefix(OLD))?;
    let (pid, n) = rest.split_once('-')?;
    n.parse::<u64>().ok()?;
    pid.parse().ok()
}

/// Whether process `pid` exists (a signal-0 probe; "not permitted" means it exists).
fn is_alive(pid: i32) -> bool {
    match rustix::process::Pid::from_raw(pid) {
        Some(p) => !matches!(
            rustix::process::test_kill_process(p),
            Err(rustix::io::Errno::SRCH)
        ),
        None => false,
    }
}

/// The file a commit writes into the previous output before it moves it aside (only where the
/// file system cannot exchange two folders in one rename): it names the folder to put it back
/// as, so that a process killed between the two renames loses nothing (see [`sweep_stale`]).
pub(crate) const RESTORE_FILE: &str = ".marsnet-restore-as";

/// Remove marked staging and replaced folders in `parent` whose process is gone (and empty
/// ones of those names: a removal killed after the marker went). A replaced
/// output whose commit was cut between its two renames (it holds [`RESTORE_FILE`] and its
/// folder name is free) is put back instead, so the previous output survives a kill at any
/// moment. Best effort: a folder that cannot be read or removed is left alone.
pub(crate) fn sweep_stale(parent: &Path) {
    let Ok(entries) = fs::read_dir(parent) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(pid) = name.to_str().and_then(owner_pid) else {
            continue;
        };
        let path = entry.path();
        if is_alive(pid) {
            continue;
        }
        if !is_marked(&path) {
            // The last step of a removal cut short: the marker gone, the folder empty.
            let _ = fs::remove_dir(&path);
            continue;
        }
        if let Some(home) = restore_target(parent, &path)
            && fs::rename(&path, &home).is_ok()
        {
            let _ = fs::remove_file(home.join(RESTORE_FILE));
            continue;
        }
        remove_tree(&path);
    }
}

/// Where a replaced output cut off mid-commit goes back to: the name in its [`RESTORE_FILE`],
/// when that is one plain folder name and nothing stands there now.
fn restore_target(parent: &Path, aside: &Path) -> Option<PathBuf> {
    use std::os::unix::ffi::OsStrExt;
    let file = aside.join(RESTORE_FILE);
    // A plain file of one name (never a FIFO or a link planted there to stall the sweep).
    let meta = fs::symlink_metadata(&file).ok()?;
    if !meta.is_file() || meta.len() > 4096 {
        return None;
    }
    let bytes = fs::read(&file).ok()?;
    let name = Path::new(std::ffi::OsStr::from_bytes(&bytes));
    let mut parts = name.components();
    let plain = matches!(
        (parts.next(), parts.next()),
        (Some(std::path::Component::Normal(_)), None)
    );
    let home = parent.join(name);
    (plain && fs::symlink_metadata(&home).is_err()).then_some(home)
}

/// Remove a marked folder of marsnet's, its marker file last: a removal cut short by a kill
/// leaves a folder that is still marked, so a later run's [`sweep_stale`] finishes it. A folder
/// the user made read-only (`chmod -R a-w`) is made writable again first: marsnet wrote it, and
/// `--force` asked for it to be replaced. Returns whether the folder is gone.
pub(crate) fn remove_tree(dir: &Path) -> bool {
    match remove_marked(dir) {
        Ok(()) => true,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => true,
        Err(e) if e.kind() == std::io::ErrorKind::PermissionDenied => {
            make_writable(dir);
            remove_marked(dir).is_ok()
        }
        Err(_) => false,
    }
}

/// Everything in `dir` but the marker, then the marker, then `dir`.
fn remove_marked(dir: &Path) -> std::io::Result<()> {
    for entry in fs::read_dir(dir)? {
        let entry = entry?;
        if entry.file_name() == MARKER_FILE {
            continue;
        }
        let path = entry.path();
        if entry.file_type()?.is_dir() {
            fs::remove_dir_all(&path)?;
        } else {
            fs::remove_file(&path)?;
        }
    }
    match fs::remove_file(dir.join(MARKER_FILE)) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(e),
        _ => {}
    }
    fs::remove_dir(dir)
}

/// Give the owner write and search permission on `dir` and every folder below it (links are
/// not followed).
fn make_writable(dir: &Path) {
    use std::os::unix::fs::PermissionsExt;
    let Ok(meta) = fs::symlink_metadata(dir) else {
        return;
    };
    if !meta.is_dir() {
        return;
    }
    let mode = meta.permissions().mode();
    let _ = fs::set_permissions(dir, fs::Permissions::from_mode(mode | 0o700));
    if let Ok(entries) = fs::read_dir(dir) {
        for e in entries.flatten() {
            make_writable(&e.path());
        }
    }
}

/// Remove a folder that another thread may still be writing into: retry while new entries
/// appear (`remove_dir_all` then fails with "directory not empty").
pub(crate) fn remove_racing(dir: &Path) {
    for _ in 0..50 {
        if remove_tree(dir) {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
}

/// How long a signal that arrives after the commit waits for the process to finish printing
/// its report before it ends the process anyway.
const AFTER_COMMIT_GRACE: std::time::Duration = std::time::Duration::from_secs(2);

/// Install handlers for SIGINT, SIGTERM and SIGHUP. Before a commit (or without one) the
/// handler removes this process's uncommitted staging folders, says that no output was written
/// and exits with 128 + the signal number (130 for Ctrl-C). A commit in progress finishes
/// first. After a commit the output is complete: the handler removes the replaced previous
/// output if it is still there, says where the output is, and lets the process finish its
/// report (exit 0); a process still busy after [`AFTER_COMMIT_GRACE`] exits with 128 + the
/// signal number. Messages go to stderr when it can take them (never a panic). Call once,
/// early in `main`.
///
/// # Errors
/// The handlers cannot be installed.
pub fn remove_staging_on_signals() -> std::io::Result<()> {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])?;
    std::thread::Builder::new()
        .name("marsnet-signals".into())
        .spawn(move || {
            if let Some(signal) = signals.forever().next() {
                let mut registry = lock();
                let uncommitted = !registry.pending.is_empty();
                for dir in registry.pending.drain(..) {
                    remove_racing(&dir);
                }
                for dir in registry.replaced.drain(..) {
                    remove_tree(&dir);
                }
                match registry.committed.clone() {
                    Some(dir) if !uncommitted => {
                        drop(registry);
                        crate::console::note(&format!(
                            "marsnet: signal {signal} after the output was committed to {}; finishing",
                            dir.display()
                        ));
                        std::thread::sleep(AFTER_COMMIT_GRACE);
                    }
                    _ => crate::console::note(&format!(
                        "marsnet: interrupted (signal {signal}); no output was written"
                    )),
                }
                std::process::exit(128 + signal);
            }
        })?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn owner_pid_reads_only_our_names() {
        assert_eq!(owner_pid(".marsnet-partial-123-0"), Some(123));
        assert_eq!(owner_pid(".marsnet-old-77-12"), Some(77));
        for other in [
            ".marsnet-partial-123",
            ".marsnet-partial-x-1",
            "run",
            ".run.partial-9",
        ] {
            assert_eq!(owner_pid(other), None, "{other}");
        }
    }

    #[test]
    fn this_process_is_alive() {
        let me = i32::try_from(std::process::id()).expect("pid fits i32");
        assert!(is_alive(me));
    }

    #[test]
    fn sweep_removes_marked_folders_of_dead_processes_only() {
        let root = tempfile::tempdir().expect("tempdir");
        // A pid above the kernel's pid_max (4194304) cannot be alive.
        let dead = root.path().join(".marsnet-partial-2147483000-0");
        let dead_unmarked = root.path().join(".marsnet-old-2147483001-0");
        let mine = fresh_name(root.path(), false);
        for d in [&dead, &dead_unmarked, &mine] {
            fs::create_dir(d).expect("mkdir");
        }
        fs::write(dead.join(MARKER_FILE), MARKER_TEXT).expect("marker");
        fs::write(mine.join(MARKER_FILE), MARKER_TEXT).expect("marker");
        fs::write(dead_unmarked.join("notes.txt"), b"a user's file").expect("user file");
        let dead_empty = root.path().join(".marsnet-partial-2147483002-0");
        fs::create_dir(&dead_empty).expect("mkdir");
        sweep_stale(root.path());
        assert!(
            !dead_empty.exists(),
            "an empty folder of a dead process (a removal cut after its marker) is removed"
        );
        assert!(
            !dead.exists(),
            "a marked folder of a dead process is removed"
        );
        assert!(
            dead_unmarked.exists(),
            "an unmarked folder with content is never removed"
        );
        assert!(mine.exists(), "a live process's folder is kept");
    }

    #[test]
    fn a_previous_output_left_aside_by_a_killed_commit_is_put_back() {
        let root = tempfile::tempdir().expect("tempdir");
        let aside = root.path().join(".marsnet-old-2147483003-1");
        fs::create_dir(&aside).expect("mkdir");
        fs::write(aside.join(MARKER_FILE), MARKER_TEXT).expect("marker");
        fs::write(aside.join("summary.json"), b"{}").expect("file");
        fs::write(aside.join(RESTORE_FILE), b"out").expect("restore name");
        sweep_stale(root.path());
        let out = root.path().join("out");
        assert!(out.join("summary.json").is_file(), "put back as out/");
        assert!(!out.join(RESTORE_FILE).exists() && !aside.exists());
        // When out/ exists again (the new output made it), the old one is removed instead; a
        // restore name that is not one plain folder name is never followed.
        for name in ["out", "../escape", "a/b"] {
            fs::create_dir(&aside).expect("mkdir");
            fs::write(aside.join(MARKER_FILE), MARKER_TEXT).expect("marker");
            fs::write(aside.join(RESTORE_FILE), name).expect("restore name");
            sweep_stale(root.path());
            assert!(!aside.exists(), "{name}: removed");
            assert!(out.join("summary.json").is_file(), "{name}: out/ kept");
            assert!(!root.path().join(name).exists() || name == "out", "{name}");
        }
    }
}
