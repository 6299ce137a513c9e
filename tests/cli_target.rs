//! End-to-end: `marsnet target sweep|design|mc` and `marsnet merge` of `target mc` shards, as a
//! user runs them (the built binary).

mod common;

use common::{
    assert_files, assert_run, assert_same_run, marsnet, marsnet_fails, marsnet_ok, marsnet_with,
    merge, shards, summary, text,
};

#[test]
fn cli_target_mc_three_shards_merged_equal_the_unsharded_run_file_by_file() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let base = ["-q", "target", "mc", "--trials", "30"];
    let whole = marsnet_with(&base, &["--out", "whole"], tmp.path());
    let dirs = shards(&base, 3, tmp.path());
    for dir in &dirs {
        assert_files(&tmp.path().join(dir), &["shard.json", "records.msgpack"]);
    }
    let merged = merge(true, &dirs, "merged", tmp.path());
    let (w, m) = (tmp.path().join("whole"), tmp.path().join("merged"));
    let same = assert_same_run(&w, &m);
    assert_eq!(same.summary["results"]["trials"], 30);
    assert_eq!(
        same.summary["marsnet_version"],
        summary(&m)["marsnet_version"],
        "summary.json marsnet_version"
    );
    let csvs = &same.tables;
    assert!(csvs.contains(&"trials.csv".to_string()), "{csvs:?}");
    assert!(
        csvs.contains(&"nominal_network.csv".to_string()),
        "{csvs:?}"
    );
    assert!(
        same.messages
            .iter()
            .filter(|x| x.0 == "/target/trial")
            .count()
            == 30
    );
    assert!(
        same.plots.contains(&"fig8_landing_sites.svg".to_string()),
        "{:?}",
        same.plots
    );
    assert_eq!(text(&whole.stdout), text(&merged.stdout), "same report");
    assert!(text(&whole.stdout).contains("Table 4"));

    // Verified, not trusted: one changed byte in a shard's records is refused (exit 2).
    let rec = tmp.path().join("s2/records.msgpack");
    let mut bytes = std::fs::read(&rec).expect("records");
    let last = bytes.len() - 1;
    bytes[last] ^= 1;
    std::fs::write(&rec, &bytes).expect("edit");
    // A refused merge writes nothing.
    marsnet_fails(
        &["merge", "s1", "s2", "s3", "--out", "m2"],
        tmp.path(),
        2,
        &["records.msgpack", "hash"],
    );
}

#[test]
fn cli_target_mc_decomposition_is_refused_for_a_shard() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let args = [
        "target",
        "mc",
        "--trials",
        "4",
        "--set",
        "mc.decompose_trials=2",
        "--shard",
        "1/2",
        "--out",
        "s",
    ];
    marsnet_fails(&args, tmp.path(), 2, &["runs only unsharded"]);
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
    let files = ["table1.csv", "landing_sites.csv"];
    let summary = assert_run(&dir, "target sweep", "cerberus-network", &files);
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
    marsnet_ok(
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
    let a = std::fs::read_to_string(dir.join("table1.csv")).expect("csv");
    let b = std::fs::read_to_string(tmp.path().join("run2/table1.csv")).expect("csv");
    assert_eq!(a, b, "resolved config.toml must reproduce the run");
    let s2 = common::summary(&tmp.path().join("run2"));
    assert_eq!(s2["config_sha256"], summary["config_sha256"]);

    // A second run into the same directory is refused without --force (exit 2), allowed with it.
    marsnet_fails(
        &["-q", "target", "sweep", "--out", "run"],
        tmp.path(),
        2,
        &["--force"],
    );
    marsnet_ok(
        &["-q", "target", "sweep", "--out", "run", "--force"],
        tmp.path(),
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
    marsnet_ok(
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
    let cfg = std::fs::read_to_string(tmp.path().join("run/config.toml")).expect("config");
    let abs = sub.join("exp.csv");
    assert!(
        cfg.contains(&abs.display().to_string()),
        "resolved config must hold the absolute path:\n{cfg}"
    );
    // The resolved config runs from another directory.
    let other = tempfile::tempdir().expect("tempdir");
    let cfg_path = tmp.path().join("run/config.toml");
    marsnet_ok(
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
}

#[test]
fn cli_target_design_writes_table2_and_is_identical_for_1_and_2_threads() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let one = marsnet_ok(
        &["-q", "--threads", "1", "target", "design", "--out", "t1"],
        tmp.path(),
    );
    let two = marsnet_ok(
        &["-q", "--threads", "2", "target", "design", "--out", "t2"],
        tmp.path(),
    );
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
    let s = assert_run(
        &tmp.path().join("t1"),
        "target design",
        "cerberus-network",
        &[],
    );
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
    marsnet_fails(
        &[
            "target",
            "design",
            "--set",
            "design.jettison_speed_m_s=5",
            "--out",
            "x",
        ],
        tmp.path(),
        1,
        &["does not reach 5 m/s"],
    );
}

#[test]
fn cli_target_mc_four_shards_merged_equal_the_unsharded_run() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let base = ["-q", "target", "mc", "--trials", "20", "--seed", "7"];
    let whole = marsnet_with(&base, &["--out", "whole"], tmp.path());
    let merged = merge(true, &shards(&base, 4, tmp.path()), "merged", tmp.path());
    let (a, b) = (
        summary(&tmp.path().join("whole")),
        summary(&tmp.path().join("merged")),
    );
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
    assert_files(
        &tmp.path().join("whole"),
        &[
            "run.mcap",
            "plots/fig8_landing_sites.png",
            "plots/fig8_landing_sites.svg",
            "plots/hist_center_error.svg",
            "plots/hist_shape_error.png",
        ],
    );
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
    marsnet_fails(
        &["merge", "s1", "s2", "s3", "--out", "m2"],
        tmp.path(),
        2,
        &["shard 4/4 is missing"],
    );
    marsnet_ok(
        &[
            "-q", "target", "mc", "--trials", "20", "--seed", "8", "--shard", "4/4", "--out", "o4",
        ],
        tmp.path(),
    );
    let err = marsnet_fails(
        &["merge", "s1", "s2", "s3", "o4", "--out", "m3"],
        tmp.path(),
        2,
        &["different"],
    );
    assert!(err.contains("seeds") || err.contains("scenarios"), "{err}");
}

#[test]
fn cli_design_and_mc_inputs_are_validated_with_exit_2() {
    let tmp = tempfile::tempdir().expect("tempdir");
    common::write(tmp.path(), "nopairs.toml", "[design]\npairs = []\n");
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
        marsnet_fails(&args, tmp.path(), 2, &[needle]);
    }
    // Without density dispersions an exponential nominal atmosphere is fine.
    marsnet_ok(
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
}

/// Entry loads (issue 17 item 2): every probe flight of `target sweep` has its loads in
/// `landing_sites.csv` (columns appended) and beside its site in `summary.json`; `target mc`
/// reports their statistics; the nose radius is validated under its key.
#[test]
fn cli_target_loads_in_csv_summary_and_mc_statistics() {
    let tmp = tempfile::tempdir().expect("tempdir");
    marsnet_ok(&["-q", "target", "sweep", "--out", "s"], tmp.path());
    let csv = std::fs::read_to_string(tmp.path().join("s/landing_sites.csv")).expect("csv");
    let header = csv.lines().next().expect("header");
    assert!(
        header.starts_with(
            "vj_cm_s,separation_days,probe,lat_deg,lon_deg,impact_s,peak_deceleration_g,"
        ),
        "{header}"
    );
    let s = summary(&tmp.path().join("s"));
    let site = &s["results"]["nominal_site"];
    for k in [
        "peak_deceleration_g",
        "peak_deceleration_time_s",
        "peak_deceleration_altitude_km",
        "peak_dynamic_pressure_pa",
        "peak_heat_rate_w_cm2",
        "heat_load_j_cm2",
    ] {
        let v = site[k]
            .as_f64()
            .unwrap_or_else(|| panic!("nominal_site lacks {k}: {site}"));
        assert!(v > 0.0, "{k} = {v}");
    }
    // A 10 kg/m2 probe at 6 km/s, -12 deg: Allen-Eggers V^2 sin|g|/(2eH) ~ 12.6 g (H 11.1 km).
    let g = site["peak_deceleration_g"].as_f64().expect("g");
    assert!((9.0..16.0).contains(&g), "peak deceleration {g} g");
    let rows = s["results"]["rows"].as_array().expect("rows");
    assert_eq!(rows[0]["loads"].as_array().map(|l| l.len()), Some(4));

    marsnet_ok(
        &["-q", "target", "mc", "--trials", "8", "--out", "m"],
        tmp.path(),
    );
    let m = summary(&tmp.path().join("m"));
    let loads = &m["results"]["loads"];
    assert_eq!(loads["flights"].as_u64(), Some(48), "{loads}");
    for k in ["mean", "p99", "max"] {
        assert!(
            loads["peak_heat_rate_w_cm2"][k].as_f64().is_some(),
            "{loads}"
        );
    }
    for bad in ["0", "-1", "11", "nan"] {
        let set = format!("probe.nose_radius_m={bad}");
        marsnet_fails(
            &["target", "sweep", "--set", &set],
            tmp.path(),
            2,
            &["probe.nose_radius_m"],
        );
    }
}
