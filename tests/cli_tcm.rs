//! End-to-end `marsnet tcm design|mc` and `marsnet merge` of `tcm mc` shards: the built binary,
//! as a user runs it.

use std::collections::BTreeMap;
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

/// Every message of a run.mcap (CRC-checked): channel topic, schema name, log and publish
/// times, payload. The metadata record (argv differs between runs) is not a message.
type Message = (String, String, u64, u64, Vec<u8>);

fn mcap_messages(path: &Path) -> Vec<Message> {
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
                    .map(|s| s.name.clone())
                    .unwrap_or_default(),
                m.log_time,
                m.publish_time,
                m.data.to_vec(),
            )
        })
        .collect()
}

/// The CSV files of an output folder by name, with their bytes.
fn csvs(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .expect("read dir")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".csv"))
        .map(|n| {
            let bytes = std::fs::read(dir.join(&n)).expect("read csv");
            (n, bytes)
        })
        .collect()
}

fn plot_files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir.join("plots"))
        .expect("plots")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// 60 samples unsharded and as 3 shards merged: the same summary.json `results`, every CSV
/// byte for byte, every run.mcap message, the same figures and the same printed tables.
#[test]
fn cli_tcm_mc_60_samples_three_shards_merged_write_every_file_of_the_unsharded_run() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let base = ["tcm", "mc", "--samples", "60", "--seed", "5"];
    let run = |extra: &[&str]| {
        let mut args: Vec<&str> = vec!["-q"];
        args.extend(base);
        args.extend(extra);
        let out = marsnet(&args, tmp.path());
        assert!(out.status.success(), "{}", text(&out.stderr));
        out
    };
    let whole = run(&["--out", "whole"]);
    for k in 1..=3 {
        run(&["--shard", &format!("{k}/3"), "--out", &format!("s{k}")]);
        let shard = tmp.path().join(format!("s{k}"));
        assert!(shard.join("shard.json").is_file() && shard.join("records.msgpack").is_file());
    }
    let merged = marsnet(
        &["-q", "merge", "s1", "s2", "s3", "--out", "merged"],
        tmp.path(),
    );
    assert!(merged.status.success(), "{}", text(&merged.stderr));
    assert_eq!(text(&whole.stdout), text(&merged.stdout), "printed tables");
    let (w, m) = (tmp.path().join("whole"), tmp.path().join("merged"));
    let summary = |d: &Path| -> serde_json::Value {
        serde_json::from_slice(&std::fs::read(d.join("summary.json")).expect("summary"))
            .expect("json")
    };
    let (sw, sm) = (summary(&w), summary(&m));
    assert_eq!(sw["results"], sm["results"], "summary.json results");
    for key in ["command", "scenario", "config_sha256", "seed"] {
        assert_eq!(sw[key], sm[key], "summary.json {key}");
    }
    assert_eq!(sw["results"]["samples"], 60);
    assert_eq!(
        std::fs::read(w.join("config.toml")).expect("config"),
        std::fs::read(m.join("config.toml")).expect("config")
    );
    let (cw, cm) = (csvs(&w), csvs(&m));
    assert_eq!(
        cw.keys().collect::<Vec<_>>(),
        cm.keys().collect::<Vec<_>>(),
        "CSV files"
    );
    assert!(cw.contains_key("samples.csv"));
    for (name, bytes) in &cw {
        assert!(cm[name] == *bytes, "{name} differs");
    }
    let (mw, mm) = (
        mcap_messages(&w.join("run.mcap")),
        mcap_messages(&m.join("run.mcap")),
    );
    // Per sample /tcm/sample and one /tcm/bplane/<tcm> per TCM; then the report on /log.
    assert!(mw.len() > 60 * 7, "{} messages", mw.len());
    assert_eq!(mw.len(), mm.len(), "run.mcap message count");
    for (i, (a, b)) in mw.iter().zip(&mm).enumerate() {
        assert!(a == b, "run.mcap message {i} ({} at {}) differs", a.0, a.2);
    }
    let plots = plot_files(&w);
    assert!(plots.iter().any(|p| p == "dv_total.svg"), "{plots:?}");
    assert_eq!(plots, plot_files(&m), "plots");
}
