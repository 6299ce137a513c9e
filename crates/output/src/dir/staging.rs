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

/// The staging folders of this process that are not committed yet.
static REGISTRY: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
static SEQUENCE: AtomicU64 = AtomicU64::new(0);

/// The registry, held for a commit (the signal cleanup waits for it, so a commit is never cut
/// half-way).
pub(crate) fn lock() -> MutexGuard<'static, Vec<PathBuf>> {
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
    lock().push(dir.to_path_buf());
}

/// Forget a staging folder (committed or removed).
pub(crate) fn forget(registry: &mut Vec<PathBuf>, dir: &Path) {
    registry.retain(|d| d != dir);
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

/// Remove marked staging and replaced folders in `parent` whose process is gone. Best effort:
/// a folder that cannot be read or removed is left alone.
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
        if !is_alive(pid) && is_marked(&path) {
            let _ = fs::remove_dir_all(&path);
        }
    }
}

/// Remove a folder that another thread may still be writing into: retry while new entries
/// appear (`remove_dir_all` then fails with "directory not empty").
pub(crate) fn remove_racing(dir: &Path) {
    for _ in 0..50 {
        match fs::remove_dir_all(dir) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                std::thread::sleep(std::time::Duration::from_millis(5));
            }
            _ => return,
        }
    }
}

/// Install handlers for SIGINT, SIGTERM and SIGHUP that remove this process's uncommitted
/// staging folders and exit with 128 + the signal number (130 for Ctrl-C). A commit in progress
/// finishes first. Call once, early in `main`.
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
                for dir in registry.drain(..) {
                    remove_racing(&dir);
                }
                eprintln!("marsnet: interrupted (signal {signal}); no output was written");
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
        sweep_stale(root.path());
        assert!(
            !dead.exists(),
            "a marked folder of a dead process is removed"
        );
        assert!(
            dead_unmarked.exists(),
            "an unmarked folder is never removed"
        );
        assert!(mine.exists(), "a live process's folder is kept");
    }
}
