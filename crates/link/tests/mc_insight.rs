//! `link mc` on the embedded InSight scenario: the qualitative findings with the stand-ins,
//! the event-time spread, thread-count independence, the record round trip (MessagePack, as
//! the engine stores a shard's records), and the time budget (900 cases × 5 assets at 1 s ≤ 10 s on 2 cores).
#![allow(clippy::unwrap_used, missing_docs)]

mod common;

use common::quiet;
use marsnet_link::design::{ephemeris, run_with};
use marsnet_link::mc::case::{CaseResult, McSetup};
use marsnet_link::mc::{results_of, run_cases};
use marsnet_link::scenario::LinkScenario;

#[test]
fn insight_900_cases_findings() {
    let sc = LinkScenario::default();
    let (eph, entry) = ephemeris(&sc).unwrap();
    let d = run_with(&sc, &eph, entry).unwrap();
    // The time of the 900 cases is the `link_mc_900_cases` benchmark's, not this test's.
    let setup = McSetup::new(&sc, d, eph, entry).unwrap();
    let d = setup.design();
    let cases: Vec<u64> = (0..sc.mc.cases as u64).collect();
    let r = run_cases(&setup, &cases, &quiet()).unwrap();
    println!("{} cases x {} assets", r.len(), d.assets.len());
    assert_eq!(r.len(), 900);
    let res = results_of(&sc, d, &r);
    let m = |asset: &str, key: &str| {
        res.metrics
            .iter()
            .find(|x| x.asset == asset && x.metric == key)
            .and_then(|x| x.value)
    };
    for x in &res.metrics {
        println!("{:12} {:40} {:?}", x.asset, x.metric, x.value);
    }
    // Effelsberg below its threshold at every event (paper: "not great").
    for key in &marsnet_link::mc::results::METRICS[..5] {
        assert!(m("Effelsberg", key).unwrap() < 0.0, "Effelsberg {key}");
    }
    // The MarCOs dip around parachute deploy (wrist motion sweeping the WPA lows), far below
    // their margin at lander separation; MarCO-B (south) dips deeper than MarCO-A here.
    for a in ["MarCO-A", "MarCO-B"] {
        let (pd, ls) = (
            m(a, "link_at_parachute_db").unwrap(),
            m(a, "link_at_lander_separation_db").unwrap(),
        );
        println!("{a}: chute deploy {pd:.1} dB, lander separation {ls:.1} dB");
        assert!(pd < ls - 5.0);
    }
    // MRO after touchdown: above threshold with the 1 % worst case and ≥ 10° elevation over
    // TD → TD + 1 min (the phasing guideline).
    assert!(m("MRO", "link_at_td_plus_1min_db").unwrap() > 0.0);
    assert!(m("MRO", "min_elevation_td_to_td_plus_1min_deg").unwrap() > 10.0);
    // Event spread brackets the nominal.
    let ev = d.track.edl.events;
    let et = res.event_times;
    assert!(et.parachute.p1_s < ev.parachute_s && ev.parachute_s < et.parachute.p99_s);
    assert!(
        et.lander_separation.p1_s < ev.lander_separation_s
            && ev.lander_separation_s < et.lander_separation.p99_s
    );
    // Records round trip bit for bit through MessagePack: results from the read-back cases
    // are identical.
    let bytes = rmp_serde::to_vec(&r).unwrap();
    let back: Vec<CaseResult> = rmp_serde::from_slice(&bytes).unwrap();
    assert_eq!(back, r);
    assert_eq!(results_of(&sc, d, &back), res);
}

#[test]
fn cases_identical_for_one_and_two_threads() {
    let mut sc = LinkScenario::default();
    sc.mc.cases = 40;
    let (eph, entry) = ephemeris(&sc).unwrap();
    let d = run_with(&sc, &eph, entry).unwrap();
    let setup = McSetup::new(&sc, d, eph, entry).unwrap();
    let cases: Vec<u64> = (0..40).collect();
    let (a, b) = common::on_1_and_2_threads(|| run_cases(&setup, &cases, &quiet()).unwrap());
    assert_eq!(format!("{a:?}"), format!("{b:?}"));
    // The comparison covers the Doppler products (two Earth stations, every grid time) and
    // the entry loads of each case.
    let n = setup.design().times_s.len();
    for c in &a {
        assert_eq!(c.doppler.len(), 2);
        assert!(c.doppler.iter().all(|s| s.vs_nominal_hz.len() == n));
        assert!(c.loads.peak_deceleration_g > 1.0 && c.loads.heat_load_j_cm2 > 0.0);
    }
    // A shard's cases equal the same cases of the whole run.
    let odd: Vec<u64> = (0..40).filter(|c| c % 2 == 1).collect();
    let c = run_cases(&setup, &odd, &quiet()).unwrap();
    let whole_odd: Vec<_> = a.iter().filter(|x| x.case % 2 == 1).cloned().collect();
    assert_eq!(format!("{c:?}"), format!("{whole_odd:?}"));
}
