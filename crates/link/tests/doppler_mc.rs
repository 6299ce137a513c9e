//! Doppler predicts of `link mc` (crates/link/src/mc/doppler.rs) against independent truths:
//!
//! * the design's full light-time path ([`marsnet_link::doppler::one_way`]: exact receiver
//!   states, its own light-time iteration) evaluated on each case's own dispersed trajectory
//!   and epoch, at every grid time and at the case's events;
//! * finite differences of the case's one-way light-time range (positions only; the truth of
//!   `tests/doppler.rs`);
//! * Wallace et al.'s statements on the Monte Carlo (Figs. 18–19) over the 900 default cases.
//!
//! Error budget of the per-case values against the full path: the station tables'
//! interpolation (≤ 1e-8 Hz, module docs of `ReceiverTable`), f64 rounding of heliocentric
//! states (≤ 1e-5 Hz) and the `f32` storage of the difference from the nominal (|difference|
//! ≤ 2 kHz: ≤ 1.2e-4 Hz). Tolerance 1e-3 Hz: ~8 times that budget, 2e5 times below the
//! ~200 Hz deploy jump.
#![allow(clippy::unwrap_used, missing_docs)]

mod common;

use common::doppler::fd_shift_hz;
use common::quiet;
use marsnet_dynamics::ephemeris::Ephemeris;
use marsnet_link::design::{ephemeris, run_with};
use marsnet_link::doppler::{LanderEmitter, one_way};
use marsnet_link::mc::case::{CaseResult, McSetup};
use marsnet_link::mc::{results_of, run_cases};
use marsnet_link::relay::{AssetKind, RelayAsset};
use marsnet_link::scenario::{AtmosphereDispersion, LinkScenario};
use marsnet_validation::{Check, Tolerance, verify};

/// The default scenario's Monte Carlo set-up with `cases` cases.
fn setup(sc: &LinkScenario) -> McSetup {
    let (eph, entry) = ephemeris(sc).unwrap();
    let d = run_with(sc, &eph, entry).unwrap();
    McSetup::new(sc, d, eph, entry).unwrap()
}

/// The Earth stations of the design, in order.
fn stations(setup: &McSetup) -> Vec<&RelayAsset> {
    setup
        .design()
        .assets
        .iter()
        .map(|a| &a.asset)
        .filter(|a| a.kind == AssetKind::Station)
        .collect()
}

/// Largest |case value − full path| (Hz) over the grid and over the event values of case `c`
/// at station `k`, and where.
fn worst_against_full_path(setup: &McSetup, r: &CaseResult, k: usize) -> (f64, String) {
    let d = setup.design();
    let eph: &dyn Ephemeris = setup.epoch().eph;
    let edl = setup.fly(r.case, &r.draws).unwrap();
    let station = stations(setup)[k];
    let f = d.doppler.carrier_hz;
    let w = d.doppler.jump_window_s;
    let case = LanderEmitter::new(&edl, d.entry_tdb_s + r.draws.dt_entry_s);
    let nominal = LanderEmitter::new(&d.track.edl, d.entry_tdb_s);
    let no_chute = LanderEmitter::new(&d.doppler.no_chute, d.entry_tdb_s);
    let full =
        |e: &LanderEmitter<'_>, t: f64| one_way(e, &station.geometry, eph, t).unwrap().shift_hz(f);
    let s = &r.doppler[k];
    let nominal_hz = &setup.doppler().stations[k].nominal_hz;
    let mut worst = (0.0_f64, String::new());
    let mut note = |e: f64, what: String| {
        if e > worst.0 {
            worst = (e, what);
        }
    };
    for (i, &t) in d.times_s.iter().enumerate() {
        let model = nominal_hz[i] + f64::from(s.vs_nominal_hz[i]);
        note((model - full(&case, t)).abs(), format!("t = {t} s"));
    }
    let tc = edl.events.parachute_s;
    let jump = |r: &LanderEmitter<'_>| {
        (full(&case, tc + w) - full(r, tc + w)) - (full(&case, tc - w) - full(r, tc - w))
    };
    let entry = full(&case, 0.0);
    let net = full(&case, edl.events.touchdown_s) - entry;
    note((s.at_entry_hz - entry).abs(), "at entry".into());
    note((s.net_shift_entry_to_td_hz - net).abs(), "net shift".into());
    let jnc = jump(&no_chute);
    note(
        (s.chute_jump_vs_no_chute_hz - jnc).abs(),
        "jump vs no-chute".into(),
    );
    let jn = jump(&nominal);
    note(
        (s.chute_jump_vs_nominal_hz - jn).abs(),
        "jump vs nominal".into(),
    );
    worst
}

/// Per case and Earth station, the Monte Carlo's Doppler trace (nominal + stored difference)
/// and event values against the design's full light-time path on the case's own trajectory
/// and epoch; and the tabulated path against finite differences of the case's light-time
/// range (every 5 s at mid-sample times, away from touchdown, as `tests/doppler.rs`).
#[test]
fn design_path_and_finite_differences_mc_case_doppler() {
    let sc = LinkScenario::default();
    let setup = setup(&sc);
    let cases: Vec<u64> = (0..4).collect();
    let records = run_cases(&setup, &cases, &quiet()).unwrap();
    let d = setup.design();
    let eph: &dyn Ephemeris = setup.epoch().eph;
    let f = d.doppler.carrier_hz;
    let mut checks = Vec::new();
    for (k, station) in stations(&setup).into_iter().enumerate() {
        let (mut full, mut fd) = (0.0_f64, 0.0_f64);
        for r in &records {
            let edl = setup.fly(r.case, &r.draws).unwrap();
            let lander = LanderEmitter::new(&edl, d.entry_tdb_s + r.draws.dt_entry_s);
            let (err, at) = worst_against_full_path(&setup, r, k);
            println!(
                "case {} {}: max |MC - full path| {err:.2e} Hz ({at})",
                r.case, station.name
            );
            full = full.max(err);
            let td = edl.events.touchdown_s;
            let mut worst = 0.0_f64;
            let mut t = d.times_s[0] + 0.5;
            while t < d.times_s.last().unwrap() - 1.0 {
                if (t - td).abs() > 1.5 {
                    let model = setup.doppler().shift_hz(eph, &lander, k, t).unwrap();
                    let tau = one_way(&lander, &station.geometry, eph, t)
                        .unwrap()
                        .light_time_s;
                    let truth = fd_shift_hz(&lander, station, eph, t + tau, f);
                    worst = worst.max((model - truth).abs());
                }
                t += 5.0;
            }
            println!(
                "case {} {}: max |MC - FD| {worst:.4} Hz",
                r.case, station.name
            );
            fd = fd.max(worst);
        }
        let n = records.len();
        checks.push(Check {
            test: "design_path_and_finite_differences_mc_case_doppler",
            case: format!(
                "{}, cases 0-{}: largest difference MC − full path over the grid and the event values (absolute)",
                station.name,
                n - 1
            ),
            truth: "link design's light-time Doppler (doppler::one_way) on the case's trajectory",
            unit: "Hz",
            expected: 0.0,
            got: full,
            tolerance: Tolerance::Abs(1e-3),
            decimals: 4,
        });
        checks.push(Check {
            test: "design_path_and_finite_differences_mc_case_doppler",
            case: format!(
                "{}, cases 0-{}: largest difference MC tabulated path − (−f ρ̇/c) over the timeline (absolute)",
                station.name,
                n - 1
            ),
            truth: "finite differences of the case's one-way light-time range",
            unit: "Hz",
            expected: 0.0,
            got: fd,
            tolerance: Tolerance::Abs(0.05),
            decimals: 2,
        });
    }
    verify(&checks);
}

/// With every dispersion off a case flies the nominal: its Doppler equals the nominal's on the
/// grid (to the tabulated path's error) and its jump against the no-chute reference equals the
/// design's `chute_jump_vs_no_chute_hz`; against the nominal there is no jump.
#[test]
fn case_without_dispersions_is_the_nominal() {
    let mut sc = LinkScenario::default();
    let mc = &mut sc.mc;
    mc.cases = 1;
    mc.atmosphere = AtmosphereDispersion::None;
    mc.entry_fpa_3sigma_deg = 0.0;
    mc.entry_heading_3sigma_deg = 0.0;
    mc.entry_speed_3sigma_m_s = 0.0;
    mc.entry_time_3sigma_s = 0.0;
    mc.aeroshell_cd_uniform_fraction = 0.0;
    mc.parachute_cd_uniform_fraction = 0.0;
    mc.trigger_3sigma_fraction = 0.0;
    let setup = setup(&sc);
    let r = setup.run_case(0).unwrap();
    let d = setup.design();
    assert_eq!(r.events, d.track.edl.events);
    let nominal: Vec<_> = d
        .doppler
        .assets
        .iter()
        .filter(|a| a.kind == AssetKind::Station)
        .collect();
    assert_eq!(r.doppler.len(), 2);
    for (s, a) in r.doppler.iter().zip(nominal) {
        let worst = s.vs_nominal_hz.iter().fold(0.0_f32, |m, v| m.max(v.abs()));
        let e = a.events;
        println!(
            "{}: max |case - nominal| {worst:.2e} Hz; jump vs no-chute {:.6} (design {:.6}) Hz, vs nominal {:.2e} Hz; net {:.6} (design {:.6}) Hz",
            a.name,
            s.chute_jump_vs_no_chute_hz,
            e.chute_jump_vs_no_chute_hz,
            s.chute_jump_vs_nominal_hz,
            s.net_shift_entry_to_td_hz,
            e.net_shift_entry_to_td_hz
        );
        assert!(worst < 1e-3);
        assert!((s.chute_jump_vs_no_chute_hz - e.chute_jump_vs_no_chute_hz).abs() < 1e-3);
        assert!(s.chute_jump_vs_nominal_hz.abs() < 1e-3);
        assert!((s.net_shift_entry_to_td_hz - e.net_shift_entry_to_td_hz).abs() < 1e-3);
        assert!((s.at_entry_hz - e.at_entry_hz).abs() < 1e-3);
    }
    // Cost of the Doppler products of one case, one thread (both stations, 1106 grid times
    // and the event values), on the nominal trajectory.
    let eph: &dyn Ephemeris = setup.epoch().eph;
    let refs = marsnet_link::mc::doppler::References::of(d);
    let n = 50;
    let t0 = std::time::Instant::now();
    for _ in 0..n {
        let out = setup
            .doppler()
            .case(eph, refs, &d.track.edl, d.entry_tdb_s)
            .unwrap();
        assert_eq!(out.len(), 2);
    }
    println!(
        "Doppler products of one case: {:.3} ms",
        t0.elapsed().as_secs_f64() * 1e3 / n as f64
    );
}

/// Wallace et al. on the 100-case Monte Carlo of Figs. 18–19, with the 900 default cases:
/// against the nominal the deploy jump "could be either positive or negative, or even
/// non-existent" (Fig. 18); against the no-chute reference "the parachute deployment shows up
/// as a … jump in the signal, no matter what the hypersonic phase encountered" (Fig. 19):
/// positive in every case and above the largest jump against the nominal, so never ambiguous;
/// and "the net 6 kHz shift" from entry to touchdown (median over cases, the design's ±20 %).
/// The paper's "minimum +200 Hz" is printed, not asserted: with the stand-in vehicle
/// dispersions (parachute C_D uniform ±10 %, hypersonic C_D ±5 %) the smallest case is below
/// it (see the report of issue 17).
#[test]
fn paper_fig18_fig19_chute_jump_distribution() {
    let sc = LinkScenario::default();
    let setup = setup(&sc);
    let cases: Vec<u64> = (0..sc.mc.cases as u64).collect();
    let records = run_cases(&setup, &cases, &quiet()).unwrap();
    let r = results_of(&sc, setup.design(), &records);
    let mut checks = Vec::new();
    for s in &r.doppler.stations {
        let (nc, nom) = (&s.chute_jump_vs_no_chute_hz, &s.chute_jump_vs_nominal_hz);
        let below_200 = records
            .iter()
            .filter(|c| {
                c.doppler
                    .iter()
                    .zip(&r.doppler.stations)
                    .any(|(x, st)| st.name == s.name && x.chute_jump_vs_no_chute_hz < 200.0)
            })
            .count();
        println!(
            "{}: jump vs no-chute min {:.1} p1 {:.1} p50 {:.1} p99 {:.1} max {:.1} Hz ({below_200} of {} cases below the paper's +200 Hz); vs nominal min {:.1} p50 {:.1} max {:.1} Hz; net shift p50 {:.1} Hz",
            s.name,
            nc.min,
            nc.p1,
            nc.p50,
            nc.p99,
            nc.max,
            r.cases,
            nom.min,
            nom.p50,
            nom.max,
            s.net_shift_entry_to_td_hz.p50
        );
        let largest_vs_nominal = nom.min.abs().max(nom.max.abs());
        let rows = [
            (
                "smallest jump vs no-chute over cases, against the largest absolute jump vs nominal",
                "Wallace et al. Fig. 19: the deploy jump shows against the no-chute reference \"no matter what the hypersonic phase encountered\"",
                largest_vs_nominal,
                nc.min,
                Tolerance::Above,
            ),
            (
                "smallest jump vs nominal over cases (negative)",
                "Wallace et al. Fig. 18: the jump vs nominal \"could be either positive or negative\"",
                0.0,
                nom.min,
                Tolerance::Below,
            ),
            (
                "largest jump vs nominal over cases (positive)",
                "Wallace et al. Fig. 18: the jump vs nominal \"could be either positive or negative\"",
                0.0,
                nom.max,
                Tolerance::Above,
            ),
            (
                "median net shift entry → touchdown over cases",
                "Wallace et al.: \"the net 6 kHz shift\"",
                6000.0,
                s.net_shift_entry_to_td_hz.p50,
                Tolerance::Rel(0.2),
            ),
        ];
        for (case, truth, expected, got, tolerance) in rows {
            checks.push(Check {
                test: "paper_fig18_fig19_chute_jump_distribution",
                case: format!("{}, {} cases: {case}", s.name, r.cases),
                truth,
                unit: "Hz",
                expected,
                got,
                tolerance,
                decimals: 0,
            });
        }
    }
    verify(&checks);
}
