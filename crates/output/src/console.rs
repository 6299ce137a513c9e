//! Diagnostics on stderr that can never decide a run: a note that stderr cannot take (a full
//! disk behind `2>file`, `2>/dev/full`, a closed pipe) is dropped, where `eprintln!` would panic.

use std::io::Write;

/// Write `msg` and a newline to stderr; a failed write is ignored.
pub fn note(msg: &str) {
    let mut err = std::io::stderr().lock();
    let _ = err
        .write_all(msg.as_bytes())
        .and_then(|()| err.write_all(b"\n"));
}
