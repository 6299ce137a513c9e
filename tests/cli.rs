//! End-to-end: the built `marsnet` binary, as a user runs it.

use std::path::Path;
use std::process::{Command, Output};

fn marsnet(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_marsnet"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("runs the binary")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

#[test]
fn cli_target_sweep_reproduces_table1_and_writes_the_output_directory() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = marsnet(&["--quiet", "target", "sweep", "--out", "run"], tmp.path());
    let stdout = text(&out.stdout);
    assert!(
        out.status.success(),
        "exit {:?}\nstderr: {}",
        out.status,
        text(&out.stderr)
    );
    assert!(
        out.stderr.is_empty(),
        "--quiet must keep stderr empty: {}",
        text(&out.stderr)
    );
    // Paper Table 1, 10 cm/s at E-1 day: 10.028 / 163.926 km (see tests/paper_table1.rs for the
    // tolerance check); the table on stdout must show this row.
    let row = stdout
        .lines()
        .find(|l| l.starts_with("10 ") && l.contains("E-1 d"))
        .unwrap_or_else(|| panic!("no 10 cm/s E-1 row in:\n{stdout}"));
    let nums: Vec<f64> = row
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    println!("stdout row: {row}\nparsed: {nums:?}");
    assert!(
        (nums[1] - 10.028).abs() / 10.028 < 0.01,
        "min distance {} vs paper 10.028",
        nums[1]
    );
    assert!(
        (nums[2] - 163.926).abs() / 163.926 < 0.03,
        "max distance {} vs paper 163.926",
        nums[2]
    );

    let dir = tmp.path().join("run");
    for f in [
        "summary.json",
        "config.toml",
        "table1.csv",
        "landing_sites.csv",
    ] {
        assert!(dir.join(f).is_file(), "missing {f}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).expect("read"))
            .expect("json");
    for k in [
        "marsnet_version",
        "command",
        "scenario",
        "config_sha256",
        "seed",
        "threads",
        "wall_s",
        "results",
    ] {
        assert!(summary.get(k).is_some(), "summary.json lacks {k}");
    }
    assert_eq!(summary["command"], "target sweep");
    assert_eq!(summary["scenario"], "cerberus-network");
    let rows = summary["results"]["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 12, "12 distinct cases of Table 1");
    for k in [
        "vj_cm_s",
        "separation_days",
        "min_distance_km",
        "max_distance_km",
        "sites",
    ] {
        assert!(rows[0].get(k).is_some(), "row lacks {k}");
    }
    assert_eq!(rows[0]["sites"].as_array().map(|s| s.len()), Some(4));
    let csv = std::fs::read_to_string(dir.join("table1.csv")).expect("csv");
    assert!(
        csv.starts_with("vj_cm_s,separation_days,min_distance_km,max_distance_km"),
        "{csv}"
    );
    assert_eq!(csv.lines().count(), 13);

    // The resolved config reproduces the run: feed it back with --config.
    let again = marsnet(
        &[
            "-q",
            "target",
            "sweep",
            "--config",
            "run/config.toml",
            "--out",
            "run2",
        ],
        tmp.path(),
    );
    assert!(again.status.success(), "{}", text(&again.stderr));
    let a = std::fs::read_to_string(dir.join("table1.csv")).expect("csv");
    let b = std::fs::read_to_string(tmp.path().join("run2/table1.csv")).expect("csv");
    assert_eq!(a, b, "resolved config.toml must reproduce the run");
    let s2: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(tmp.path().join("run2/summary.json")).expect("read"),
    )
    .expect("json");
    assert_eq!(s2["config_sha256"], summary["config_sha256"]);

    // A second run into the same directory is refused without --force (exit 2), allowed with it.
    let refused = marsnet(&["-q", "target", "sweep", "--out", "run"], tmp.path());
    assert_eq!(refused.status.code(), Some(2));
    assert!(
        text(&refused.stderr).contains("--force"),
        "{}",
        text(&refused.stderr)
    );
    let forced = marsnet(
        &["-q", "target", "sweep", "--out", "run", "--force"],
        tmp.path(),
    );
    assert!(forced.status.success());
}

#[test]
fn cli_malformed_scenario_exits_2_naming_file_line_and_key() {
    let tmp = tempfile::tempdir().expect("tempdir");
    std::fs::write(
        tmp.path().join("bad.toml"),
        "[probe]\nbeta_kg_m2 = 10.0\nbeta_kgm2 = 12.0\n",
    )
    .expect("write");
    let out = marsnet(
        &["target", "sweep", "--config", "bad.toml", "--out", "run"],
        tmp.path(),
    );
    let err = text(&out.stderr);
    println!("{err}");
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("bad.toml") && err.contains("line 3") && err.contains("beta_kgm2"),
        "{err}"
    );
    assert!(
        err.contains("expected one of") && err.contains("beta_kg_m2"),
        "must list allowed keys: {err}"
    );
    assert!(
        !tmp.path().join("run").exists(),
        "a failed run must leave no output"
    );
    assert_eq!(
        std::fs::read_dir(tmp.path()).expect("ls").count(),
        1,
        "no staging left behind"
    );

    std::fs::write(tmp.path().join("neg.toml"), "[probe]\n\nbeta_kg_m2 = -4\n").expect("write");
    let out = marsnet(
        &["target", "sweep", "--config", "neg.toml", "--out", "run"],
        tmp.path(),
    );
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("line 3") && err.contains("probe.beta_kg_m2") && err.contains("> 0"),
        "{err}"
    );

    std::fs::write(tmp.path().join("syntax.toml"), "[probe\nbeta_kg_m2 = 1\n").expect("write");
    let out = marsnet(&["target", "sweep", "--config", "syntax.toml"], tmp.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("line 1"),
        "{}",
        text(&out.stderr)
    );

    let out = marsnet(
        &["target", "sweep", "--set", "entry.speed_m_s=fast"],
        tmp.path(),
    );
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("--set entry.speed_m_s=fast"), "{err}");

    let out = marsnet(&["target", "sweep", "--config", "missing.toml"], tmp.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("missing.toml"));

    let out = marsnet(
        &["target", "sweep", "--set", "atmosphere.file=nope.csv"],
        tmp.path(),
    );
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("nope.csv"), "{err}");
}

#[test]
fn cli_analysis_failure_exits_1_and_leaves_nothing() {
    // A grazing entry skips out: the central trajectory misses the planet.
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = marsnet(
        &[
            "target",
            "sweep",
            "--set",
            "entry.fpa_deg=-0.5",
            "--out",
            "run",
        ],
        tmp.path(),
    );
    let err = text(&out.stderr);
    println!("{err}");
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("misses the planet"), "{err}");
    assert_eq!(
        std::fs::read_dir(tmp.path()).expect("ls").count(),
        0,
        "nothing written"
    );
}

#[test]
fn cli_scenarios_list_and_show() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = marsnet(&["scenarios"], tmp.path());
    assert!(out.status.success());
    let s = text(&out.stdout);
    assert!(
        s.lines()
            .any(|l| l.starts_with("cerberus-network") && l.contains("target")),
        "{s}"
    );
    let out = marsnet(&["scenarios", "show", "cerberus-network"], tmp.path());
    assert!(out.status.success());
    let shown = text(&out.stdout);
    assert!(shown.contains("beta_kg_m2 = 10.0"), "{shown}");
    let out = marsnet(&["scenarios", "show", "nope"], tmp.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("cerberus-network"),
        "must list what exists"
    );
}

#[test]
fn cli_atmosphere_file_relative_to_the_scenario_file() {
    // A user's own table beside the scenario, in the plain CSV format: an exponential profile.
    let tmp = tempfile::tempdir().expect("tempdir");
    let sub = tmp.path().join("study");
    std::fs::create_dir(&sub).expect("mkdir");
    let mut csv = String::from("altitude_m,density_kg_m3\n");
    for k in 0..=40 {
        let h = k as f64 * 5000.0;
        csv.push_str(&format!("{h},{}\n", 0.0158 * (-h / 11_100.0).exp()));
    }
    std::fs::write(sub.join("exp.csv"), csv).expect("write");
    std::fs::write(
        sub.join("s.toml"),
        "[atmosphere]\nfile = \"exp.csv\"\nformat = \"csv\"\n[sweep]\nspeeds_cm_s = [10.0]\nseparations_days = []\n",
    )
    .expect("write");
    let out = marsnet(
        &[
            "-q",
            "target",
            "sweep",
            "--config",
            "study/s.toml",
            "--out",
            "run",
        ],
        tmp.path(),
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let cfg = std::fs::read_to_string(tmp.path().join("run/config.toml")).expect("config");
    let abs = sub.join("exp.csv");
    assert!(
        cfg.contains(&abs.display().to_string()),
        "resolved config must hold the absolute path:\n{cfg}"
    );
    // The resolved config runs from another directory.
    let other = tempfile::tempdir().expect("tempdir");
    let cfg_path = tmp.path().join("run/config.toml");
    let again = marsnet(
        &[
            "-q",
            "target",
            "sweep",
            "--config",
            cfg_path.to_str().expect("utf8"),
            "--out",
            "r2",
        ],
        other.path(),
    );
    assert!(again.status.success(), "{}", text(&again.stderr));
}

#[test]
fn cli_target_design_writes_table2_and_is_identical_for_1_and_2_threads() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let one = marsnet(
        &["-q", "--threads", "1", "target", "design", "--out", "t1"],
        tmp.path(),
    );
    assert!(one.status.success(), "{}", text(&one.stderr));
    let two = marsnet(
        &["-q", "--threads", "2", "target", "design", "--out", "t2"],
        tmp.path(),
    );
    assert!(two.status.success(), "{}", text(&two.stderr));
    let stdout = text(&one.stdout);
    println!("{stdout}");
    assert!(
        stdout.contains("Table 2") && stdout.lines().any(|l| l.starts_with("A ")),
        "{stdout}"
    );
    assert_eq!(
        stdout,
        text(&two.stdout),
        "stdout must not depend on the thread count"
    );
    for f in [
        "table2.csv",
        "fig3_demo.csv",
        "fig4_linearity.csv",
        "fig6_curves.csv",
        "config.toml",
    ] {
        let a = std::fs::read(tmp.path().join("t1").join(f)).expect("file");
        let b = std::fs::read(tmp.path().join("t2").join(f)).expect("file");
        assert_eq!(a, b, "{f} differs between 1 and 2 threads");
    }
    let s: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(tmp.path().join("t1/summary.json")).expect("read"),
    )
    .expect("json");
    assert_eq!(s["command"], "target design");
    let r = &s["results"];
    for k in ["central_site", "vj_m_s", "pairs", "demo", "linearity"] {
        assert!(r.get(k).is_some(), "results lacks {k}");
    }
    let p = &r["pairs"][0];
    for k in [
        "name",
        "downrange_km",
        "crossrange_km",
        "jettison_days",
        "vj_hat",
        "errors_km",
    ] {
        assert!(p.get(k).is_some(), "pair lacks {k}");
    }
    for k in ["r", "theta", "h"] {
        assert!(p["vj_hat"][k].is_f64());
    }
    assert_eq!(p["errors_km"].as_array().map(|e| e.len()), Some(2));
    assert!(r["demo"]["max_error_km"].is_f64());
    let l = &r["linearity"][0];
    for k in ["offset_deg", "direction", "error_km", "vj_m_s", "missed"] {
        assert!(l.get(k).is_some(), "linearity point lacks {k}");
    }
    assert_eq!(
        std::fs::read_to_string(tmp.path().join("t1/table2.csv"))
            .expect("csv")
            .lines()
            .count(),
        4
    );
}

#[test]
fn cli_target_design_no_root_exits_1() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = marsnet(
        &[
            "target",
            "design",
            "--set",
            "design.jettison_speed_m_s=5",
            "--out",
            "x",
        ],
        tmp.path(),
    );
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("does not reach 5 m/s"), "{err}");
    assert!(!tmp.path().join("x").exists());
}

#[test]
fn cli_target_mc_four_shards_merged_equal_the_unsharded_run() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let base = ["-q", "target", "mc", "--trials", "20", "--seed", "7"];
    let whole = marsnet(&[&base[..], &["--out", "whole"]].concat(), tmp.path());
    assert!(whole.status.success(), "{}", text(&whole.stderr));
    let mut dirs = Vec::new();
    for k in 1..=4 {
        let shard = format!("{k}/4");
        let dir = format!("s{k}");
        let out = marsnet(
            &[&base[..], &["--shard", &shard, "--out", &dir]].concat(),
            tmp.path(),
        );
        assert!(out.status.success(), "{}", text(&out.stderr));
        dirs.push(dir);
    }
    let mut args: Vec<&str> = vec!["-q", "merge"];
    args.extend(dirs.iter().map(String::as_str));
    args.extend(["--out", "merged"]);
    let merged = marsnet(&args, tmp.path());
    assert!(merged.status.success(), "{}", text(&merged.stderr));
    let read = |d: &str| -> serde_json::Value {
        serde_json::from_str(
            &std::fs::read_to_string(tmp.path().join(d).join("summary.json")).expect("read"),
        )
        .expect("json")
    };
    let (a, b) = (read("whole"), read("merged"));
    assert_eq!(
        a["results"], b["results"],
        "merged results must equal the unsharded run"
    );
    for k in [
        "command",
        "scenario",
        "config_sha256",
        "seed",
        "marsnet_version",
    ] {
        assert_eq!(a[k], b[k], "{k}");
    }
    let ta = std::fs::read(tmp.path().join("whole/trials.csv")).expect("csv");
    let tb = std::fs::read(tmp.path().join("merged/trials.csv")).expect("csv");
    assert_eq!(ta, tb, "merged trials.csv must equal the unsharded one");
    assert_eq!(
        text(&whole.stdout),
        text(&merged.stdout),
        "same table on stdout"
    );
    assert_eq!(a["results"]["trials"], 20);
    for f in [
        "run.mcap",
        "plots/fig8_landing_sites.png",
        "plots/fig8_landing_sites.svg",
        "plots/hist_center_error.svg",
        "plots/hist_shape_error.png",
    ] {
        assert!(tmp.path().join("whole").join(f).is_file(), "missing {f}");
    }
    for k in [
        "center_error_km",
        "shape_error_km",
        "min_separation_km",
        "max_separation_km",
        "avg_separation_km",
    ] {
        for s in ["mean", "min", "max", "three_sigma", "p50", "p99"] {
            assert!(a["results"][k][s].is_f64(), "results.{k}.{s}");
        }
    }
    assert!(a["results"]["worst_shape_trial"]["trial"].is_u64());
    assert_eq!(a["seed"], 7);

    // Refusals: a shard missing, a shard of another seed.
    let missing = marsnet(&["merge", "s1", "s2", "s3", "--out", "m2"], tmp.path());
    assert_eq!(missing.status.code(), Some(2));
    assert!(
        text(&missing.stderr).contains("shard 4/4 is missing"),
        "{}",
        text(&missing.stderr)
    );
    let other = marsnet(
        &[
            "-q", "target", "mc", "--trials", "20", "--seed", "8", "--shard", "4/4", "--out", "o4",
        ],
        tmp.path(),
    );
    assert!(other.status.success());
    let mixed = marsnet(
        &["merge", "s1", "s2", "s3", "o4", "--out", "m3"],
        tmp.path(),
    );
    let err = text(&mixed.stderr);
    assert_eq!(mixed.status.code(), Some(2), "{err}");
    assert!(
        err.contains("different") && (err.contains("seeds") || err.contains("scenarios")),
        "{err}"
    );
    assert!(!tmp.path().join("m3").exists());
}

#[test]
fn cli_design_and_mc_inputs_are_validated_with_exit_2() {
    let tmp = tempfile::tempdir().expect("tempdir");
    std::fs::write(tmp.path().join("nopairs.toml"), "[design]\npairs = []\n").expect("write");
    for (args, needle) in [
        (
            vec!["target", "design", "--config", "nopairs.toml"],
            "design.pairs",
        ),
        (
            vec!["target", "design", "--set", "design.demo.headings_deg=[]"],
            "design.demo.headings_deg",
        ),
        (
            vec!["target", "mc", "--set", "mc.ensembles=[\"nope\"]"],
            "allowed: marsgram2010-mc200-lat00n",
        ),
        (
            vec!["target", "mc", "--set", "atmosphere.model=exponential"],
            "mc.atmosphere",
        ),
        (vec!["target", "mc", "--trials", "0"], "mc.trials"),
        (vec!["target", "mc", "--shard", "5/4"], "5/4"),
    ] {
        let out = marsnet(&args, tmp.path());
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    // Without density dispersions an exponential nominal atmosphere is fine.
    let out = marsnet(
        &[
            "-q",
            "target",
            "mc",
            "--trials",
            "2",
            "--set",
            "atmosphere.model=exponential",
            "--set",
            "mc.atmosphere=none",
            "--out",
            "e",
        ],
        tmp.path(),
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
}

#[test]
fn cli_tcm_design_writes_the_summary_contract_and_names_bad_schedule_keys() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = marsnet(&["tcm", "design", "--out", "open"], tmp.path());
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    let stdout = text(&out.stdout);
    println!("{stdout}");
    assert!(stdout.contains("TCM-6") && stdout.contains("impact probability"));
    let dir = tmp.path().join("open");
    for f in [
        "summary.json",
        "config.toml",
        "run.mcap",
        "tcms.csv",
        "trajectory.csv",
        "plots/bplane.svg",
        "plots/bplane.png",
    ] {
        assert!(dir.join(f).is_file(), "missing {f}");
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).expect("read"))
            .expect("json");
    assert_eq!(s["command"], "tcm design");
    assert_eq!(s["scenario"], "phoenix-open");
    let r = &s["results"];
    for key in [
        "c3_km2_s2",
        "dla_deg",
        "rla_deg",
        "vinf_arrival_km_s",
        "entry_fpa_deg",
        "fom_m_s",
    ] {
        assert!(r[key].is_f64(), "results.{key}: {}", r[key]);
    }
    for key in ["b_r_km", "b_t_km"] {
        assert!(
            r["aimpoint"][key].is_f64() && r["bias"][key].is_f64(),
            "{key}"
        );
    }
    assert!(
        r["aimpoint"]["entry_epoch_utc"]
            .as_str()
            .is_some_and(|t| t.starts_with("2008-05-26"))
    );
    assert!(r["bias"]["impact_probability"].is_f64() && r["bias"]["removal_dv_m_s"].is_f64());
    let tcms = r["tcms"].as_array().expect("tcms");
    assert_eq!(tcms.len(), 6);
    assert_eq!(tcms[0]["name"], "TCM-1");
    assert!(
        tcms[0]["epoch_utc"]
            .as_str()
            .is_some_and(|t| t.starts_with("2007-08-13"))
    );
    let k = tcms[0]["k_matrix"].as_array().expect("k");
    assert_eq!(k.len(), 3);
    assert!(
        k.iter()
            .all(|row| row.as_array().is_some_and(|r| r.len() == 3))
    );

    // Bad schedule entries: file, line, key and what is allowed.
    std::fs::write(
        tmp.path().join("tcm.toml"),
        "[[tcm]]\nname = \"TCM-1\"\ntime = \"L+10d\"\n\n[[tcm]]\nname = \"TCM-2\"\ntime = \"X+3d\"\n",
    )
    .expect("write");
    let out = marsnet(
        &["tcm", "design", "--config", "tcm.toml", "--out", "bad"],
        tmp.path(),
    );
    let err = text(&out.stderr);
    println!("{err}");
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("tcm.toml")
            && err.contains("line 7")
            && err.contains("tcm[1].time")
            && err.contains("L+10d"),
        "{err}"
    );
    assert!(!tmp.path().join("bad").exists());
}

#[test]
fn cli_tcm_mc_three_shards_merged_equal_the_unsharded_run_for_1_and_2_threads() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let base = ["tcm", "mc", "--samples", "600", "--seed", "11"];
    let run = |extra: &[&str]| {
        let mut args: Vec<&str> = base.to_vec();
        args.extend(extra);
        let out = marsnet(&args, tmp.path());
        assert!(out.status.success(), "{}", text(&out.stderr));
        out
    };
    let whole = run(&["--threads", "2", "--out", "whole"]);
    run(&["--threads", "1", "--out", "one"]);
    for k in 1..=3 {
        let shard = format!("{k}/3");
        let out = format!("s{k}");
        run(&["--shard", &shard, "--out", &out]);
    }
    let merged = marsnet(&["merge", "s1", "s2", "s3", "--out", "merged"], tmp.path());
    assert!(merged.status.success(), "{}", text(&merged.stderr));
    let read = |d: &str| -> serde_json::Value {
        serde_json::from_str(
            &std::fs::read_to_string(tmp.path().join(d).join("summary.json")).expect("read"),
        )
        .expect("json")
    };
    let (w, one, m) = (read("whole"), read("one"), read("merged"));
    assert_eq!(w["results"], one["results"], "1 vs 2 threads");
    assert_eq!(w["results"], m["results"], "merged shards vs unsharded");
    let csv = |d: &str| std::fs::read(tmp.path().join(d).join("samples.csv")).expect("csv");
    assert_eq!(csv("whole"), csv("merged"));
    assert_eq!(
        text(&whole.stdout),
        text(&merged.stdout),
        "same printed tables"
    );
    let r = &w["results"];
    assert_eq!(r["samples"], 600);
    let tcms = r["tcms"].as_array().expect("tcms");
    assert_eq!(tcms.len(), 6);
    for key in ["deterministic", "mean", "sigma", "p99"] {
        assert!(tcms[0]["dv_m_s"][key].is_f64(), "{key}");
    }
    for key in [
        "sigma_b_r_km",
        "sigma_b_t_km",
        "rho",
        "sigma_ltof_s",
        "smaa_km",
        "smia_km",
        "theta_deg",
        "sigma_fpa_deg",
    ] {
        assert!(tcms[5]["delivery"][key].is_f64(), "delivery.{key}");
    }
    for key in ["impact_probability", "q_next", "nnip"] {
        assert!(tcms[2][key].is_f64(), "{key}");
    }
    for key in ["mean", "sigma", "p90", "p95", "p99"] {
        assert!(r["total_dv_m_s"][key].is_f64(), "total_dv_m_s.{key}");
    }
    assert!(r["nnip_total"].is_f64());
    println!("{}", text(&whole.stdout));
}

#[test]
fn cli_link_design_writes_the_summary_contract() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = marsnet(&["-q", "link", "design", "--out", "ld"], tmp.path());
    assert!(out.status.success(), "{}", text(&out.stderr));
    let s: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(tmp.path().join("ld/summary.json")).expect("read"),
    )
    .expect("json");
    let r = &s["results"];
    for k in [
        "entry",
        "parachute",
        "heatshield",
        "lander_separation",
        "touchdown",
    ] {
        assert!(r["events_s"][k].is_f64(), "events_s.{k}");
    }
    let assets = r["assets"].as_array().expect("assets");
    assert_eq!(assets.len(), 5);
    for a in assets {
        for e in [
            "entry",
            "parachute",
            "lander_separation",
            "td_plus_1min",
            "td_plus_5min",
        ] {
            for k in ["range_km", "antenna_angle_deg", "elevation_deg"] {
                assert!(a["events"][e][k].is_f64(), "{} {e}.{k}", a["name"]);
            }
            assert!(a["events"][e].get("rx_dbm").is_some());
            assert!(a["events"][e].get("margin_db").is_some());
        }
    }
    let dte = r["dte"].as_array().expect("dte");
    assert_eq!(dte.len(), 35);
    for k in [
        "launch_date",
        "entry_epoch_utc",
        "antenna_angle_at_entry_deg",
        "earth_elevation_landing_deg",
        "earth_elevation_landing_plus_60s_deg",
        "minutes_to_earth_set",
    ] {
        assert!(dte[0].get(k).is_some(), "dte.{k}");
    }
    assert!(r["sub_mars_point"][0]["lat_deg"].is_f64());
    for k in ["min_deg", "max_deg", "width_deg"] {
        assert!(r["mro_window"][k].is_f64(), "mro_window.{k}");
    }
    let best = r["marco_best"].as_array().expect("marco_best");
    assert_eq!(best.len(), 2);
    for k in ["b_r_km", "b_t_km", "min_margin_db"] {
        assert!(best[0][k].is_f64(), "marco_best.{k}");
    }
    for f in [
        "events.csv",
        "links.csv",
        "dte.csv",
        "sub_mars_point.csv",
        "phasing_map.csv",
        "marco_map.csv",
        "run.mcap",
        "config.toml",
    ] {
        assert!(tmp.path().join("ld").join(f).is_file(), "{f}");
    }
    // A bad key names the file, line and key.
    std::fs::write(
        tmp.path().join("bad.toml"),
        "[timeline]\nstep_s = 1.0\n\n[[orbiter]]\nname = \"MRO\"\nltan_h = 30.0\n",
    )
    .expect("write");
    let bad = marsnet(
        &[
            "-q", "link", "design", "--config", "bad.toml", "--out", "bad",
        ],
        tmp.path(),
    );
    assert_eq!(bad.status.code(), Some(2));
    let msg = text(&bad.stderr);
    assert!(
        msg.contains("bad.toml") && msg.contains("line 6") && msg.contains("orbiter[0].ltan_h"),
        "{msg}"
    );
    assert!(!tmp.path().join("bad").exists());
}

#[test]
fn cli_link_mc_three_shards_merged_equal_the_unsharded_run_for_1_and_2_threads() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let base = ["-q", "link", "mc", "--cases", "90", "--seed", "5"];
    let run = |extra: &[&str]| {
        let mut args: Vec<&str> = base.to_vec();
        args.extend(extra);
        let out = marsnet(&args, tmp.path());
        assert!(out.status.success(), "{}", text(&out.stderr));
        out
    };
    let whole = run(&["--threads", "2", "--out", "whole"]);
    run(&["--threads", "1", "--out", "one"]);
    for k in 1..=3 {
        let shard = format!("{k}/3");
        let out = format!("s{k}");
        run(&["--shard", &shard, "--out", &out]);
    }
    let merged = marsnet(
        &["-q", "merge", "s1", "s2", "s3", "--out", "merged"],
        tmp.path(),
    );
    assert!(merged.status.success(), "{}", text(&merged.stderr));
    let read = |d: &str| -> serde_json::Value {
        serde_json::from_str(
            &std::fs::read_to_string(tmp.path().join(d).join("summary.json")).expect("read"),
        )
        .expect("json")
    };
    let (w, one, m) = (read("whole"), read("one"), read("merged"));
    assert_eq!(w["results"], one["results"], "1 vs 2 threads");
    assert_eq!(w["results"], m["results"], "merged shards vs unsharded");
    for f in ["traces.csv", "cases.csv", "case_traces.f32", "metrics.csv"] {
        let b = |d: &str| std::fs::read(tmp.path().join(d).join(f)).expect("read");
        assert_eq!(b("whole"), b("merged"), "{f}");
    }
    assert_eq!(text(&whole.stdout), text(&merged.stdout));
    let metrics = w["results"]["metrics"].as_array().expect("metrics");
    assert_eq!(metrics.len(), 5 * 7);
    assert_eq!(w["results"]["cases"], 90);
}
