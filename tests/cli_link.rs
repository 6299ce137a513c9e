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
    // Entry loads beside the events: the nominal flight and the no-chute reference.
    let loads = [
        "peak_deceleration_g",
        "peak_deceleration_time_s",
        "peak_deceleration_altitude_km",
        "peak_dynamic_pressure_pa",
        "peak_dynamic_pressure_time_s",
        "peak_heat_rate_w_cm2",
        "peak_heat_rate_time_s",
        "heat_load_j_cm2",
    ];
    assert_numbers(&r["loads"], "loads", &loads);
    assert_numbers(&r["no_chute_loads"], "no_chute_loads", &loads);
    let best = r["marco_best"].as_array().expect("marco_best");
    assert_eq!(best.len(), 2);
    let target = ["b_r_km", "b_t_km", "min_margin_db"];
    assert_numbers(&best[0], "marco_best", &target);
    assert_files(
        &dir,
        &[
            "events.csv",
            "links.csv",
            "loads.csv",
            "doppler.csv",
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
    for f in [
        "traces.csv",
        "metrics.csv",
        "cases.csv",
        "case_traces.f32",
        "doppler_traces.csv",
        "case_doppler.f32",
    ] {
        assert!(same.tables.iter().any(|x| x == f), "missing {f}");
    }
    let msgs = &same.messages;
    assert!(msgs.iter().any(|m| m.0 == "/link/case"));
    assert_eq!(msgs.iter().filter(|m| m.0 == "/link/case").count(), 30);
    for station in ["Green_Bank", "Effelsberg"] {
        let count = |t: &str| msgs.iter().filter(|m| m.0 == t).count();
        assert_eq!(count(&format!("/link/{station}/doppler_case")), 30);
        assert!(count(&format!("/link/{station}/doppler")) > 1000);
    }
    for fig in ["", "_vs_nominal", "_vs_no_chute"] {
        let png = format!("mc_doppler_greenbank{fig}.png");
        assert!(same.plots.contains(&png), "missing plot {png}");
    }
    // The Doppler summary (issue 17 contract) and the cases.csv columns appended after the
    // existing ones.
    let doppler = &w["results"]["doppler"];
    let stations = doppler["stations"].as_array().expect("doppler.stations");
    assert_eq!(stations.len(), 2);
    for s in stations {
        assert!(s["name"].is_string());
        for key in [
            "net_shift_entry_to_td_hz",
            "chute_jump_vs_no_chute_hz",
            "chute_jump_vs_nominal_hz",
        ] {
            assert_numbers(&s[key], key, &["min", "p50", "max"]);
        }
    }
    assert_eq!(doppler["cases_drawn"], 30, "cases_drawn 100 of 30 cases");
    let csv = std::fs::read_to_string(dir("whole").join("cases.csv")).expect("cases.csv");
    let header: Vec<&str> = csv.lines().next().expect("header").split(',').collect();
    assert_eq!(header[..3], ["case", "parachute_s", "heatshield_s"]);
    let doppler_at = header.len() - 16;
    assert_eq!(header[doppler_at - 1], "effelsberg_min_elevation_5min_deg");
    assert_eq!(header[doppler_at], "greenbank_doppler_at_entry_hz");
    assert_eq!(
        header[doppler_at + 7],
        "effelsberg_doppler_chute_jump_vs_nominal_hz"
    );
    assert_eq!(header[doppler_at + 8], "peak_deceleration_g");
    assert_eq!(header[header.len() - 1], "heat_load_j_cm2");
    // Entry-load statistics over the cases.
    let loads = &w["results"]["loads"];
    for key in [
        "peak_deceleration_g",
        "peak_deceleration_altitude_km",
        "peak_dynamic_pressure_pa",
        "peak_heat_rate_w_cm2",
        "heat_load_j_cm2",
    ] {
        assert_numbers(&loads[key], key, &["mean", "p99", "max"]);
    }
    assert_eq!(loads["flights"], 30, "one flight per case");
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
