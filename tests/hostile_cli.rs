//! The hostile user's reproductions, one test per family: the output commit under a kill or a
//! signal at every rename, `--force` over a read-only output, full and closed stdio, non-UTF-8
//! paths, files that are not regular files, unbounded counts (shards, trials, threads, trade
//! points × trials), names that cannot become file names, and where a bad value is reported.
//! Each run must end with exit 0 and the right output or exit 2 (1 for a lost report) with a
//! clear message, never a panic (exit 101) and never a hang.

mod common;

use std::ffi::OsStr;
use std::os::unix::ffi::OsStrExt;
use std::path::Path;
use std::process::{Command, Output, Stdio};

use common::{leftovers, marsnet, marsnet_fails, marsnet_ok, text};

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_marsnet")
}

/// Run the binary under `strace -f` with the given `-e` expressions (fault injection).
fn under_strace(exprs: &[&str], args: &[&str], cwd: &Path) -> Output {
    let mut cmd = Command::new("strace");
    cmd.args(["-f", "-o", "/dev/null"]);
    for e in exprs {
        cmd.args(["-e", e]);
    }
    cmd.arg(bin())
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("strace runs (it is installed by .ci/run)")
}

/// The command a complete marsnet output folder at `dir` holds (its summary.json's).
fn committed_command(dir: &Path) -> Option<String> {
    let s = std::fs::read_to_string(dir.join("summary.json")).ok()?;
    let v: serde_json::Value = serde_json::from_str(&s).ok()?;
    assert!(
        dir.join(".marsnet-output").is_file(),
        "{}: a marsnet output",
        dir.display()
    );
    v["command"].as_str().map(str::to_string)
}

fn no_panic(out: &Output) {
    let err = text(&out.stderr);
    assert_ne!(out.status.code(), Some(101), "panicked: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// `--force` over a previous output, killed at every call of every syscall that renames or
/// removes (the 1st, 2nd, … `renameat2`, `rename`, `unlinkat`, `rmdir` …, until the run gets
/// through), with and without the exchanging rename (made to fail as on a file system without
/// it). With the exchange the previous or the new output stands at `out/` at every instant;
/// without it the previous output may stand aside between the two renames. Either way the next
/// run in the same folder leaves `out/` holding a complete output and nothing beside it.
#[test]
fn force_replacement_survives_a_kill_at_every_rename_and_removal() {
    let syscalls = [
        "renameat2",
        "rename",
        "renameat",
        "unlink",
        "unlinkat",
        "rmdir",
    ];
    for exchange in [true, false] {
        for syscall in syscalls {
            for when in 1..=200 {
                let tmp = tempfile::tempdir().expect("tempdir");
                marsnet_ok(&["-q", "target", "sweep", "--out", "out"], tmp.path());
                let kill = format!("inject={syscall}:signal=SIGKILL:when={when}");
                let mut exprs = vec![kill.as_str()];
                if !exchange && syscall != "renameat2" {
                    exprs.push("inject=renameat2:error=EINVAL");
                }
                let out = under_strace(
                    &exprs,
                    &["-q", "target", "design", "--out", "out", "--force"],
                    tmp.path(),
                );
                let killed = out.status.code().is_none();
                let after_kill = committed_command(&tmp.path().join("out"));
                println!(
                    "exchange {exchange}, kill at {syscall} #{when}: killed {killed}, out/ {after_kill:?}, left {:?}",
                    leftovers(tmp.path())
                );
                if exchange {
                    assert!(
                        after_kill.is_some(),
                        "{syscall} #{when}: out/ must hold an output, left {:?}",
                        leftovers(tmp.path())
                    );
                }
                marsnet_ok(&["-q", "target", "sweep", "--out", "other"], tmp.path());
                let after_next = committed_command(&tmp.path().join("out"));
                assert!(
                    matches!(
                        after_next.as_deref(),
                        Some("target sweep" | "target design")
                    ),
                    "exchange {exchange}, {syscall} #{when}: out/ holds {after_next:?}"
                );
                if let Some(c) = after_kill {
                    assert_eq!(Some(c), after_next, "the next run keeps what the kill left");
                }
                assert_eq!(
                    leftovers(tmp.path()),
                    Vec::<String>::new(),
                    "{syscall} #{when}"
                );
                if !killed {
                    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
                    assert_eq!(after_next.as_deref(), Some("target design"));
                    break;
                }
            }
        }
    }
}

/// SIGINT or SIGTERM delivered at the commit's rename: the commit finishes, the report is
/// printed and the run succeeds with the new output in place and nothing left beside it.
#[test]
fn a_signal_at_the_commit_reports_the_committed_output() {
    for (signal, exchange) in [("SIGINT", true), ("SIGTERM", true), ("SIGINT", false)] {
        let tmp = tempfile::tempdir().expect("tempdir");
        marsnet_ok(&["-q", "target", "sweep", "--out", "out"], tmp.path());
        let sig = format!("inject=rename,renameat,renameat2:signal={signal}:when=1");
        let mut exprs = vec![sig.as_str()];
        if !exchange {
            exprs.push("inject=renameat2:error=EINVAL");
        }
        let out = under_strace(
            &exprs,
            &["target", "design", "--out", "out", "--force"],
            tmp.path(),
        );
        let err = text(&out.stderr);
        println!(
            "{signal} (exchange {exchange}): exit {:?}\n{err}",
            out.status.code()
        );
        no_panic(&out);
        assert!(!err.contains("no output was written"), "{err}");
        assert_eq!(out.status.code(), Some(0), "{err}");
        assert!(
            text(&out.stdout).contains("linear"),
            "the report is printed"
        );
        assert_eq!(
            committed_command(&tmp.path().join("out")).as_deref(),
            Some("target design")
        );
        assert_eq!(leftovers(tmp.path()), Vec::<String>::new(), "{signal}");
    }
}

/// `--force` over an output the user made read-only (`chmod -R a-w`), as an unprivileged user
/// (root is not held back by modes, so a root test run drops to `nobody` with setpriv): the
/// run replaces it and leaves nothing beside it.
#[test]
fn force_replaces_a_read_only_output_without_leaving_it_aside() {
    use std::os::unix::fs::PermissionsExt;
    let tmp = tempfile::tempdir().expect("tempdir");
    let root = rustix::process::geteuid().is_root();
    let run = |args: &[&str]| -> Output {
        let mut cmd = if root {
            let mut c = Command::new("setpriv");
            c.args([
                "--reuid=65534",
                "--regid=65534",
                "--clear-groups",
                "--",
                bin(),
            ]);
            c
        } else {
            Command::new(bin())
        };
        cmd.args(args)
            .current_dir(tmp.path())
            .output()
            .expect("runs")
    };
    if root {
        std::fs::set_permissions(tmp.path(), std::fs::Permissions::from_mode(0o777))
            .expect("chmod");
    }
    let first = run(&["-q", "target", "sweep", "--out", "out"]);
    assert!(first.status.success(), "{}", text(&first.stderr));
    let out = tmp.path().join("out");
    for dir in [out.join("plots"), out.clone()] {
        for e in std::fs::read_dir(&dir).expect("read") {
            let p = e.expect("entry").path();
            if p.is_file() {
                std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o444))
                    .expect("chmod");
            }
        }
        std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o555)).expect("chmod");
    }
    let second = run(&["-q", "target", "design", "--out", "out", "--force"]);
    assert_eq!(second.status.code(), Some(0), "{}", text(&second.stderr));
    assert_eq!(committed_command(&out).as_deref(), Some("target design"));
    assert_eq!(leftovers(tmp.path()), Vec::<String>::new());
}

/// Run with stdout and stderr sent to `/dev/full` as the test says.
fn with_full(args: &[&str], cwd: &Path, stdout_full: bool, stderr_full: bool) -> Output {
    let full = || {
        Stdio::from(
            std::fs::OpenOptions::new()
                .write(true)
                .open("/dev/full")
                .expect("/dev/full"),
        )
    };
    let mut cmd = Command::new(bin());
    cmd.args(args).current_dir(cwd);
    cmd.stdout(if stdout_full { full() } else { Stdio::piped() });
    cmd.stderr(if stderr_full { full() } else { Stdio::piped() });
    cmd.output().expect("runs")
}

/// A full stderr never decides a run: the analyses, merge and -v succeed with their output, and
/// a bad `--set` is still a usage error (2).
#[test]
fn a_full_stderr_never_decides_the_run() {
    let tmp = tempfile::tempdir().expect("tempdir");
    for (args, code, dir) in [
        (vec!["target", "sweep", "--out", "o"], 0, Some("o")),
        (vec!["-v", "target", "design", "--out", "d"], 0, Some("d")),
        (
            vec!["target", "sweep", "--out", "bad", "--set", "probe.nope=1"],
            2,
            None,
        ),
        (
            vec!["target", "sweep", "--set", "=", "--out", "b2"],
            2,
            None,
        ),
        (vec!["--threads", "0", "target", "sweep"], 2, None),
    ] {
        let out = with_full(&args, tmp.path(), false, true);
        assert_eq!(out.status.code(), Some(code), "{args:?}");
        if let Some(d) = dir {
            assert!(
                tmp.path().join(d).join("summary.json").is_file(),
                "{args:?}"
            );
        }
    }
    let base = ["-q", "target", "mc", "--trials", "4"];
    let names = common::shards(&base, 2, tmp.path());
    let mut args = vec!["-v", "merge"];
    args.extend(names.iter().map(String::as_str));
    args.extend(["--out", "merged"]);
    let out = with_full(&args, tmp.path(), false, true);
    assert_eq!(out.status.code(), Some(0), "merge with a full stderr");
    assert!(tmp.path().join("merged/summary.json").is_file());
}

/// A full stdout: what cannot be printed is an error (exit 1, said on stderr), never a panic
/// and never a silent success; a closed pipe (`| head`) stays quiet and succeeds.
#[test]
fn a_full_stdout_is_an_error_not_a_panic() {
    let tmp = tempfile::tempdir().expect("tempdir");
    for args in [
        vec!["scenarios"],
        vec!["scenarios", "show", "phoenix-open"],
        vec!["--help"],
        vec!["tcm", "mc", "--help"],
        vec!["--version"],
        vec!["man"],
        vec!["completions", "bash"],
    ] {
        let out = with_full(&args, tmp.path(), true, false);
        let err = text(&out.stderr);
        println!("{args:?}: exit {:?}: {err}", out.status.code());
        no_panic(&out);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains("stdout"), "{args:?}: {err}");
    }
    let mut child = Command::new(bin())
        .args(["scenarios"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("wait");
    no_panic(&out);
    assert_eq!(out.status.code(), Some(0));
}

/// Paths that are not UTF-8 are paths like any other: an output folder and a scenario file.
#[test]
fn paths_that_are_not_utf8_work() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out_name = OsStr::from_bytes(b"o\xff");
    let status = Command::new(bin())
        .args(["-q", "target", "sweep", "--out"])
        .arg(out_name)
        .current_dir(tmp.path())
        .output()
        .expect("runs");
    no_panic(&status);
    assert_eq!(status.status.code(), Some(0), "{}", text(&status.stderr));
    assert!(tmp.path().join(out_name).join("summary.json").is_file());
    let config = OsStr::from_bytes(b"c\xff.toml");
    std::fs::write(tmp.path().join(config), "[mc]\ntrials = 3\n").expect("write");
    let run = Command::new(bin())
        .args(["-q", "target", "mc", "--out", "m", "--config"])
        .arg(config)
        .current_dir(tmp.path())
        .output()
        .expect("runs");
    no_panic(&run);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
}

/// A FIFO or a device where a file is expected is refused at once (never a hang), and a
/// record file larger than its manifest allows is refused before it is read.
#[test]
fn fifos_devices_and_oversized_record_files_are_refused() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let fifo = tmp.path().join("f.toml");
    rustix::fs::mkfifoat(
        rustix::fs::CWD,
        &fifo,
        rustix::fs::Mode::RUSR | rustix::fs::Mode::WUSR,
    )
    .expect("mkfifo");
    marsnet_fails(
        &["-q", "target", "sweep", "--config", "f.toml", "--out", "x"],
        tmp.path(),
        2,
        &["not a regular file (a FIFO)"],
    );
    let base = ["-q", "target", "mc", "--trials", "4"];
    let names = common::shards(&base, 2, tmp.path());
    let records = tmp.path().join(&names[1]).join("records.msgpack");
    let merge_fails = |needle: &str| {
        let mut args = vec!["-q", "merge"];
        args.extend(names.iter().map(String::as_str));
        args.extend(["--out", "merged"]);
        marsnet_fails(&args, tmp.path(), 2, &[needle]);
    };
    std::fs::remove_file(&records).expect("rm");
    rustix::fs::mkfifoat(
        rustix::fs::CWD,
        &records,
        rustix::fs::Mode::RUSR | rustix::fs::Mode::WUSR,
    )
    .expect("mkfifo");
    merge_fails("not a regular file (a FIFO)");
    std::fs::remove_file(&records).expect("rm");
    std::os::unix::fs::symlink("/dev/zero", &records).expect("symlink");
    merge_fails("not a regular file (a device)");
    std::fs::remove_file(&records).expect("rm");
    // A sparse file of 64 GiB: its size alone is refused.
    std::fs::File::create(&records)
        .expect("create")
        .set_len(64 << 30)
        .expect("sparse");
    merge_fails("holds more than");
}

/// Shard counts are bounded (and by the trial count), a manifest cannot make a merge allocate
/// without bound, and a message about missing shards stays short.
#[test]
fn shard_counts_are_bounded_and_missing_shards_are_listed_briefly() {
    let tmp = tempfile::tempdir().expect("tempdir");
    for (shard, needle) in [
        ("1/9223372036854775808", "at most 1000000"),
        ("1/1000001", "at most 1000000"),
        ("1/7", "N must be at most the trials"),
    ] {
        marsnet_fails(
            &[
                "-q", "target", "mc", "--trials", "6", "--shard", shard, "--out", "x",
            ],
            tmp.path(),
            2,
            &[needle],
        );
    }
    marsnet_ok(
        &[
            "-q", "target", "mc", "--trials", "6", "--shard", "1/6", "--out", "s1",
        ],
        tmp.path(),
    );
    // A manifest edited to claim a million shards.
    let manifest = tmp.path().join("s1/shard.json");
    let mut m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&manifest).expect("read")).expect("json");
    m["shard"]["count"] = 1_000_000.into();
    m["total_trials"] = 6_000_000.into();
    m["records"] = 6.into();
    std::fs::write(&manifest, m.to_string()).expect("write");
    let err = marsnet_fails(
        &["-q", "merge", "s1", "--out", "merged"],
        tmp.path(),
        2,
        &["and 999989 more", "--shard K/1000000"],
    );
    assert!(err.len() < 4000, "a short message, got {} bytes", err.len());
    m["shard"]["count"] = serde_json::Value::from(u64::MAX);
    std::fs::write(&manifest, m.to_string()).expect("write");
    marsnet_fails(
        &["-q", "merge", "s1", "--out", "merged"],
        tmp.path(),
        2,
        &["names no valid shard"],
    );
}

/// Names that cannot become file names (too long, without a letter or digit) or that would
/// write the same files as another are refused when the scenario loads, before any computing.
#[test]
fn names_that_cannot_name_files_are_refused_at_load() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let long = format!("tcm[0].name=\"{}\"", "T".repeat(250));
    let long_station = format!("station[0].name=\"{}\"", "S".repeat(250));
    for (args, needle) in [
        (vec!["tcm", "mc", "--set", &long], "at most 64"),
        (
            vec!["tcm", "design", "--set", "tcm[1].name=\"...\""],
            "no letter or digit",
        ),
        (vec!["link", "design", "--set", &long_station], "at most 64"),
        (
            vec!["link", "design", "--set", "flyby[1].name=\"mro\""],
            "not distinct",
        ),
        (
            vec!["link", "mc", "--set", "station[0].name=\"Effels-berg\""],
            "not distinct",
        ),
        (
            vec!["link", "design", "--set", "flyby[0].name=\"---\""],
            "no letter or digit",
        ),
    ] {
        let mut all = vec!["-q"];
        all.extend(args.iter().copied());
        all.extend(["--out", "x"]);
        marsnet_fails(&all, tmp.path(), 2, &[needle]);
    }
}

/// Counts the bounds accept but the machine cannot hold are refused with the estimate; a trade
/// bounds its points × trials; `RAYON_NUM_THREADS` is held to the `--threads` bound.
#[test]
fn counts_that_exhaust_the_machine_are_refused() {
    let tmp = tempfile::tempdir().expect("tempdir");
    marsnet_fails(
        &["-q", "tcm", "mc", "--samples", "10000000", "--out", "x"],
        tmp.path(),
        2,
        &["mc.samples", "need about", "GiB", "--shard"],
    );
    trade_fails(
        tmp.path(),
        &["mc.seed=[1, 2]", "--trials", "9000000"],
        &["2 points × 9000000 trials", "at most 10000000"],
    );
    trade_fails(
        tmp.path(),
        &["mc.seed=[1, 2]", "--set", "mc.samples=9000000"],
        &["2 points × 9000000 trials"],
    );
    for (value, code) in [("100000", 2), ("5000", 2), ("abc", 2), ("2", 0), ("0", 0)] {
        let out = Command::new(bin())
            .args(["-q", "target", "sweep", "--out", &format!("r{value}")])
            .env("RAYON_NUM_THREADS", value)
            .current_dir(tmp.path())
            .output()
            .expect("runs");
        let err = text(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(code),
            "RAYON_NUM_THREADS={value}: {err}"
        );
        if code == 2 {
            assert!(
                err.contains("RAYON_NUM_THREADS") && err.contains("1..=1024"),
                "{err}"
            );
        }
    }
    // --threads wins over the variable.
    let out = Command::new(bin())
        .args(["-q", "--threads", "2", "target", "sweep", "--out", "rt"])
        .env("RAYON_NUM_THREADS", "100000")
        .current_dir(tmp.path())
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
}

/// A bad value in a sub-table of an array element (`[orbiter.receiver]`, as the shipped
/// InSight scenario writes it) is reported at its line; a trade described by flags names the
/// key, not a line of text the user never wrote; `10...12:3` is not a range.
#[test]
fn errors_name_the_line_of_sub_table_values_and_the_flags_of_a_trade() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let shown = marsnet_ok(&["scenarios", "show", "insight-2018"], tmp.path());
    let scenario = text(&shown.stdout);
    let lines: Vec<&str> = scenario.lines().collect();
    let header = lines
        .iter()
        .position(|l| l.trim() == "[orbiter.receiver]")
        .expect("the InSight scenario has [orbiter.receiver]");
    let at = header
        + lines[header..]
            .iter()
            .position(|l| l.trim_start().starts_with("threshold_dbm"))
            .expect("a threshold");
    let mut edited: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    edited[at] = "threshold_dbm = nan".into();
    common::write(tmp.path(), "insight.toml", &(edited.join("\n") + "\n"));
    let line = format!("line {}", at + 1);
    let err = marsnet_fails(
        &[
            "-q",
            "link",
            "design",
            "--config",
            "insight.toml",
            "--out",
            "x",
        ],
        tmp.path(),
        2,
        &[&line, "orbiter[0].receiver.threshold_dbm"],
    );
    assert!(!err.contains("default value"), "{err}");
    let err = trade_fails(
        tmp.path(),
        &["mc.seed=1..2:0"],
        &["trade.vary[0].count", "--vary"],
    );
    for wrong in ["the command line", "default value", "line "] {
        assert!(!err.contains(wrong), "{wrong:?} in {err}");
    }
    trade_fails(tmp.path(), &["mc.seed=10...12:3"], &["FROM..TO:COUNT"]);
}

/// `marsnet -q trade tcm mc --vary VARY --metric total_dv_m_s.p99 EXTRA... --out t` must fail
/// with exit 2 and every needle in its message (returned).
fn trade_fails(cwd: &Path, vary_and_extra: &[&str], needles: &[&str]) -> String {
    let (vary, extra) = vary_and_extra.split_first().expect("a --vary");
    let mut args = vec!["-q", "trade", "tcm", "mc", "--vary", vary];
    args.extend(["--metric", "total_dv_m_s.p99"]);
    args.extend(extra);
    args.extend(["--out", "t"]);
    marsnet_fails(&args, cwd, 2, needles)
}

/// `--force` says in its help what it does to files a user put inside a marsnet output folder.
#[test]
fn force_help_says_that_files_inside_go_with_the_folder() {
    let tmp = tempfile::tempdir().expect("tempdir");
    for cmd in [
        vec!["target", "sweep", "--help"],
        vec!["merge", "--help"],
        vec!["trade", "--help"],
    ] {
        let out = marsnet(&cmd, tmp.path());
        assert!(
            text(&out.stdout)
                .to_lowercase()
                .contains("files you put inside"),
            "{cmd:?}"
        );
    }
}

/// One plausible edit of any record of a shard, its hash forged, is refused by the default
/// merge (every record is computed again); `--verify sample=M` with M at least the shard's
/// size does the same, and a bad `--verify` is a usage error.
#[test]
fn merge_refuses_any_edited_record_with_a_forged_hash() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let base = ["-q", "target", "mc", "--trials", "30"];
    let names = common::shards(&base, 3, tmp.path());
    // Shard 2 holds trials 1, 4, …, 28: edit each position in turn (first, middle, last and the
    // ones between, which a spot check of three would miss).
    for (pos, verify) in [(1, "all"), (3, "all"), (6, "sample=10"), (8, "all")] {
        let copy = common::copy_shards(tmp.path(), &names);
        let trial = 1 + 3 * pos;
        common::forge(&copy.path().join(&names[1]), |r| {
            let v = r[pos].1[2].as_f64().expect("center error");
            r[pos].1[2] = (v * 1.07).into();
        });
        let mut args = vec!["-q", "merge", "--verify", verify];
        args.extend(names.iter().map(String::as_str));
        args.extend(["--out", "merged"]);
        let needle = format!("trial {trial} differs from the same trial computed again");
        marsnet_fails(&args, copy.path(), 2, &[&needle]);
    }
    for bad in ["some", "sample=0", "sample=x"] {
        let mut args = vec!["-q", "merge", "--verify", bad];
        args.extend(names.iter().map(String::as_str));
        args.extend(["--out", "merged"]);
        marsnet_fails(&args, tmp.path(), 2, &["--verify"]);
    }
    let mut args = vec!["-q", "merge", "--verify", "sample=2"];
    args.extend(names.iter().map(String::as_str));
    args.extend(["--out", "merged"]);
    marsnet_ok(&args, tmp.path());
}
