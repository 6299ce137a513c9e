//! Entry loads of the link EDL flights (crates/link/src/loads.rs, measured by
//! `marsnet_dynamics::loads::LoadsMeter` inside `edl::fly_edl` / `fly_no_chute`) against an
//! independent computation from the trajectory's own output samples:
//!
//! * the peak deceleration and the peak heat rate re-evaluated at the meter's peak times
//!   from the sampled states (cubic Hermite between the 1 s samples, position error
//!   ≲ h⁴ max|r⁗|/384 ≈ 3 mm, velocity ≲ 1 cm/s, so ≲ 1e-6 relative in q and q̇), the density
//!   from the same table, the drag of the phase flying then: tolerance 1e-4 relative;
//! * no 1 s sample of |a_aero|/g0 (q/β of its phase) above the meter's peak, and the heat
//!   load against the trapezoid rule over the 1 s samples of k √(ρ/r_n) V³ (error
//!   h²/12 · |Δq̇'| over the pulse, ≲ 1e-4 relative here: tolerance 1e-3);
//! * InSight's published peak deceleration, compared and printed, not asserted (the stand-in
//!   aerodynamics and entry state are not tuned to the flight).
#![allow(clippy::unwrap_used, missing_docs)]

use marsnet_atmosphere::Atmosphere;
use marsnet_dynamics::loads::{STANDARD_GRAVITY_M_S2, SUTTON_GRAVES_K_MARS};
use marsnet_link::doppler::LanderEmitter;
use marsnet_link::edl::{EdlTrajectory, Phase, nominal_atmosphere};
use marsnet_link::scenario::LinkScenario;
use marsnet_validation::{Check, Tolerance, verify};
use nalgebra::Vector3;

/// Ballistic coefficient (kg/m²) flying at `t_s` (phase of the flight, heat shield on or off).
fn beta_at(edl: &EdlTrajectory, t_s: f64) -> f64 {
    let c = &edl.config;
    let ev = edl.events;
    if t_s < ev.parachute_s {
        c.aeroshell.beta_kg_m2()
    } else {
        let mass = if t_s < ev.heatshield_s {
            c.aeroshell.entry_mass_kg
        } else {
            c.aeroshell.entry_mass_kg - c.sequence.heatshield_mass_kg
        };
        mass / c.parachute.drag_area_m2()
    }
}

/// (dynamic pressure Pa, density kg/m³, atmosphere-relative speed m/s) at `t_s` from the
/// Hermite-interpolated samples and the nominal table.
fn air_at(edl: &EdlTrajectory, t_s: f64) -> (f64, f64, f64) {
    let x = LanderEmitter::new(edl, 0.0).inertial_state(t_s);
    let body = &edl.config.body;
    let r = Vector3::new(x[0], x[1], x[2]);
    let v = Vector3::new(x[3], x[4], x[5]);
    let v_rel = v - body.omega_vector().cross(&r);
    let rho = nominal_atmosphere()
        .unwrap()
        .density_kg_m3(r.norm() - body.radius_m)
        .unwrap();
    let speed = v_rel.norm();
    (0.5 * rho * speed * speed, rho, speed)
}

/// Sutton–Graves heat rate, W/cm².
fn heat_rate_w_cm2(edl: &EdlTrajectory, rho: f64, speed: f64) -> f64 {
    SUTTON_GRAVES_K_MARS * (rho / edl.config.aeroshell.nose_radius_m).sqrt() * speed.powi(3) / 1e4
}

/// The checks of one flight (`what`) against its samples.
fn flight_checks(what: &str, edl: &EdlTrajectory) -> Vec<Check> {
    let l = edl.loads;
    let (q, _, _) = air_at(edl, l.peak_deceleration_time_s);
    let decel = q / beta_at(edl, l.peak_deceleration_time_s) / STANDARD_GRAVITY_M_S2;
    let (_, rho, speed) = air_at(edl, l.peak_heat_rate_time_s);
    let heat = heat_rate_w_cm2(edl, rho, speed);
    let flown: Vec<_> = edl
        .samples
        .iter()
        .filter(|s| s.phase != Phase::PoweredDescent)
        .collect();
    let sample_decel = flown
        .iter()
        .map(|s| s.dynamic_pressure_pa / beta_at(edl, s.t_s) / STANDARD_GRAVITY_M_S2)
        .fold(0.0, f64::max);
    let rate = |s: &marsnet_link::EdlSample| {
        let rho = 2.0 * s.dynamic_pressure_pa / (s.speed_m_s * s.speed_m_s);
        heat_rate_w_cm2(edl, rho, s.speed_m_s)
    };
    let trapezoid: f64 = flown
        .windows(2)
        .map(|w| 0.5 * (rate(w[0]) + rate(w[1])) * (w[1].t_s - w[0].t_s))
        .sum();
    println!(
        "{what}: peak deceleration meter {:.6} g vs samples {decel:.6} g at E+{:.3} s ({:.2} km; largest 1 s sample {sample_decel:.6} g); peak heat rate meter {:.6} vs samples {heat:.6} W/cm2 at E+{:.3} s; heat load meter {:.3} vs trapezoid {trapezoid:.3} J/cm2; peak q {:.1} Pa",
        l.peak_deceleration_g,
        l.peak_deceleration_time_s,
        l.peak_deceleration_altitude_km,
        l.peak_heat_rate_w_cm2,
        l.peak_heat_rate_time_s,
        l.heat_load_j_cm2,
        l.peak_dynamic_pressure_pa
    );
    let truth = "the flight's own 1 s samples (state, density table, phase drag)";
    let check = |case: &str, unit, expected, got, tolerance| Check {
        test: "trajectory_samples_entry_loads_insight",
        case: format!("{what}: {case}"),
        truth,
        unit,
        expected,
        got,
        tolerance,
        decimals: 3,
    };
    vec![
        check(
            "peak deceleration a_aero/g0 at its time",
            "g",
            decel,
            l.peak_deceleration_g,
            Tolerance::Rel(1e-4),
        ),
        check(
            "largest 1 s sample of a_aero/g0, below the peak",
            "g",
            l.peak_deceleration_g * (1.0 + 1e-9),
            sample_decel,
            Tolerance::Below,
        ),
        check(
            "peak Sutton-Graves heat rate at its time",
            "W/cm²",
            heat,
            l.peak_heat_rate_w_cm2,
            Tolerance::Rel(1e-4),
        ),
        check(
            "heat load vs the trapezoid rule on the samples",
            "J/cm²",
            trapezoid,
            l.heat_load_j_cm2,
            Tolerance::Rel(1e-3),
        ),
    ]
}

/// The nominal InSight flight and its no-chute reference (every integrated phase).
#[test]
fn trajectory_samples_entry_loads_insight() {
    let d = marsnet_link::design::run(&LinkScenario::default()).unwrap();
    let mut checks = flight_checks("nominal", &d.track.edl);
    checks.extend(flight_checks("no-chute reference", &d.doppler.no_chute));
    // Public figure, compared only: NASA's pre-landing InSight EDL description, "braking
    // forces up to 7.4 times the strength of Earth's gravity" (Spaceflight Now, 2018-10-30).
    let g = d.track.edl.loads.peak_deceleration_g;
    println!(
        "InSight published peak deceleration ~7.4 g (pre-landing prediction); marsnet nominal {g:.2} g ({:+.0} %) with the stand-in C_D 1.65 and entry state",
        100.0 * (g / 7.4 - 1.0)
    );
    verify(&checks);
}

/// The loads ride with the case records: a case without dispersions has the nominal's loads;
/// the nose radius is a scenario key that scales the heat rate as r_n^−1/2 and leaves the
/// deceleration alone.
#[test]
fn loads_follow_the_nose_radius_and_the_case() {
    let sc = LinkScenario::default();
    let d = marsnet_link::design::run(&sc).unwrap();
    let table = nominal_atmosphere().unwrap();
    let mut cfg = d.track.edl.config;
    cfg.aeroshell.nose_radius_m *= 4.0;
    let blunt = marsnet_link::fly_edl(&cfg, &table).unwrap();
    let (a, b) = (d.track.edl.loads, blunt.loads);
    println!(
        "nose radius x4: heat rate {:.4} -> {:.4} W/cm2, deceleration {:.6} -> {:.6} g",
        a.peak_heat_rate_w_cm2,
        b.peak_heat_rate_w_cm2,
        a.peak_deceleration_g,
        b.peak_deceleration_g
    );
    assert!((b.peak_heat_rate_w_cm2 / a.peak_heat_rate_w_cm2 - 0.5).abs() < 1e-9);
    assert!((b.heat_load_j_cm2 / a.heat_load_j_cm2 - 0.5).abs() < 1e-9);
    assert_eq!(a.peak_deceleration_g, b.peak_deceleration_g);
    // The scenario key is validated with its file/key/range message.
    let mut bad = sc.clone();
    bad.edl.aeroshell.nose_radius_m = 0.0;
    let problems = marsnet_scenario::Validate::validate(&bad);
    let text = format!("{problems:?}");
    println!("{text}");
    assert!(text.contains("nose_radius_m"), "{text}");
}
