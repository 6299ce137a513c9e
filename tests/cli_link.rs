//! End-to-end `marsnet link design|mc` and `marsnet merge` of `link mc` shards: the built
//! binary, as a user runs it.

mod common;

use common::{
    assert_files, assert_numbers, assert_run, assert_same_run, marsnet_fails, marsnet_ok,
    marsnet_with, merge, shards, summary, text,
};

#[test]
fn cli_link_design_writes_the_summary_contract() {
    let tmp = tempfile::tempdir().expect("tempdir");
    marsnet_ok(&["-q", "link", "design", "--out", "ld"], tmp.path());
    let dir = tmp.path().join("ld");
    let s = assert_run(&dir, "link design", "insight-2018", &[]);
    let r = &s["results"];
    let events = [
        "entry",
        "parachute",
        "heatshield",
        "lander_separation",
        "touchdown",
    ];
    assert_numbers(&r["events_s"], "events_s", &events);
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
            let geometry = ["range_km", "antenna_angle_deg", "elevation_deg"];
            assert_numbers(&a["events"][e], &format!("{} {e}", a["name"]), &geometry);
            assert!(a["events"][e].get("rx_dbm").is_some());
            assert!(a["events"][e].get("margin_db").is_some());
        }
    }
    let dte = r["dte"].as_array().expect("dte");
    assert_eq!(dte.len(), 35);
    // A DTE row: the launch date and entry epoch as text, the angles as numbers, and the
    // minutes to Earth set a number, or null when the Earth does not set.
    let row = &dte[0];
    assert!(
        row["launch_date"].is_string() && row["entry_epoch_utc"].is_string(),
        "{row}"
    );
    let angles = [
        "antenna_angle_at_entry_deg",
        "earth_elevation_landing_deg",
        "earth_elevation_landing_plus_60s_deg",
    ];
    assert_numbers(row, "dte", &angles);
    let set = row.get("minutes_to_earth_set");
    assert!(set.is_some_and(|m| m.is_null() || m.is_f64()), "{row}");
    assert!(r["sub_mars_point"][0]["lat_deg"].is_f64());
    let window = ["min_deg", "max_deg", "width_deg"];
    assert_numbers(&r["mro_window"], "mro_window", &window);
    let best = r["marco_best"].as_array().expect("marco_best");
    assert_eq!(best.len(), 2);
    let target = ["b_r_km", "b_t_km", "min_margin_db"];
    assert_numbers(&best[0], "marco_best", &target);
    assert_files(
        &dir,
        &[
            "events.csv",
            "links.csv",
            "dte.csv",
            "sub_mars_point.csv",
            "phasing_map.csv",
            "marco_map.csv",
            "run.mcap",
        ],
    );
    // A bad key names the file, line and key.
    common::write(
        tmp.path(),
        "bad.toml",
        "[timeline]\nstep_s = 1.0\n\n[[orbiter]]\nname = \"MRO\"\nltan_h = 30.0\n",
    );
    marsnet_fails(
        &[
            "-q", "link", "design", "--config", "bad.toml", "--out", "bad",
        ],
        tmp.path(),
        2,
        &["bad.toml", "line 6", "orbiter[0].ltan_h"],
    );
}

#[test]
fn cli_link_mc_three_shards_merged_equal_the_unsharded_run() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let base = ["-q", "link", "mc", "--cases", "30", "--seed", "5"];
    let whole = marsnet_with(&base, &["--threads", "2", "--out", "whole"], tmp.path());
    marsnet_with(&base, &["--threads", "1", "--out", "one"], tmp.path());
    let dirs = shards(&base, 3, tmp.path());
    let merged = merge(true, &dirs, "merged", tmp.path());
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
    for d in &dirs {
        assert_files(&dir(d), &["shard.json", "records.msgpack"]);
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
