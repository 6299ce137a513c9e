//! What the CLI tests share: running the built `marsnet` binary in a folder (to succeed, as
//! shards, or to fail with an exit code and message and no output), checking a run folder
//! (its files, summary.json's header), and comparing two run folders (a run against its
//! shards merged, or against another thread count) file by file: summary.json `results` and
//! identity keys, config.toml, every CSV and `.f32` table byte for byte, every run.mcap
//! message (argv in the metadata record aside) and the list of plots.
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

/// Start the built binary with `args` in `cwd`, stdout discarded and stderr captured (for a
/// run the test signals, kills or times).
pub fn spawn(args: &[&str], cwd: &Path) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_marsnet"))
        .args(args)
        .current_dir(cwd)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("starts the binary")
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

/// Run the binary expecting it to fail with exit `code`: its stderr (printed, and returned for
/// the caller's own checks) must hold each of `needles`, and a `--out` folder that was not
/// there before must not be there after (a failed run leaves no output).
pub fn marsnet_fails(args: &[&str], cwd: &Path, code: i32, needles: &[&str]) -> String {
    let out_dir = args
        .iter()
        .position(|a| *a == "--out")
        .and_then(|i| args.get(i + 1))
        .map(|o| cwd.join(o))
        .filter(|d| !d.exists());
    let out = marsnet(args, cwd);
    let err = text(&out.stderr);
    println!("marsnet {args:?}: exit {:?}\n{err}", out.status.code());
    assert_eq!(out.status.code(), Some(code), "marsnet {args:?}: {err}");
    for needle in needles {
        assert!(
            err.contains(needle),
            "marsnet {args:?}: stderr lacks {needle:?}: {err}"
        );
    }
    if let Some(d) = out_dir {
        assert!(
            !d.exists(),
            "marsnet {args:?} failed but left {}",
            d.display()
        );
    }
    err
}

/// Run `base` as `n` shards, `--shard k/n --out sk` for k = 1..=n, each asserted to succeed;
/// returns the shard folders' names.
pub fn shards(base: &[&str], n: usize, cwd: &Path) -> Vec<String> {
    (1..=n)
        .map(|k| {
            let dir = format!("s{k}");
            marsnet_with(base, &["--shard", &format!("{k}/{n}"), "--out", &dir], cwd);
            dir
        })
        .collect()
}

/// `marsnet [-q] merge DIRS… --out OUT`, asserted to succeed.
pub fn merge<S: AsRef<str>>(quiet: bool, dirs: &[S], out: &str, cwd: &Path) -> Output {
    let mut args: Vec<&str> = if quiet { vec!["-q"] } else { Vec::new() };
    args.push("merge");
    args.extend(dirs.iter().map(AsRef::as_ref));
    args.extend(["--out", out]);
    marsnet_ok(&args, cwd)
}

/// Write `contents` to the file `name` in `dir`.
pub fn write(dir: &Path, name: &str, contents: &str) {
    std::fs::write(dir.join(name), contents).unwrap_or_else(|e| panic!("write {name}: {e}"));
}

/// Assert that each of `names` (paths relative to `dir`) is a file.
pub fn assert_files(dir: &Path, names: &[&str]) {
    for f in names {
        assert!(dir.join(f).is_file(), "{}: missing {f}", dir.display());
    }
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

/// Assert that each of `keys` of the JSON object `v` is a number (`path` names `v` in the
/// messages).
pub fn assert_numbers(v: &serde_json::Value, path: &str, keys: &[&str]) {
    for k in keys {
        assert!(v[k].is_f64(), "{path}.{k}: {} in {v}", v[k]);
    }
}

/// Assert that `dir` holds a run of `command` on `scenario`: summary.json (its header as
/// [`assert_summary_header`] checks it), config.toml and each of `files`; returns the summary.
pub fn assert_run(dir: &Path, command: &str, scenario: &str, files: &[&str]) -> serde_json::Value {
    assert_files(dir, &["summary.json", "config.toml"]);
    assert_files(dir, files);
    let s = summary(dir);
    assert_summary_header(&s, command, scenario);
    s
}

/// Assert the header of a summary.json, the contract of every command: `marsnet_version` (this
/// build's), `command` and `scenario` as given, `config_sha256` (64 lower-case hex digits),
/// `seed` (a number, or null), `threads` (at least 1), `wall_s` (not negative) and the
/// `results` object.
pub fn assert_summary_header(s: &serde_json::Value, command: &str, scenario: &str) {
    assert_eq!(
        s["marsnet_version"],
        marsnet_engine::VERSION,
        "marsnet_version"
    );
    assert_eq!(s["command"], command, "command");
    assert_eq!(s["scenario"], scenario, "scenario");
    let sha = s["config_sha256"].as_str().unwrap_or_default();
    assert!(
        sha.len() == 64
            && sha
                .bytes()
                .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b)),
        "config_sha256: {}",
        s["config_sha256"]
    );
    assert!(
        s.get("seed").is_some_and(|v| v.is_null() || v.is_u64()),
        "seed: {:?}",
        s.get("seed")
    );
    assert!(
        s["threads"].as_u64().is_some_and(|n| n >= 1),
        "threads: {}",
        s["threads"]
    );
    assert!(
        s["wall_s"].as_f64().is_some_and(|t| t >= 0.0),
        "wall_s: {}",
        s["wall_s"]
    );
    assert!(s["results"].is_object(), "results: {}", s["results"]);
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

/// Rewrite a shard's records with `edit` and forge its manifest's hash to match, so only the
/// record checks and merge's re-computation of the trials can catch the edit.
pub fn forge(shard: &Path, edit: impl FnOnce(&mut Vec<(u64, serde_json::Value)>)) {
    use sha2::Digest;
    let file = shard.join("records.msgpack");
    let mut recs: Vec<(u64, serde_json::Value)> =
        rmp_serde::from_slice(&std::fs::read(&file).expect("read")).expect("decode");
    edit(&mut recs);
    let bytes = rmp_serde::to_vec(&recs).expect("encode");
    std::fs::write(&file, &bytes).expect("write");
    let hash: String = sha2::Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    let manifest = shard.join("shard.json");
    let mut m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&manifest).expect("read")).expect("json");
    m["records_sha256"] = hash.into();
    std::fs::write(&manifest, m.to_string()).expect("write");
}

/// Copy the shard folders `names` of `from` into a fresh folder.
pub fn copy_shards(from: &Path, names: &[String]) -> tempfile::TempDir {
    let to = tempfile::tempdir().expect("tempdir");
    for n in names {
        std::fs::create_dir(to.path().join(n)).expect("mkdir");
        for e in std::fs::read_dir(from.join(n)).expect("read") {
            let e = e.expect("entry");
            if e.file_type().expect("type").is_file() {
                std::fs::copy(e.path(), to.path().join(n).join(e.file_name())).expect("copy");
            }
        }
    }
    to
}

/// The staging and replaced folders marsnet has left in `dir`.
pub fn leftovers(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .expect("read")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(".marsnet-"))
        .collect()
}
