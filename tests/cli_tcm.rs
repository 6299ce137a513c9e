//! End-to-end `marsnet tcm design|mc` and `marsnet merge` of `tcm mc` shards: the built binary,
//! as a user runs it.

mod common;

use common::{assert_same_run, marsnet, marsnet_with, merge, summary, text};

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
    let s = summary(&dir);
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
    let whole = marsnet_with(&base, &["--threads", "2", "--out", "whole"], tmp.path());
    marsnet_with(&base, &["--threads", "1", "--out", "one"], tmp.path());
    for k in 1..=3 {
        let (shard, out) = (format!("{k}/3"), format!("s{k}"));
        marsnet_with(&base, &["--shard", &shard, "--out", &out], tmp.path());
    }
    let merged = merge(false, &["s1", "s2", "s3"], "merged", tmp.path());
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

/// 60 samples unsharded and as 3 shards merged: the same summary.json `results`, every CSV
/// byte for byte, every run.mcap message, the same figures and the same printed tables.
#[test]
fn cli_tcm_mc_60_samples_three_shards_merged_write_every_file_of_the_unsharded_run() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let base = ["-q", "tcm", "mc", "--samples", "60", "--seed", "5"];
    let whole = marsnet_with(&base, &["--out", "whole"], tmp.path());
    for k in 1..=3 {
        marsnet_with(
            &base,
            &["--shard", &format!("{k}/3"), "--out", &format!("s{k}")],
            tmp.path(),
        );
        let shard = tmp.path().join(format!("s{k}"));
        assert!(shard.join("shard.json").is_file() && shard.join("records.msgpack").is_file());
    }
    let merged = merge(true, &["s1", "s2", "s3"], "merged", tmp.path());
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
