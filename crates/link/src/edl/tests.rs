//! Tests of the EDL model. The InSight numbers below come from stand-in parameters (module
//! docs, "Stand-in parameters"); they are not tuned to match the flight, so the checks are
//! qualitative bands around the published timeline.

use marsnet_dynamics::integrator::{DenseSegment, integrate};
use marsnet_dynamics::sphere::{LatLon, distance_m};
use marsnet_dynamics::{CartesianEom, Vehicle};

use super::sequence::Air;
use super::*;

fn table() -> DensityTable {
    nominal_atmosphere().expect("embedded Mars-GRAM table")
}

/// Angle between two vectors, well conditioned near 0 (atan2 of |a×b| and a·b).
fn angle(a: &nalgebra::Vector3<f64>, b: &nalgebra::Vector3<f64>) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}

fn insight() -> EdlTrajectory {
    fly_edl(&EdlConfig::insight(), &table()).expect("InSight stand-in trajectory")
}

#[test]
fn event_ordering_and_spacing_follow_the_sequence() {
    let tr = insight();
    let e = tr.events;
    println!("events (s since entry): {e:?}");
    let hs = e.heatshield_s - e.parachute_s;
    let legs = e.legs_s - e.heatshield_s;
    println!("heatshield - parachute: expected 15 s, got {hs:.9} s");
    println!("legs - heatshield: expected 10 s, got {legs:.9} s");
    assert!((hs - 15.0).abs() < 1e-9);
    assert!((legs - 10.0).abs() < 1e-9);
    assert!(e.entry_s == 0.0 && e.parachute_s > 0.0);
    assert!(e.legs_s < e.lander_separation_s && e.lander_separation_s < e.touchdown_s);
    // Powered-descent duration by the model's own definition (module docs, item 6):
    // 2 (z_s − z_cv)/(w_s + v_td) + z_cv/v_td from the state at separation.
    let pd = tr.config.powered_descent;
    let sep = tr
        .samples
        .iter()
        .rev()
        .find(|s| s.phase == Phase::Parachute)
        .expect("parachute samples");
    let got = e.touchdown_s - e.lander_separation_s;
    println!(
        "touchdown - separation: expected ≈ 41 s (default z_sep = {} m), got {got:.3} s; \
         descent rate at the last chute sample {:.2} m/s",
        tr.config.sequence.separation_height_m,
        -sep.v_fixed_m_s.dot(&sep.r_fixed_m.normalize())
    );
    assert!((got - 41.0).abs() < 1.5, "powered descent {got} s");
    let z_cv = pd.constant_velocity_height_m;
    assert!(got > z_cv / pd.touchdown_speed_m_s);
}

#[test]
fn insight_timeline_is_reproduced_qualitatively_with_stand_ins() {
    let tr = insight();
    let e = tr.events;
    println!(
        "touchdown: expected 349 s ± 15 % [296.65, 401.35], got {:.2} s",
        e.touchdown_s
    );
    println!("parachute: expected 150–280 s, got {:.2} s", e.parachute_s);
    println!(
        "touchdown speed: expected {} m/s, got {:.6} m/s",
        tr.config.powered_descent.touchdown_speed_m_s, tr.touchdown_speed_m_s
    );
    let last = tr.samples.last().expect("samples");
    println!(
        "last sample t = {:.3} s, height {:.3} m, speed {:.4} m/s; separation at {:.2} s",
        last.t_s, last.height_above_surface_m, last.speed_m_s, e.lander_separation_s
    );
    let peak_q = tr
        .samples
        .iter()
        .map(|s| s.dynamic_pressure_pa)
        .fold(0.0, f64::max);
    let at_chute = tr
        .samples
        .iter()
        .find(|s| s.t_s >= e.parachute_s)
        .expect("sample after deploy");
    println!(
        "peak dynamic pressure {peak_q:.0} Pa; at deploy+: Mach {:.3}, speed {:.1} m/s, height {:.0} m",
        at_chute.mach, at_chute.speed_m_s, at_chute.height_above_surface_m
    );
    assert!((e.touchdown_s - 349.0).abs() <= 0.15 * 349.0);
    assert!((150.0..=280.0).contains(&e.parachute_s));
    assert!((tr.touchdown_speed_m_s - 2.4).abs() < 1e-9);
    assert!(last.height_above_surface_m.abs() < 1e-6 && (last.t_s - e.touchdown_s).abs() < 1e-12);
    // Fixed output step up to touchdown.
    for w in tr.samples.windows(2).take(tr.samples.len() - 2) {
        assert!((w[1].t_s - w[0].t_s - 1.0).abs() < 1e-9);
    }
}

#[test]
fn trigger_event_agrees_with_bisection_on_the_dense_output() {
    let cfg = EdlConfig::insight();
    let tab = table();
    let tr = fly_edl(&cfg, &tab).expect("trajectory");
    let mach = match cfg.parachute.trigger {
        ParachuteTrigger::Mach { mach } => mach,
        other => panic!("expected a Mach trigger, got {other:?}"),
    };
    // Re-fly the entry phase without events, keeping the step that straddles the event.
    let eom = CartesianEom {
        body: cfg.body,
        vehicle: Vehicle::ballistic(cfg.aeroshell.beta_kg_m2()),
        atmosphere: &tab,
    };
    let air = Air {
        body: cfg.body,
        table: &tab,
        sound: cfg.speed_of_sound,
    };
    let mut seg: Option<DenseSegment<6>> = None;
    let t_end = tr.events.parachute_s + 3.0;
    integrate(
        &eom,
        0.0,
        cfg.entry.inertial_state(&cfg.body),
        t_end,
        &cfg.tolerances.options(),
        &[],
        |s| {
            if seg.is_none() && air.mach(&s.eval(s.t_end())) <= mach {
                seg = Some(*s);
            }
        },
    )
    .expect("entry phase");
    let s = seg.expect("a step crossing the trigger Mach");
    let (mut a, mut b) = (s.t_start(), s.t_end());
    for _ in 0..100 {
        let m = 0.5 * (a + b);
        if air.mach(&s.eval(m)) > mach {
            a = m
        } else {
            b = m
        }
    }
    let t_bis = 0.5 * (a + b);
    let dt = (t_bis - tr.events.parachute_s).abs();
    println!(
        "Mach {mach} trigger: bisection {t_bis:.9} s, event {:.9} s, |diff| {:.3e} s (limit 1e-3)",
        tr.events.parachute_s, dt
    );
    assert!(dt < 1e-3);
    // The sampled Mach brackets the event.
    let before = tr
        .samples
        .iter()
        .rev()
        .find(|x| x.t_s <= tr.events.parachute_s)
        .expect("before");
    let after = tr
        .samples
        .iter()
        .find(|x| x.t_s > tr.events.parachute_s)
        .expect("after");
    println!(
        "sampled Mach: {:.4} at {} s, {:.4} at {} s",
        before.mach, before.t_s, after.mach, after.t_s
    );
    assert!(before.mach > mach && after.mach < mach);
}

#[test]
fn solve_for_landing_site_lands_within_100_m_of_insight() {
    let (lat, lon) = (4.502, 135.623);
    // Start 0.5° south and 1° west of the default (already targeted) entry point.
    let mut template = EdlConfig::insight();
    template.entry.interface.lat_deg -= 0.5;
    template.entry.interface.lon_deg -= 1.0;
    let sol = solve_for_landing_site(
        &template,
        &table(),
        lat,
        lon,
        &LandingSiteOptions::default(),
    )
    .expect("converged");
    let site = LatLon::from_deg(lat, lon);
    let cfg = &sol.trajectory.config;
    let miss = distance_m(
        sol.trajectory.touchdown,
        site,
        cfg.body.radius_m + cfg.sequence.surface_altitude_m,
    );
    println!(
        "site {lat}° N {lon}° E: touchdown {:.5}° N {:.5}° E, miss expected < 100 m, got {miss:.2} m \
         after {} iterations; entry {:.4}° N {:.4}° E; touchdown {:.2} s",
        sol.trajectory.touchdown.lat_deg(),
        sol.trajectory.touchdown.lon_deg(),
        sol.iterations,
        sol.entry.interface.lat_deg,
        sol.entry.interface.lon_deg,
        sol.trajectory.events.touchdown_s
    );
    assert!(miss < 100.0 && (miss - sol.miss_m).abs() < 1e-9);
}

#[test]
fn attitude_boresight_follows_anti_velocity_wrist_and_vertical() {
    let tab = table();
    let mut cfg = EdlConfig::insight();
    cfg.attitude.wrist_amplitude_deg = 0.0;
    cfg.attitude.roll_deg = 30.0;
    let tr = fly_edl(&cfg, &tab).expect("trajectory");
    let e = tr.events;
    let mut worst: f64 = 0.0;
    let mut t = 0.0;
    while t < e.lander_separation_s {
        let a = tr.boresight_at(t).expect("attitude");
        let s = tr
            .samples
            .iter()
            .find(|x| x.t_s == t)
            .expect("sample at integer time");
        let ang = angle(&a.boresight_fixed, &(-s.v_fixed_m_s));
        worst = worst.max(ang).max((a.boresight_fixed.norm() - 1.0).abs());
        assert!(a.clock_ref_fixed.dot(&a.boresight_fixed).abs() < 1e-12);
        assert!((a.clock_ref_fixed.norm() - 1.0).abs() < 1e-12);
        t += 1.0;
    }
    println!("wrist 0: angle(boresight, -v_rel) expected < 1e-9 rad, worst {worst:.3e} rad");
    assert!(worst < 1e-9);

    // Wrist extremes: θ = A at 2π τ/P + φ = π/2, −A at 3π/2.
    let cfg = EdlConfig::insight();
    let tr = fly_edl(&cfg, &tab).expect("trajectory");
    let amp = cfg.attitude.wrist_amplitude_deg.to_radians();
    let p = cfg.attitude.wrist_period_s;
    for (k, quarter) in [(0, 0.25), (0, 0.75), (3, 0.25)] {
        let t = tr.events.parachute_s + (k as f64 + quarter) * p;
        let s = tr.samples.iter().find(|x| x.t_s >= t).expect("sample");
        let a = tr.attitude_from_fixed(t, &s.r_fixed_m, &s.v_fixed_m_s);
        let tilt = angle(&a.boresight_fixed, &(-s.v_fixed_m_s));
        println!(
            "wrist extreme at t = {t:.3} s: expected tilt {:.9}°, got {:.9}° (θ = {:.9}°)",
            amp.to_degrees(),
            tilt.to_degrees(),
            a.wrist_tilt_rad.to_degrees()
        );
        assert!((tilt - amp).abs() < 1e-9 && (a.wrist_tilt_rad.abs() - amp).abs() < 1e-12);
        assert!((a.boresight_fixed.norm() - 1.0).abs() < 1e-12);
    }

    // After separation: lander helix along the local vertical.
    let mut t = e.lander_separation_s.ceil();
    while t <= tr.events.touchdown_s {
        let a = tr.boresight_at(t).expect("attitude");
        let s = tr.samples.iter().find(|x| x.t_s >= t).expect("sample");
        let ang = angle(&a.boresight_fixed, &s.r_fixed_m);
        assert!(
            a.antenna == Antenna::LanderHelix && ang < 1e-9,
            "t {t}: {ang}"
        );
        let rot = marsnet_dynamics::frames::rot_z(cfg.body.rotation_rate_rad_s() * t);
        assert!((rot * a.boresight_fixed - a.boresight_inertial).norm() < 1e-12);
        t += 1.0;
    }
    println!("after separation: boresight ∥ local up to < 1e-9 rad at every second");
    assert!(tr.boresight_at(-1.0).is_err());
}
