//! What the CLI tests share: running the built `marsnet` binary in a folder, and comparing two
//! run folders (a run against its shards merged, or against another thread count) file by
//! file: summary.json `results` and identity keys, config.toml, every CSV and `.f32` table
//! byte for byte, every run.mcap message (argv in the metadata record aside) and the list of
//! plots.
//!
//! Each test file that uses it declares `mod common;`; not every file uses every helper.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

/// Run the built binary with `args` in `cwd`.
pub fn marsnet(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_marsnet"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("runs the binary")
}

/// Run the built binary and assert it succeeded (printing its stderr if not).
pub fn marsnet_ok(args: &[&str], cwd: &Path) -> Output {
    let out = marsnet(args, cwd);
    assert!(
        out.status.success(),
        "marsnet {args:?}: exit {:?}\n{}",
        out.status,
        text(&out.stderr)
    );
    out
}

/// Run `base` followed by `extra` and assert success.
pub fn marsnet_with(base: &[&str], extra: &[&str], cwd: &Path) -> Output {
    marsnet_ok(&[base, extra].concat(), cwd)
}

/// `marsnet [-q] merge DIRS… --out OUT`, asserted to succeed.
pub fn merge(quiet: bool, dirs: &[&str], out: &str, cwd: &Path) -> Output {
    let mut args: Vec<&str> = if quiet { vec!["-q"] } else { Vec::new() };
    args.push("merge");
    args.extend(dirs);
    args.extend(["--out", out]);
    marsnet_ok(&args, cwd)
}

/// Bytes as text (lossy).
pub fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// A run folder's summary.json.
pub fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(dir.join("summary.json")).expect("summary.json"))
        .expect("json")
}

/// One run.mcap message: channel topic, schema name, log and publish time, payload.
pub type Message = (String, String, u64, u64, Vec<u8>);

/// Every message of a run.mcap, chunk CRCs checked. The metadata record (argv differs between
/// runs) is not a message.
pub fn mcap_messages(path: &Path) -> Vec<Message> {
    let bytes = std::fs::read(path).expect("read run.mcap");
    mcap::MessageStream::new_with_options(&bytes, mcap::read::Options::ValidateChunkCrcs.into())
        .expect("mcap")
        .map(|m| {
            let m = m.expect("message with a valid CRC");
            (
                m.channel.topic.clone(),
                m.channel
                    .schema
                    .as_ref()
                    .map_or_else(String::new, |s| s.name.clone()),
                m.log_time,
                m.publish_time,
                m.data.to_vec(),
            )
        })
        .collect()
}

/// Sorted names of the files (not folders) in `dir` ending in `ext` (`""` for all); empty
/// when `dir` does not exist.
pub fn files(dir: &Path, ext: &str) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.flatten()
                .filter(|e| e.path().is_file())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.ends_with(ext))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// What [`assert_same_run`] read, for the caller's own checks.
pub struct Compared {
    /// summary.json of the first folder.
    pub summary: serde_json::Value,
    /// The CSV and `.f32` files of the first folder.
    pub tables: Vec<String>,
    /// The run.mcap messages of the first folder (empty without a run.mcap).
    pub messages: Vec<Message>,
    /// The files in the first folder's plots/.
    pub plots: Vec<String>,
}

/// Assert two run folders hold the same run: summary.json `results` and the keys `command`,
/// `scenario`, `config_sha256`, `seed`; config.toml; the same CSV and `.f32` files, byte for
/// byte; the same run.mcap messages; the same plots.
pub fn assert_same_run(a: &Path, b: &Path) -> Compared {
    let (sa, sb) = (summary(a), summary(b));
    assert_eq!(sa["results"], sb["results"], "summary.json results differ");
    for k in ["command", "scenario", "config_sha256", "seed"] {
        assert_eq!(sa[k], sb[k], "summary.json {k}");
    }
    let read = |d: &Path, f: &str| std::fs::read(d.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
    assert_eq!(
        read(a, "config.toml"),
        read(b, "config.toml"),
        "config.toml"
    );
    let tables = |d: &Path| -> Vec<String> {
        files(d, "")
            .into_iter()
            .filter(|f| f.ends_with(".csv") || f.ends_with(".f32"))
            .collect()
    };
    let ta = tables(a);
    assert_eq!(ta, tables(b), "the same CSV and .f32 files");
    for f in &ta {
        assert!(read(a, f) == read(b, f), "{f} differs");
    }
    let messages = if a.join("run.mcap").is_file() {
        let (ma, mb) = (
            mcap_messages(&a.join("run.mcap")),
            mcap_messages(&b.join("run.mcap")),
        );
        assert_eq!(ma.len(), mb.len(), "number of run.mcap messages");
        for (i, (x, y)) in ma.iter().zip(&mb).enumerate() {
            assert!(x == y, "run.mcap message {i} ({} at {}) differs", x.0, x.2);
        }
        ma
    } else {
        assert!(!b.join("run.mcap").exists(), "run.mcap in one folder only");
        Vec::new()
    };
    let plots = files(&a.join("plots"), "");
    assert_eq!(plots, files(&b.join("plots"), ""), "the same plots");
    Compared {
        summary: sa,
        tables: ta,
        messages,
        plots,
    }
}
