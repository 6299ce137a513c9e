//! `link design` on the embedded InSight scenario: the qualitative findings of Wallace et al.
//! with the stand-ins (30-link.md "Acceptance"), consistency checks against independent
//! formulas, and determinism across thread counts.
#![allow(clippy::unwrap_used, missing_docs)]

mod common;

use marsnet_link::design::{EVENT_KEYS, LinkDesign, run};
use marsnet_link::relay::AssetGeometry;
use marsnet_link::scenario::LinkScenario;
use marsnet_validation::{Check, Tolerance, verify};

fn design() -> LinkDesign {
    run(&LinkScenario::default()).unwrap()
}

fn asset<'a>(d: &'a LinkDesign, name: &str) -> &'a marsnet_link::design::AssetResult {
    d.assets.iter().find(|a| a.asset.name == name).unwrap()
}

/// Qualitative reproduction (stand-ins): MRO above its threshold over the 8 kb/s window except
/// at the start (coming out of the field of view) and in the plasma window; Effelsberg below
/// its threshold at every event; Green Bank above at entry and after landing; the MarCOs above
/// at every event; an MRO phasing window exists and its width is of the paper's order
/// (13–14 deg in the paper, different MRO elements here); the DTE table's late launches come
/// close to the 10 deg mask (the paper waived it for May 23 – June 4).
#[test]
fn qualitative_findings() {
    let d = design();
    let sc = LinkScenario::default();
    let plasma = sc.transmitter.plasma;
    let mro = asset(&d, "MRO");
    let below: Vec<f64> = mro
        .series
        .iter()
        .filter(|s| s.t_s >= sc.timeline.relay_start_s)
        .filter(|s| !(plasma.start_s..=plasma.end_s).contains(&s.t_s))
        .filter(|s| s.margin_db().is_none_or(|m| m < 0.0))
        .map(|s| s.t_s)
        .collect();
    println!("MRO below threshold outside plasma at t = {below:?}");
    assert!(below.iter().all(|&t| t < -100.0), "MRO below at {below:?}");
    for (k, s) in EVENT_KEYS.iter().zip(&asset(&d, "Effelsberg").at_events) {
        println!("Effelsberg {k}: margin {:?}", s.margin_db());
        assert!(s.margin_db().unwrap() < 0.0);
    }
    let gb = asset(&d, "Green Bank");
    for i in [0, 3, 4] {
        println!(
            "Green Bank {}: margin {:?}",
            EVENT_KEYS[i],
            gb.at_events[i].margin_db()
        );
        assert!(gb.at_events[i].margin_db().unwrap() > 0.0);
    }
    for m in ["MarCO-A", "MarCO-B"] {
        for (k, s) in EVENT_KEYS.iter().zip(&asset(&d, m).at_events) {
            assert!(s.margin_db().unwrap() > 0.0, "{m} {k}: {:?}", s.margin_db());
        }
    }
    let w = d.phasing.window.unwrap();
    println!(
        "MRO window {:.2}..{:.2} deg ({:.2} wide)",
        w.min_deg, w.max_deg, w.width_deg
    );
    assert!(w.width_deg > 5.0 && w.width_deg < 20.0);
    let late = d
        .dte
        .iter()
        .map(|r| r.earth_elevation_landing_deg)
        .fold(f64::INFINITY, f64::min);
    println!("lowest Earth elevation at landing over the launch period: {late:.2} deg");
    assert!(late > 5.0 && late < 12.0);
}

/// The targeting margin is the ±30 s timing commitment as mean anomaly: 360° · 30 s / P with
/// P = 2π √(a³/μ) (truth: Kepler's third law; J2 changes the mean motion by ~0.1 %). The
/// paper: "the 30 seconds was equivalent to 1.6 deg".
#[test]
fn timing_margin_is_thirty_seconds_of_mean_anomaly() {
    let d = design();
    let AssetGeometry::Orbiter(o) = &asset(&d, "MRO").asset.geometry else {
        panic!("MRO is an orbiter")
    };
    let a = o.elements().a_m;
    let p = std::f64::consts::TAU * (a.powi(3) / 42_828.37e9).sqrt();
    let expected = 360.0 * 30.0 / p;
    let got = d.phasing.window.unwrap().margin_deg;
    println!("margin: expected {expected:.4} deg (Kepler), got {got:.4} deg");
    verify(&[Check {
        test: "timing_margin_is_thirty_seconds_of_mean_anomaly",
        case: "MRO: ±30 s timing margin as mean anomaly (paper: 1.6°)".into(),
        truth: "Kepler's third law, 360° · 30 s / P",
        unit: "deg",
        expected,
        got,
        tolerance: Tolerance::Rel(3e-3),
        decimals: 4,
    }]);
}

/// At the window edges the guideline flips (truth: the guideline evaluated directly on the
/// phasing map's rows): rows inside [min, max] meet it, rows outside the widest run do not.
#[test]
fn window_edges_bracket_the_acceptable_rows() {
    let d = design();
    let w = d.phasing.window.unwrap();
    for (m, ok) in d.phasing.mean_anomaly_deg.iter().zip(&d.phasing.row_ok) {
        if *m > w.min_deg + 1e-6 && *m < w.max_deg - 1e-6 {
            assert!(*ok, "row {m} inside the window fails");
        }
    }
    let step = d.phasing.mean_anomaly_deg[1] - d.phasing.mean_anomaly_deg[0];
    let inside = d.phasing.row_ok.iter().filter(|v| **v).count() as f64 * step;
    assert!((inside - w.width_deg).abs() <= 2.0 * step);
}

/// The maps have the required size (the design's time is the `link_design_insight_2018`
/// benchmark's).
#[test]
fn map_sizes() {
    let d = design();
    assert!(d.phasing.mean_anomaly_deg.len() >= 120 && d.phasing.times_s.len() >= 150);
    assert!(d.marco.b_r_km.len() >= 40 && d.marco.b_t_km.len() >= 40);
    assert_eq!(d.marco.best.len(), 2);
}

/// Same results with 1 and 2 threads (maps and series bit for bit).
#[test]
fn identical_for_any_thread_count() {
    let sc = LinkScenario::default();
    let (a, b) = common::on_1_and_2_threads(|| run(&sc).unwrap());
    assert_eq!(a.phasing, b.phasing);
    assert_eq!(a.marco, b.marco);
    assert_eq!(a.roll_sweep, b.roll_sweep);
    // Debug strings compare NaN fields (no station elevation for Mars assets) bit for bit.
    for (x, y) in a.assets.iter().zip(&b.assets) {
        let same = format!("{:?}", x.series) == format!("{:?}", y.series);
        assert!(
            same,
            "{} series differ between 1 and 2 threads",
            x.asset.name
        );
    }
}
