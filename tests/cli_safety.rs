//! Issue 20 regression tests at the command line: the output folder (what `--force` replaces,
//! links, `.`, a re-run of the default), interruption (SIGINT, SIGTERM, SIGKILL), a closed or
//! full stdout, and conflicting flags. Each case failed before its fix.

mod common;

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use common::{copy_shards, forge, leftovers, marsnet, marsnet_fails, marsnet_ok, text, write};

/// Start a long `target mc` into `dir/out`, and wait until its staging folder exists (the run is
/// past its checks and computing).
fn start_long_run(dir: &Path) -> Child {
    let child = common::spawn(
        &["-q", "target", "mc", "--trials", "200000", "--out", "out"],
        dir,
    );
    let started = Instant::now();
    while leftovers(dir).is_empty() {
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "no staging folder"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    child
}

fn signal(child: &Child, name: &str) {
    let ok = Command::new("kill")
        .args([&format!("-{name}"), &child.id().to_string()])
        .status()
        .expect("kill");
    assert!(ok.success());
}

#[test]
fn cli_interrupted_runs_leave_no_staging_folder() {
    for (sig, code) in [("INT", 130), ("TERM", 143)] {
        let tmp = tempfile::tempdir().expect("tempdir");
        let child = start_long_run(tmp.path());
        signal(&child, sig);
        let out = child.wait_with_output().expect("wait");
        let err = text(&out.stderr);
        println!("SIG{sig}: exit {:?}: {err}", out.status.code());
        assert_eq!(out.status.code(), Some(code), "SIG{sig}: {err}");
        assert!(err.contains("interrupted"), "{err}");
        assert_eq!(leftovers(tmp.path()), Vec::<String>::new(), "SIG{sig}");
        assert!(!tmp.path().join("out").exists());
    }
}

#[test]
fn cli_a_killed_runs_staging_folder_is_swept_by_the_next_run() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut child = start_long_run(tmp.path());
    child.kill().expect("SIGKILL");
    child.wait().expect("wait");
    let left = leftovers(tmp.path());
    assert_eq!(left.len(), 1, "SIGKILL cannot clean up: {left:?}");
    marsnet_ok(&["-q", "target", "sweep", "--out", "next"], tmp.path());
    assert_eq!(leftovers(tmp.path()), Vec::<String>::new());
}

#[test]
fn cli_force_replaces_only_folders_marsnet_wrote() {
    let tmp = tempfile::tempdir().expect("tempdir");
    std::fs::create_dir(tmp.path().join("study")).expect("mkdir");
    write(tmp.path(), "study/study.toml", "[mc]\ntrials = 4\n");
    let err = marsnet_fails(
        &["-q", "target", "sweep", "--out", "study", "--force"],
        tmp.path(),
        2,
        &["was not written by marsnet", ".marsnet-output"],
    );
    assert!(err.contains("study"), "{err}");
    assert!(
        tmp.path().join("study/study.toml").is_file(),
        "user file kept"
    );
    marsnet_ok(&["-q", "target", "sweep", "--out", "run"], tmp.path());
    assert!(tmp.path().join("run/.marsnet-output").is_file());
    marsnet_ok(
        &["-q", "target", "sweep", "--out", "run", "--force"],
        tmp.path(),
    );
    assert_eq!(leftovers(tmp.path()), Vec::<String>::new());
}

#[test]
fn cli_links_dots_and_unwritable_places_are_refused_before_the_run() {
    let tmp = tempfile::tempdir().expect("tempdir");
    std::fs::create_dir(tmp.path().join("real")).expect("mkdir");
    std::os::unix::fs::symlink("real", tmp.path().join("link")).expect("symlink");
    std::os::unix::fs::symlink("nowhere", tmp.path().join("dangling")).expect("symlink");
    for out in ["link", "dangling"] {
        marsnet_fails(
            &["-q", "target", "sweep", "--out", out, "--force"],
            tmp.path(),
            2,
            &["symbolic link"],
        );
    }
    for out in [".", "..", "/"] {
        marsnet_fails(
            &["-q", "target", "sweep", "--out", out, "--force"],
            tmp.path(),
            2,
            &["must end in a folder name"],
        );
    }
    marsnet_fails(
        &["-q", "target", "sweep", "--out", "/proc/marsnet-run"],
        tmp.path(),
        2,
        &["cannot write an output folder"],
    );
    let long = "x".repeat(250);
    marsnet_ok(&["-q", "target", "sweep", "--out", &long], tmp.path());
    assert!(
        tmp.path()
            .join("real")
            .read_dir()
            .expect("read")
            .next()
            .is_none()
    );
}

#[test]
fn cli_the_default_output_folder_is_replaced_on_a_re_run() {
    let tmp = tempfile::tempdir().expect("tempdir");
    for _ in 0..2 {
        marsnet_ok(&["-q", "target", "sweep"], tmp.path());
    }
    let dir = tmp.path().join("marsnet-out/target-sweep");
    assert!(dir.join("table1.csv").is_file() && dir.join(".marsnet-output").is_file());
    // A folder marsnet did not write is not replaced, even at the default place.
    std::fs::remove_dir_all(&dir).expect("rm");
    std::fs::create_dir(&dir).expect("mkdir");
    write(&dir, "notes.txt", "mine");
    marsnet_fails(
        &["-q", "target", "sweep"],
        tmp.path(),
        2,
        &["was not written by marsnet"],
    );
    assert!(dir.join("notes.txt").is_file());
}

#[test]
fn cli_a_closed_or_full_stdout_still_commits_the_run() {
    let tmp = tempfile::tempdir().expect("tempdir");
    // Closed pipe: the reader is gone before the report is printed.
    let mut child = Command::new(env!("CARGO_BIN_EXE_marsnet"))
        .args(["-q", "target", "sweep", "--out", "piped"])
        .current_dir(tmp.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("wait");
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(tmp.path().join("piped/summary.json").is_file());
    // Full device: the report cannot be written; the results are committed, and the exit says so.
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .expect("/dev/full");
    let out = Command::new(env!("CARGO_BIN_EXE_marsnet"))
        .args(["-q", "target", "sweep", "--out", "full"])
        .current_dir(tmp.path())
        .stdout(full)
        .output()
        .expect("run");
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("writing the report to stdout"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(tmp.path().join("full/summary.json").is_file());
}

#[test]
fn cli_quiet_and_verbose_together_are_refused() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = marsnet(&["-q", "-v", "target", "sweep", "--out", "x"], tmp.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("cannot be used with"));
    assert!(!tmp.path().join("x").exists());
}

#[test]
fn cli_set_values_are_one_toml_value_and_numbers_stay_numbers() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let base = ["-q", "target", "mc", "--trials", "4", "--out", "x"];
    for (set, needle) in [
        ("mc.trials=4\nprobe.beta_kg_m2=99", "a value is one line"),
        ("probe.beta_kg_m2=12#x", "starts a TOML comment"),
        ("probe.beta_kg_m2=1e400", "finite floats"),
        ("mc.seed=9223372036854775808", "within ±9223372036854775807"),
    ] {
        marsnet_fails(
            &[&base[..], &["--set", set]].concat(),
            tmp.path(),
            2,
            &[needle],
        );
    }
    marsnet_fails(
        &[&base[..], &["--seed", "9223372036854775808"]].concat(),
        tmp.path(),
        2,
        &["--seed 9223372036854775808: at most 9223372036854775807"],
    );
    for threads in ["0", "1000000"] {
        marsnet_fails(
            &["-q", "--threads", threads, "target", "sweep", "--out", "t"],
            tmp.path(),
            2,
            &["must be a whole number in 1..=1024"],
        );
    }
}

#[test]
fn cli_merge_checks_the_records_even_when_their_hashes_are_forged() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let base = ["-q", "target", "mc", "--trials", "6"];
    let names = common::shards(&base, 3, tmp.path());
    let merge_fails = |dir: &Path, needles: &[&str]| {
        let mut args = vec!["-q", "merge"];
        args.extend(names.iter().map(String::as_str));
        args.extend(["--out", "merged"]);
        marsnet_fails(&args, dir, 2, needles);
    };
    // A negative center error (field 2 of a target trial record) is refused by its range.
    let a = copy_shards(tmp.path(), &names);
    forge(&a.path().join("s1"), |r| r[0].1[2] = (-3.0).into());
    merge_fails(
        a.path(),
        &[
            "records.msgpack, trial 0",
            "center_error_km = -3: must be finite and in [0, 10700]",
        ],
    );
    // A plausible but changed value is caught by computing the trial again.
    let b = copy_shards(tmp.path(), &names);
    forge(&b.path().join("s2"), |r| {
        let last = r.len() - 1;
        r[last].1[2] = 1.0.into();
    });
    merge_fails(
        b.path(),
        &["trial 4 differs from the same trial computed again"],
    );
    // The untouched shards merge.
    common::merge(true, &names, "merged", tmp.path());
}

#[test]
fn cli_link_merge_refuses_an_impossible_elevation() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let base = ["-q", "link", "mc", "--cases", "4"];
    let names = common::shards(&base, 2, tmp.path());
    // Field 5 of a link case record: the minimum elevations over TD + 1 min, per asset.
    forge(&tmp.path().join("s2"), |r| r[0].1[5][0] = 1e30.into());
    let mut args = vec!["-q", "merge"];
    args.extend(names.iter().map(String::as_str));
    args.extend(["--out", "merged"]);
    marsnet_fails(
        &args,
        tmp.path(),
        2,
        &[
            "trial 1",
            "min_elevation_1min_deg[0] = 1e30: must be finite and in [-90, 90]",
        ],
    );
}

/// Issue 20 item 6: every path key is relative to the scenario file's folder (not the working
/// directory), checked and loaded from the same place, and written absolute into config.toml,
/// so the run's config.toml reproduces it from anywhere.
#[test]
fn cli_paths_are_relative_to_the_scenario_and_written_absolute() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let study = tmp.path().join("study");
    std::fs::create_dir(&study).expect("mkdir");
    let elsewhere = tempfile::tempdir().expect("tempdir");
    let scenario = study.join("s.toml");
    let scenario = scenario.to_str().expect("utf8");
    // tcm: the SPK kernel is looked for beside the scenario (named absolute in the error).
    write(&study, "s.toml", "[ephemeris]\nspk_file = \"de421.bsp\"\n");
    let expected = study.join("de421.bsp");
    marsnet_fails(
        &["-q", "tcm", "design", "--config", scenario, "--out", "t"],
        elsewhere.path(),
        2,
        &[
            "ephemeris.spk_file",
            &format!("`{}` is not a file", expected.display()),
        ],
    );
    // link: an antenna pattern beside the scenario is checked and loaded from there.
    let pattern =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/antennas/wpa_insight_standin.csv");
    std::fs::copy(&pattern, study.join("wpa.csv")).expect("copy");
    write(
        &study,
        "s.toml",
        "[transmitter]\nwpa_pattern = \"wpa.csv\"\n",
    );
    marsnet_ok(
        &["-q", "link", "design", "--config", scenario, "--out", "l"],
        elsewhere.path(),
    );
    let config = elsewhere.path().join("l/config.toml");
    let text = std::fs::read_to_string(&config).expect("config");
    let abs = study.join("wpa.csv");
    assert!(text.contains(&format!("{}", abs.display())), "{text}");
    // The written config.toml runs from a third folder and gives the same results.
    let third = tempfile::tempdir().expect("tempdir");
    let config = config.to_str().expect("utf8");
    marsnet_ok(
        &["-q", "link", "design", "--config", config, "--out", "l2"],
        third.path(),
    );
    let results = |d: &Path| common::summary(d)["results"].clone();
    assert_eq!(
        results(&elsewhere.path().join("l")),
        results(&third.path().join("l2"))
    );
}

/// Issue 20 item 8: `merge ... --out <one of its shards> --force` would overwrite an input.
#[test]
fn cli_merge_refuses_to_write_over_one_of_its_shards() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let names = common::shards(&["-q", "target", "mc", "--trials", "4"], 2, tmp.path());
    let before = std::fs::read(tmp.path().join("s1/records.msgpack")).expect("records");
    marsnet_fails(
        &["-q", "merge", "s1", "s2", "--out", "s1", "--force"],
        tmp.path(),
        2,
        &["is one of the shards being merged"],
    );
    assert_eq!(names, ["s1", "s2"]);
    let after = std::fs::read(tmp.path().join("s1/records.msgpack")).expect("records");
    assert_eq!(before, after, "the shard is untouched");
}

/// Issue 18 item 3 (on the engine's merge): an incomplete set names every missing shard and the
/// command that runs it again; running the printed command and merging again gives the
/// unsharded run, file by file.
#[test]
fn cli_merge_names_the_missing_shards_and_how_to_rerun_them() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let base = ["-q", "target", "mc", "--trials", "9", "--seed", "5"];
    let names = common::shards(&base, 3, tmp.path());
    common::marsnet_with(&base, &["--out", "whole"], tmp.path());
    std::fs::remove_dir_all(tmp.path().join("s2")).expect("lose shard 2");
    let err = marsnet_fails(
        &["-q", "merge", "s1", "s3", "--out", "merged"],
        tmp.path(),
        2,
        &["shard 2/3 is missing", "--shard 2/3 --out s2"],
    );
    let rerun = err
        .lines()
        .find_map(|l| l.trim().strip_prefix("marsnet "))
        .expect("a command line");
    let args: Vec<&str> = rerun.split(' ').collect();
    marsnet_ok(&args, tmp.path());
    common::merge(true, &names, "merged", tmp.path());
    common::assert_same_run(&tmp.path().join("whole"), &tmp.path().join("merged"));
}
