//! End-to-end `marsnet tcm design|mc` and `marsnet merge` of `tcm mc` shards: the built binary,
//! as a user runs it.

mod common;

use common::{
    assert_files, assert_numbers, assert_run, assert_same_run, marsnet_fails, marsnet_ok,
    marsnet_with, merge, shards, summary, text,
};

#[test]
fn cli_tcm_design_writes_the_summary_contract_and_names_bad_schedule_keys() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = marsnet_ok(&["tcm", "design", "--out", "open"], tmp.path());
    let stdout = text(&out.stdout);
    println!("{stdout}");
    assert!(stdout.contains("TCM-6") && stdout.contains("impact probability"));
    let dir = tmp.path().join("open");
    let files = [
        "run.mcap",
        "tcms.csv",
        "trajectory.csv",
        "plots/bplane.svg",
        "plots/bplane.png",
    ];
    let s = assert_run(&dir, "tcm design", "phoenix-open", &files);
    let r = &s["results"];
    let numbers = [
        "c3_km2_s2",
        "dla_deg",
        "rla_deg",
        "vinf_arrival_km_s",
        "entry_fpa_deg",
        "fom_m_s",
    ];
    assert_numbers(r, "results", &numbers);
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
    common::write(
        tmp.path(),
        "tcm.toml",
        "[[tcm]]\nname = \"TCM-1\"\ntime = \"L+10d\"\n\n[[tcm]]\nname = \"TCM-2\"\ntime = \"X+3d\"\n",
    );
    marsnet_fails(
        &["tcm", "design", "--config", "tcm.toml", "--out", "bad"],
        tmp.path(),
        2,
        &["tcm.toml", "line 7", "tcm[1].time", "L+10d"],
    );
}

#[test]
fn cli_tcm_mc_three_shards_merged_equal_the_unsharded_run_for_1_and_2_threads() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let base = ["tcm", "mc", "--samples", "600", "--seed", "11"];
    let whole = marsnet_with(&base, &["--threads", "2", "--out", "whole"], tmp.path());
    marsnet_with(&base, &["--threads", "1", "--out", "one"], tmp.path());
    let merged = merge(false, &shards(&base, 3, tmp.path()), "merged", tmp.path());
    let read = |d: &str| summary(&tmp.path().join(d));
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
    let dv = ["deterministic", "mean", "sigma", "p99"];
    assert_numbers(&tcms[0]["dv_m_s"], "dv_m_s", &dv);
    let delivery = [
        "sigma_b_r_km",
        "sigma_b_t_km",
        "rho",
        "sigma_ltof_s",
        "smaa_km",
        "smia_km",
        "theta_deg",
        "sigma_fpa_deg",
    ];
    assert_numbers(&tcms[5]["delivery"], "delivery", &delivery);
    let impact = ["impact_probability", "q_next", "nnip"];
    assert_numbers(&tcms[2], "tcms[2]", &impact);
    let total = ["mean", "sigma", "p90", "p95", "p99"];
    assert_numbers(&r["total_dv_m_s"], "total_dv_m_s", &total);
    assert!(r["nnip_total"].is_f64());
    println!("{}", text(&whole.stdout));
}

/// 60 samples unsharded and as 3 shards merged: the same summary.json `results`, every CSV
/// byte for byte, every run.mcap message, the same figures and the same printed tables.
#[test]
fn cli_tcm_mc_60_samples_three_shards_merged_write_every_file_of_the_unsharded_run() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let base = ["-q", "tcm", "mc", "--samples", "60", "--seed", "5"];
    let whole = marsnet_with(&base, &["--out", "whole"], tmp.path());
    let dirs = shards(&base, 3, tmp.path());
    for dir in &dirs {
        assert_files(&tmp.path().join(dir), &["shard.json", "records.msgpack"]);
    }
    let merged = merge(true, &dirs, "merged", tmp.path());
    assert_eq!(text(&whole.stdout), text(&merged.stdout), "printed tables");
    let same = assert_same_run(&tmp.path().join("whole"), &tmp.path().join("merged"));
    assert_eq!(same.summary["results"]["samples"], 60);
    assert!(same.tables.iter().any(|f| f == "samples.csv"));
    // Per sample /tcm/sample and one /tcm/bplane/<tcm> per TCM; then the report on /log.
    assert!(
        same.messages.len() > 60 * 7,
        "{} messages",
        same.messages.len()
    );
    assert!(
        same.plots.iter().any(|p| p == "dv_total.svg"),
        "{:?}",
        same.plots
    );
}

/// Truth: Raofi 2007, Table 7 and its text: the TCM-1 retargeting within the region is
/// "estimated to be 0.0 m/s" (negligible within ±10° longitude, ±3.5° latitude) and "the
/// mission-total ΔV cost for this delay [TCM-6 at E−6 h] across the launch period is
/// estimated to be approximately 0.5 m/s". Checked on the shipped study file (Open, Day 16,
/// Close): every retargeting line within 0.5 m/s of 0, every delay line within 0.3 m/s of
/// 0.5; the budget's CBE is `tcm mc`'s ΔV99 of the same trajectory exactly, its delay line the
/// TCM-6X study's ΔV99 minus it; the requirement is the largest total. A trajectory that is
/// neither embedded nor a file is refused (exit 2) naming it.
#[test]
fn cli_tcm_budget_reproduces_the_table7_line_items_of_the_paper() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let study = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/configs/studies/phoenix-budget.toml"
    );
    let out = marsnet_ok(
        &["tcm", "budget", "--config", study, "--out", "b"],
        tmp.path(),
    );
    println!("{}", text(&out.stdout));
    let s = assert_run(
        &tmp.path().join("b"),
        "tcm budget",
        study,
        &[
            "budget.csv",
            "run.mcap",
            "plots/budget.svg",
            "plots/budget.png",
        ],
    );
    let r = &s["results"];
    let cols = r["trajectories"].as_array().expect("columns");
    assert_eq!(cols.len(), 3);
    let mut worst = 0.0_f64;
    for c in cols {
        let name = c["trajectory"].as_str().expect("name");
        let retarget = c["retarget"]["difference_m_s"].as_f64().expect("retarget");
        let delay = c["delayed"]["difference_m_s"].as_f64().expect("delay");
        println!(
            "{name}: retargeting within the region {retarget:+.3} m/s, TCM-6 at E-6h {delay:+.3} m/s (paper: 0.0, ~0.5)"
        );
        assert!(retarget.abs() <= 0.5, "{name}: {retarget}");
        assert!((delay - 0.5).abs() <= 0.3, "{name}: {delay}");
        worst = worst.max(c["total_dv99_m_s"].as_f64().expect("total"));
    }
    assert_eq!(r["requirement_dv99_m_s"].as_f64(), Some(worst));
    // The CBE and the delay line against the plain runs.
    let open = &cols[0];
    marsnet_ok(&["tcm", "mc", "--out", "mc"], tmp.path());
    let tcm6x = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/configs/studies/phoenix-open-tcm6x.toml"
    );
    marsnet_ok(
        &["tcm", "mc", "--config", tcm6x, "--out", "mc6x"],
        tmp.path(),
    );
    let p99 = |d: &str| summary(&tmp.path().join(d))["results"]["total_dv_m_s"]["p99"].as_f64();
    assert_eq!(open["cbe_dv99_m_s"].as_f64(), p99("mc"));
    assert_eq!(
        open["delayed"]["variant_dv99_m_s"].as_f64(),
        p99("mc6x"),
        "the budget's TCM-6 at E-6h run is the TCM-6X study's"
    );
    marsnet_fails(
        &[
            "tcm",
            "budget",
            "--set",
            "budget.trajectories=[\"nowhere.toml\"]",
            "--out",
            "x",
        ],
        tmp.path(),
        2,
        &["trajectory `", "nowhere.toml"],
    );
    assert!(!tmp.path().join("x").exists());
}
