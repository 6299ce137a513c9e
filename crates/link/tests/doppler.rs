//! Doppler predicts of `link design` (crates/link/src/doppler.rs) against an independent
//! range-rate computation: the one-way light-time range ρ(T) = c (T − t_e(T)) as a function of
//! the reception time T, with t_e solved backwards from positions only (no velocity of the
//! model enters), differentiated by a five-point central difference. With ρ a function of
//! the reception time, Δf = −f ρ̇/c is exact for the classical one-way light-time model, so
//! the two agree to the differencing error (module docs of `marsnet_link::doppler`).
#![allow(clippy::unwrap_used, missing_docs)]

use marsnet_dynamics::ephemeris::Ephemeris;
use marsnet_link::design::{LinkDesign, ephemeris, run_with};
use marsnet_link::doppler::{DopplerInputs, LanderEmitter, design_doppler, one_way};
use marsnet_link::edl::EdlTrajectory;
use marsnet_link::relay::{AssetKind, RelayAsset};
use marsnet_link::scenario::LinkScenario;
use marsnet_validation::{Check, Tolerance, verify};

mod common;

use common::doppler::{emission_time, fd_shift_hz};

/// Largest |model − finite difference| (Hz) for `traj` and `asset` over the timeline, at the
/// middles of the 1 s samples every 5 s (away from touchdown, where the velocity jumps), and
/// the time of the largest.
fn worst_disagreement(
    d: &LinkDesign,
    eph: &dyn Ephemeris,
    traj: &EdlTrajectory,
    asset: &RelayAsset,
) -> (f64, f64) {
    let lander = LanderEmitter::new(traj, d.entry_tdb_s);
    let f = d.doppler.carrier_hz;
    let td = traj.events.touchdown_s;
    let (first, last) = (d.times_s[0], *d.times_s.last().unwrap());
    let mut worst = (0.0_f64, f64::NAN);
    let mut t = first + 0.5;
    while t < last - 1.0 {
        if (t - td).abs() > 1.5 {
            let path = one_way(&lander, &asset.geometry, eph, t).unwrap();
            let t_rx = t + path.light_time_s;
            let back = emission_time(&lander, asset, eph, t_rx);
            assert!((back - t).abs() < 1e-9, "light time: t {t} back {back}");
            let e = (path.shift_hz(f) - fd_shift_hz(&lander, asset, eph, t_rx, f)).abs();
            if e > worst.0 {
                worst = (e, t);
            }
        }
        t += 5.0;
    }
    worst
}

/// The design's Doppler at every Earth station and relay, nominal and no-chute reference,
/// against the finite differences of the light-time range (truth: the same ephemeris, station
/// and lander positions, an independent backward light-time solution, no velocities).
#[test]
fn finite_difference_light_time_range_rate() {
    let sc = LinkScenario::default();
    let (eph, entry) = ephemeris(&sc).unwrap();
    let d = run_with(&sc, &eph, entry).unwrap();
    let mut checks = Vec::new();
    for a in &d.assets {
        for (label, traj) in [("nominal", &d.track.edl), ("no-chute", &d.doppler.no_chute)] {
            let (err, at) = worst_disagreement(&d, &eph, traj, &a.asset);
            println!(
                "{} {label}: max |model - FD| {err:.4} Hz at t = {at:.1} s",
                a.asset.name
            );
            checks.push(Check {
                test: "finite_difference_light_time_range_rate",
                case: format!(
                    "{} ({}), {label}: largest Δf − (−f ρ̇/c) in absolute value over the timeline",
                    a.asset.name,
                    if a.asset.kind == AssetKind::Station {
                        "Earth"
                    } else {
                        "relay"
                    }
                ),
                truth: "finite differences of the one-way light-time range",
                unit: "Hz",
                expected: 0.0,
                got: err,
                tolerance: Tolerance::Abs(0.05),
                decimals: 2,
            });
        }
    }
    verify(&checks);
}

/// The design's summary values and series agree with each other: D = nominal − no-chute is 0
/// before deploy (the same trajectory); the net shift is Δf(TD) − Δf(entry); the summary splits
/// stations from relays.
#[test]
fn summary_consistent_with_series() {
    let d = marsnet_link::design::run(&LinkScenario::default()).unwrap();
    let tc = d.track.edl.events.parachute_s;
    for a in &d.doppler.assets {
        for (k, &t) in d.doppler.times_s.iter().enumerate() {
            if t < tc {
                assert_eq!(a.nominal_hz[k], a.no_chute_hz[k], "{} at {t}", a.name);
            }
        }
        let e = a.events;
        assert!((e.net_shift_entry_to_td_hz - (e.at_touchdown_hz - e.at_entry_hz)).abs() < 1e-9);
        println!(
            "{}: entry {:.1} Hz, deploy {:.1} Hz, TD {:.1} Hz, net {:+.1} Hz, jump vs no-chute {:+.1} Hz, D(TD) {:+.1} Hz",
            a.name,
            e.at_entry_hz,
            e.at_parachute_hz,
            e.at_touchdown_hz,
            e.net_shift_entry_to_td_hz,
            e.chute_jump_vs_no_chute_hz,
            e.no_chute_difference_at_td_hz
        );
    }
    // Cost of the predicts (both trajectories, every asset, the grid and the events).
    let (eph, _) = ephemeris(&LinkScenario::default()).unwrap();
    let inputs = DopplerInputs {
        eph: &eph,
        entry_tdb_s: d.entry_tdb_s,
        nominal: &d.track.edl,
        no_chute: &d.doppler.no_chute,
    };
    let assets: Vec<&RelayAsset> = d.assets.iter().map(|a| &a.asset).collect();
    let t0 = std::time::Instant::now();
    let again = design_doppler(
        &LinkScenario::default().doppler,
        inputs,
        &assets,
        &d.times_s,
    )
    .unwrap();
    println!(
        "Doppler predicts: {} assets x {} times x 2 trajectories in {:.1} ms",
        assets.len(),
        d.times_s.len(),
        t0.elapsed().as_secs_f64() * 1e3
    );
    assert_eq!(again.assets, d.doppler.assets);
    let s = d.doppler.summary();
    assert_eq!(s.stations.len(), 2);
    assert_eq!(s.relays.len(), 3);
    assert_eq!(s.carrier_hz, 401_586_000.0);
}

/// Wallace et al., radio-telescope predicts: "The net 6 kHz shift" from entry to touchdown and
/// "the parachute deployment shows up as a minimum +200 Hz jump" against the no-chute
/// trajectory (Fig. 19), at the two Earth stations with the stand-in trajectory (InSight's
/// entry and touchdown ~6 min apart; the stand-in aerodynamics are not tuned to the flight).
#[test]
fn paper_doppler_net_shift_and_chute_jump() {
    let d = marsnet_link::design::run(&LinkScenario::default()).unwrap();
    let mut checks = Vec::new();
    for a in d
        .doppler
        .assets
        .iter()
        .filter(|a| a.kind == AssetKind::Station)
    {
        checks.push(Check {
            test: "paper_doppler_net_shift_and_chute_jump",
            case: format!("{}: net shift entry → touchdown", a.name),
            truth: "Wallace et al.: \"the net 6 kHz shift\"",
            unit: "Hz",
            expected: 6000.0,
            got: a.events.net_shift_entry_to_td_hz,
            tolerance: Tolerance::Rel(0.2),
            decimals: 0,
        });
        checks.push(Check {
            test: "paper_doppler_net_shift_and_chute_jump",
            case: format!(
                "{}: nominal − no-chute jump across parachute deploy (±{} s)",
                a.name, d.doppler.jump_window_s
            ),
            truth: "Wallace et al. Fig. 19: \"a minimum +200 Hz jump\"",
            unit: "Hz",
            expected: 200.0,
            got: a.events.chute_jump_vs_no_chute_hz,
            tolerance: Tolerance::Above,
            decimals: 0,
        });
    }
    verify(&checks);
}
