//! `marsnet trade`: the generic path on every kind of analysis (a Monte Carlo of the probes, a
//! link design, the TCM Monte Carlo), points equal to the same runs made one by one, the same
//! trade for any thread count and sharding, study files, and errors that name the key.

mod common;

use std::path::Path;

use common::{assert_same_run, marsnet_fails, marsnet_ok, merge, shards, summary};

/// The metric at `path` (dots only) of the run folder `dir`.
fn metric(dir: &Path, path: &str) -> f64 {
    let mut v = &summary(dir)["results"];
    for k in path.split('.') {
        v = &v[k];
    }
    v.as_f64()
        .unwrap_or_else(|| panic!("{path} in {}", dir.display()))
}

/// Run the trade `args`, then each point alone with `single` + `--set KEY=VALUE`, and assert
/// every metric of every point equals the single run's.
fn points_equal_single_runs(
    args: &[&str],
    single: &[&str],
    key: &str,
    values: &[&str],
    metrics: &[&str],
) {
    let tmp = tempfile::tempdir().expect("tempdir");
    marsnet_ok(&[args, &["--out", "trade"]].concat(), tmp.path());
    let s = summary(&tmp.path().join("trade"));
    let points = s["results"]["points"].as_array().expect("points");
    assert_eq!(points.len(), values.len());
    for (i, v) in values.iter().enumerate() {
        let out = format!("p{i}");
        let set = format!("{key}={v}");
        marsnet_ok(
            &[single, &["--set", &set, "--out", &out]].concat(),
            tmp.path(),
        );
        for m in metrics {
            let got = points[i]["metrics"][*m].as_f64().expect("metric");
            let want = metric(&tmp.path().join(&out), m);
            println!("point {i} ({set}) {m}: single run {want}, trade {got}");
            assert_eq!(got, want, "point {i} {m}");
        }
    }
    let csv = std::fs::read_to_string(tmp.path().join("trade/trade.csv")).expect("trade.csv");
    assert_eq!(csv.lines().count(), values.len() + 1);
    assert!(tmp.path().join("trade/run.mcap").is_file());
    let plots = common::files(&tmp.path().join("trade/plots"), "png");
    assert_eq!(plots.len(), metrics.len(), "{plots:?}");
}

#[test]
fn trade_target_mc_points_equal_single_runs() {
    points_equal_single_runs(
        &[
            "-q",
            "trade",
            "target",
            "mc",
            "--trials",
            "12",
            "--seed",
            "5",
            "--vary",
            "mc.vj_uniform_fraction=[0.0, 0.5]",
            "--metric",
            "center_error_km.p99",
            "--metric",
            "shape_error_km.mean",
        ],
        &["-q", "target", "mc", "--trials", "12", "--seed", "5"],
        "mc.vj_uniform_fraction",
        &["0.0", "0.5"],
        &["center_error_km.p99", "shape_error_km.mean"],
    );
}

#[test]
fn trade_link_design_varies_an_mro_element() {
    points_equal_single_runs(
        &[
            "-q",
            "trade",
            "link",
            "design",
            "--vary",
            "orbiter[MRO].mean_anomaly_at_entry_deg=60..80:3",
            "--metric",
            "mro_window.margin_deg",
        ],
        &["-q", "link", "design"],
        "orbiter[MRO].mean_anomaly_at_entry_deg",
        &["60.0", "70.0", "80.0"],
        &["mro_window.margin_deg"],
    );
    // The metric by name inside an array, against each single run's `assets` entry.
    let tmp = tempfile::tempdir().expect("tempdir");
    marsnet_ok(
        &[
            "-q",
            "trade",
            "link",
            "design",
            "--vary",
            "orbiter[MRO].mean_anomaly_at_entry_deg=[65.0, 75.0]",
            "--metric",
            "assets[MRO].relay_window_s_above_threshold",
            "--out",
            "t",
        ],
        tmp.path(),
    );
    let points = summary(&tmp.path().join("t"))["results"]["points"].clone();
    for (i, m) in ["65.0", "75.0"].iter().enumerate() {
        let out = format!("single{i}");
        marsnet_ok(
            &[
                "-q",
                "link",
                "design",
                "--set",
                &format!("orbiter[MRO].mean_anomaly_at_entry_deg={m}"),
                "--out",
                &out,
            ],
            tmp.path(),
        );
        let assets = summary(&tmp.path().join(&out))["results"]["assets"].clone();
        let mro = assets
            .as_array()
            .expect("assets")
            .iter()
            .find(|a| a["name"] == "MRO")
            .expect("MRO")
            .clone();
        let want = mro["relay_window_s_above_threshold"]
            .as_f64()
            .expect("window");
        let got = points[i]["metrics"]["assets[MRO].relay_window_s_above_threshold"]
            .as_f64()
            .expect("metric");
        println!("M = {m} deg: MRO window above threshold, single {want} s, trade {got} s");
        assert_eq!(got, want);
    }
}

#[test]
fn trade_tcm_mc_is_the_same_for_any_threads_and_sharding() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let base = [
        "-q",
        "trade",
        "tcm",
        "mc",
        "--trials",
        "200",
        "--vary",
        "tcm[TCM-1].time=[\"L+5d\", \"L+10d\", \"L+30d\"]",
        "--metric",
        "total_dv_m_s.p99",
        "--metric",
        "nnip_total",
    ];
    marsnet_ok(
        &[&base[..], &["--out", "whole", "--threads", "2"]].concat(),
        tmp.path(),
    );
    marsnet_ok(
        &[&base[..], &["--out", "one", "--threads", "1"]].concat(),
        tmp.path(),
    );
    assert_same_run(&tmp.path().join("whole"), &tmp.path().join("one"));
    let dirs = shards(&base, 2, tmp.path());
    merge(true, &dirs, "merged", tmp.path());
    let c = assert_same_run(&tmp.path().join("whole"), &tmp.path().join("merged"));
    assert_eq!(
        c.messages.iter().filter(|m| m.0 == "/trade/point").count(),
        3
    );
    // A later TCM-1 costs more ΔV (Raofi Fig. 8's trend).
    let p99: Vec<f64> = c.summary["results"]["points"]
        .as_array()
        .expect("points")
        .iter()
        .map(|p| p["metrics"]["total_dv_m_s.p99"].as_f64().expect("p99"))
        .collect();
    println!("ΔV99 at TCM-1 = L+5, L+10, L+30 d: {p99:?}");
    assert!(p99[0] < p99[2], "{p99:?}");
}

#[test]
fn trade_study_file_and_its_errors() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let study = tmp.path().join("study.toml");
    std::fs::write(
        &study,
        "[trade]\ncommand = \"tcm mc\"\ntrials = 100\nmetrics = [\"total_dv_m_s.p95\"]\n\n[[trade.vary]]\nkey = \"tcm[TCM-2].time\"\nvalues = [\"L+50d\", \"L+70d\"]\n",
    )
    .expect("write");
    let out = marsnet_ok(
        &[
            "trade",
            "--config",
            "study.toml",
            "--set",
            "trade.trials=60",
            "--out",
            "f",
        ],
        tmp.path(),
    );
    assert!(common::text(&out.stdout).contains("L+70d"));
    let s = summary(&tmp.path().join("f"));
    assert_eq!(s["command"], "trade");
    assert!(
        common::text(&std::fs::read(tmp.path().join("f/config.toml")).expect("config"))
            .contains("trials = 60")
    );
    // --trials and --seed set the points' trial count and seed in the study file.
    marsnet_ok(
        &[
            "-q",
            "trade",
            "--config",
            "study.toml",
            "--trials",
            "40",
            "--seed",
            "3",
            "--out",
            "g",
        ],
        tmp.path(),
    );
    let config = common::text(&std::fs::read(tmp.path().join("g/config.toml")).expect("config"));
    assert!(
        config.contains("trials = 40") && config.contains("seed = 3"),
        "{config}"
    );
    assert_eq!(summary(&tmp.path().join("g"))["seed"], 3);
    // A metric that is not in the results: exit 2, naming the path and the keys there.
    marsnet_fails(
        &[
            "trade",
            "tcm",
            "mc",
            "--trials",
            "20",
            "--vary",
            "mc.seed=[1, 2]",
            "--metric",
            "total_dv_m_s.p42",
            "--out",
            "x",
        ],
        tmp.path(),
        2,
        &["total_dv_m_s.p42", "its keys", "p99"],
    );
    // An array element that is not there, named with the names that are.
    marsnet_fails(
        &[
            "trade",
            "tcm",
            "mc",
            "--trials",
            "20",
            "--vary",
            "tcm[TCM-9].time=[\"L+5d\"]",
            "--metric",
            "nnip_total",
            "--out",
            "x",
        ],
        tmp.path(),
        2,
        &["tcm[TCM-9]", "TCM-1, TCM-2"],
    );
    // A study-file key out of bounds names the file, the key and the line.
    std::fs::write(
        tmp.path().join("bad.toml"),
        "[trade]\ncommand = \"tcm mc\"\nmetrics = []\n\n[[trade.vary]]\nkey = \"mc.seed\"\nvalues = [1]\n",
    )
    .expect("write");
    marsnet_fails(
        &["trade", "--config", "bad.toml", "--out", "x"],
        tmp.path(),
        2,
        &["bad.toml", "trade.metrics", "line 3"],
    );
    marsnet_fails(
        &[
            "trade",
            "--config",
            "study.toml",
            "--vary",
            "mc.seed=[1]",
            "--out",
            "x",
        ],
        tmp.path(),
        2,
        &["not both"],
    );
    marsnet_fails(
        &[
            "trade",
            "tcm",
            "mc",
            "--vary",
            "mc.seed=1..2",
            "--metric",
            "nnip_total",
        ],
        tmp.path(),
        2,
        &["FROM..TO:COUNT"],
    );
    marsnet_fails(
        &[
            "trade",
            "trade",
            "--vary",
            "mc.seed=[1]",
            "--metric",
            "x",
            "--out",
            "x",
        ],
        tmp.path(),
        2,
        &["not an analysis command", "tcm mc"],
    );
}

#[test]
fn trade_study_phoenix_open_tcm1_delay_reproduces_the_fig8_trend() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let study = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/configs/studies/phoenix-open-tcm1-delay.toml"
    );
    marsnet_ok(
        &["-q", "trade", "--config", study, "--out", "d"],
        tmp.path(),
    );
    let points = summary(&tmp.path().join("d"))["results"]["points"].clone();
    let get = |i: usize, m: &str| points[i]["metrics"][m].as_f64().expect(m);
    let p99: Vec<f64> = (0..6).map(|i| get(i, "total_dv_m_s.p99")).collect();
    let within: Vec<f64> = (0..6)
        .map(|i| get(i, "total_dv_m_s.within_allocation"))
        .collect();
    println!("TCM-1 at L+5..30 d: dV99 {p99:?} m/s, P(total <= 56 m/s) {within:?}");
    // Raofi Fig. 8 / Table 8: a later TCM-1 costs more, and 56 m/s suffices less often.
    assert!(p99.windows(2).all(|w| w[0] < w[1]), "{p99:?}");
    assert!(within[0] > within[5], "{within:?}");
}

/// Every shipped study file (`configs/studies/*.toml`) runs as its header says — a `[trade]`
/// table with `marsnet trade --config`, a `[budget]` with `tcm budget --config`, a scenario with
/// `tcm mc --config` — and a trade draws a figure per metric. The Figs. 10–11
/// longitude studies also keep the paper's Open statement that retargeting west grows faster
/// than east (Raofi, "ΔV Cost to Retarget Landing Site After Launch").
#[test]
fn every_shipped_study_file_runs_with_its_figures() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/studies");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("configs/studies")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 9, "{files:?}");
    for f in &files {
        let text = std::fs::read_to_string(f).expect("study file");
        let stem = f.file_stem().expect("stem").to_string_lossy().to_string();
        let path = f.to_string_lossy().to_string();
        let args: Vec<&str> = if text.contains("\n[trade]") {
            vec!["-q", "trade", "--config", &path, "--out", &stem]
        } else if text.contains("\n[budget]") {
            vec!["-q", "tcm", "budget", "--config", &path, "--out", &stem]
        } else {
            vec!["-q", "tcm", "mc", "--config", &path, "--out", &stem]
        };
        marsnet_ok(&args, tmp.path());
        let out = tmp.path().join(&stem);
        if text.contains("\n[trade]") {
            let r = &summary(&out)["results"];
            let metrics = r["metrics"].as_array().expect("metrics").len();
            let pngs = std::fs::read_dir(out.join("plots"))
                .expect("plots")
                .filter(|e| {
                    let n = e.as_ref().expect("entry").file_name();
                    let n = n.to_string_lossy();
                    n.starts_with("trade_") && n.ends_with(".png")
                })
                .count();
            assert_eq!(pngs, metrics, "{stem}: one figure per metric");
        }
        if stem.ends_with("open-retarget-longitude") {
            let points = &summary(&out)["results"]["points"];
            let p99 = |i: usize| {
                points[i]["metrics"]["total_dv_m_s.p99"]
                    .as_f64()
                    .expect("p99")
            };
            let (west, centre, east) = (p99(0), p99(6), p99(12));
            println!(
                "Open, retarget at TCM-1: -93 deg {west:.2}, 0 {centre:.2}, +93 deg {east:.2} m/s"
            );
            assert!(west > east && east > centre, "{west} {centre} {east}");
        }
    }
}
