//! End-to-end `marsnet link design|mc` and `marsnet merge` of `link mc` shards: the built
//! binary, as a user runs it.

mod common;

use common::{assert_same_run, marsnet, marsnet_ok, marsnet_with, merge, summary, text};

#[test]
fn cli_link_design_writes_the_summary_contract() {
    let tmp = tempfile::tempdir().expect("tempdir");
    marsnet_ok(&["-q", "link", "design", "--out", "ld"], tmp.path());
    let s = summary(&tmp.path().join("ld"));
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
    let whole = marsnet_with(&base, &["--threads", "2", "--out", "whole"], tmp.path());
    marsnet_with(&base, &["--threads", "1", "--out", "one"], tmp.path());
    for k in 1..=3 {
        let (shard, out) = (format!("{k}/3"), format!("s{k}"));
        marsnet_with(&base, &["--shard", &shard, "--out", &out], tmp.path());
    }
    let merged = merge(true, &["s1", "s2", "s3"], "merged", tmp.path());
    let dir = |d: &str| tmp.path().join(d);
    let (w, one) = (summary(&dir("whole")), summary(&dir("one")));
    assert_eq!(w["results"], one["results"], "1 vs 2 threads");
    // Every table, the binary traces, every run.mcap message and the figures.
    let same = assert_same_run(&dir("whole"), &dir("merged"));
    assert_eq!(
        common::files(&dir("whole"), ""),
        common::files(&dir("merged"), ""),
        "file list"
    );
    for f in ["traces.csv", "metrics.csv", "cases.csv", "case_traces.f32"] {
        assert!(same.tables.iter().any(|x| x == f), "missing {f}");
    }
    let msgs = &same.messages;
    assert!(msgs.iter().any(|m| m.0 == "/link/case"));
    assert_eq!(msgs.iter().filter(|m| m.0 == "/link/case").count(), 30);
    assert!(!same.plots.is_empty());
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
