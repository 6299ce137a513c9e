//! End-to-end `marsnet link design|mc` and `marsnet merge` of `link mc` shards: the built
//! binary, as a user runs it.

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

/// Every message of a run.mcap (read with CRC checks): topic, schema, log and publish time and
/// payload. Metadata records (argv differs between runs) are not messages.
fn messages(path: &Path) -> Vec<(String, String, u64, u64, Vec<u8>)> {
    let bytes = std::fs::read(path).expect("read run.mcap");
    mcap::MessageStream::new(&bytes)
        .expect("mcap")
        .map(|m| {
            let m = m.expect("message");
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

/// The files of an output folder (and of its plots/), sorted.
fn files(dir: &Path, sub: &str) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir.join(sub))
        .map(|rd| {
            rd.flatten()
                .filter(|e| e.path().is_file())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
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
fn cli_link_mc_three_shards_merged_equal_the_unsharded_run() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let base = ["-q", "link", "mc", "--cases", "30", "--seed", "5"];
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
    let dir = |d: &str| tmp.path().join(d);
    let read = |d: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(dir(d).join("summary.json")).expect("read"))
            .expect("json")
    };
    let (w, one, m) = (read("whole"), read("one"), read("merged"));
    assert_eq!(w["results"], one["results"], "1 vs 2 threads");
    assert_eq!(w["results"], m["results"], "merged shards vs unsharded");
    for k in ["command", "scenario", "config_sha256", "seed"] {
        assert_eq!(w[k], m[k], "summary.json {k}");
    }
    // Every table and the binary traces, byte for byte.
    let whole_files = files(&dir("whole"), "");
    for f in ["traces.csv", "metrics.csv", "cases.csv", "case_traces.f32"] {
        assert!(whole_files.iter().any(|x| x == f), "missing {f}");
    }
    assert_eq!(whole_files, files(&dir("merged"), ""), "file list");
    for f in whole_files
        .iter()
        .filter(|f| f.ends_with(".csv") || f.ends_with(".f32") || *f == "config.toml")
    {
        let b = |d: &str| std::fs::read(dir(d).join(f)).expect("read");
        assert_eq!(b("whole"), b("merged"), "{f}");
    }
    // Every run.mcap message (argv in the metadata record aside).
    let msgs = messages(&dir("whole").join("run.mcap"));
    assert!(msgs.iter().any(|m| m.0 == "/link/case"));
    assert_eq!(msgs.iter().filter(|m| m.0 == "/link/case").count(), 30);
    assert_eq!(
        msgs,
        messages(&dir("merged").join("run.mcap")),
        "run.mcap messages"
    );
    // The same figures.
    let plots = files(&dir("whole"), "plots");
    assert!(!plots.is_empty());
    assert_eq!(plots, files(&dir("merged"), "plots"), "plots");
    assert_eq!(text(&whole.stdout), text(&merged.stdout), "report");
    // The shard folders hold the engine's manifest and records.
    for k in 1..=3 {
        for f in ["shard.json", "records.msgpack"] {
            assert!(dir(&format!("s{k}")).join(f).is_file(), "s{k}/{f}");
        }
    }
    let r = &w["results"];
    assert_eq!(r["metrics"].as_array().expect("metrics").len(), 5 * 7);
    assert_eq!(r["cases"], 30);
    let below = r["below_threshold"].as_array().expect("below_threshold");
    assert_eq!(below.len(), 5);
    for b in below {
        let s = b["worst_below_threshold_s"].as_f64().expect("seconds");
        assert!(
            text(&whole.stdout).contains(&format!("{} {s} s", b["asset"].as_str().expect("asset"))),
            "report prints {b}"
        );
    }
    println!("{}", text(&whole.stdout));
}
