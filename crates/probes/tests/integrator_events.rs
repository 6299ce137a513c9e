//! Truths: time reversibility of the flow, and an independent bisection on the dense output.

mod common;

use marsnet_dynamics::CartesianEom;
use marsnet_dynamics::integrator::{DenseSegment, Direction, Event, integrate};
use marsnet_dynamics::trajectory::{Landing, fly_to_surface_with, propagate_to};
use marsnet_probes::delivery::Delivery;
use marsnet_validation::{Check, Tolerance, verify};
use nalgebra::Vector6;

#[test]
fn reversibility_backward_then_forward_returns_to_entry_within_1_m() {
    let sc = common::cerberus();
    let models = sc.models().expect("models");
    let d = Delivery::new(&models);
    let x_entry = d.entry_state();
    let eom = CartesianEom {
        body: models.body,
        vehicle: models.probe,
        atmosphere: models.atmosphere.as_ref(),
    };
    let tol = models.tolerances;
    let back = propagate_to(&eom, 0.0, x_entry, -86_400.0, &tol).expect("backward");
    let again = propagate_to(&eom, -86_400.0, back, 0.0, &tol).expect("forward");
    let dr = (again - x_entry).fixed_rows::<3>(0).norm();
    let dv = (again - x_entry).fixed_rows::<3>(3).norm();
    println!(
        "E-1 day and back at default tolerances: position {dr:.4} m (tolerance 1 m), velocity {dv:.3e} m/s; carrier at E-1 day is {:.0} km from Mars",
        back.fixed_rows::<3>(0).norm() / 1000.0
    );
    verify(&[Check {
        test: "reversibility_backward_then_forward_returns_to_entry_within_1_m",
        case: "entry → E-1 day → entry at default tolerances: position difference".into(),
        truth: "time reversibility of the flow",
        unit: "m",
        expected: 0.0,
        got: dr,
        tolerance: Tolerance::Abs(1.0),
        decimals: 4,
    }]);
}

#[test]
fn bisection_on_dense_output_agrees_with_impact_event_within_1_ms() {
    let sc = common::cerberus();
    let models = sc.models().expect("models");
    let d = Delivery::new(&models);
    let carrier = d.carrier(-86_400.0).expect("carrier");
    let eom = CartesianEom {
        body: models.body,
        vehicle: models.probe,
        atmosphere: models.atmosphere.as_ref(),
    };
    let mut segments: Vec<DenseSegment<6>> = Vec::new();
    let landing = fly_to_surface_with(
        &eom,
        carrier.t_s,
        carrier.state,
        1e6,
        &models.tolerances,
        |s| segments.push(*s),
    )
    .expect("flies");
    let Landing::Impact { t_s, .. } = landing else {
        panic!("expected an impact, got {landing:?}");
    };
    // Independent root: plain bisection of h(t) on the recorded dense output over the step
    // where h changes sign, to 1e-9 s.
    let r = models.body.radius_m;
    let h = |seg: &DenseSegment<6>, t: f64| seg.eval(t).fixed_rows::<3>(0).norm() - r;
    // The last recorded step ends at the event; take the step as integrated (its full interval).
    let seg = segments.last().expect("steps recorded");
    let (mut a, mut b) = (seg.t_start(), seg.t_end() + 1.0);
    assert!(
        h(seg, a) > 0.0 && h(seg, b) < 0.0,
        "bracket must straddle the surface"
    );
    while b - a > 1e-9 {
        let m = 0.5 * (a + b);
        if h(seg, m) > 0.0 { a = m } else { b = m }
    }
    let dt = (t_s - 0.5 * (a + b)).abs();
    println!(
        "impact event at {t_s:.9} s, bisection on dense output {:.9} s: difference {:.3e} s (tolerance 1e-3 s)",
        0.5 * (a + b),
        dt
    );
    let mut checks = vec![Check {
        test: "bisection_on_dense_output_agrees_with_impact_event_within_1_ms",
        case: "impact time, event − bisection".into(),
        truth: "bisection of the altitude on the dense output (to 1e-9 s)",
        unit: "s",
        expected: 0.0,
        got: t_s - 0.5 * (a + b),
        tolerance: Tolerance::Abs(1e-3),
        decimals: 12,
    }];

    // And independently of the dense output: re-integrate to exactly the event time without
    // events; the altitude there must be within |ḣ|·1 ms of zero.
    let x = propagate_to(&eom, carrier.t_s, carrier.state, t_s, &models.tolerances)
        .expect("re-integrates");
    let rr = x.fixed_rows::<3>(0).into_owned();
    let alt = rr.norm() - r;
    let hdot = rr.dot(&x.fixed_rows::<3>(3)) / rr.norm();
    println!(
        "altitude at the event time by re-integration: {alt:.4} m; |hdot| x 1 ms = {:.4} m",
        hdot.abs() * 1e-3
    );
    checks.push(Check {
        test: "bisection_on_dense_output_agrees_with_impact_event_within_1_ms",
        case:
            "altitude at the event time, re-integrated without events (tolerance: 1 ms of descent)"
                .into(),
        truth: "the surface (altitude 0)",
        unit: "m",
        expected: 0.0,
        got: alt,
        tolerance: Tolerance::Abs(hdot.abs() * 1e-3),
        decimals: 6,
    });
    verify(&checks);
}

#[test]
fn events_are_located_during_backward_integration() {
    // Back-propagating from entry, the 200 km crossing (table top) is found with h rising as
    // integration runs backward.
    let sc = common::cerberus();
    let models = sc.models().expect("models");
    let d = Delivery::new(&models);
    let eom = CartesianEom {
        body: models.body,
        vehicle: models.probe,
        atmosphere: models.atmosphere.as_ref(),
    };
    let r = models.body.radius_m;
    let g = move |_t: f64, y: &Vector6<f64>| y.fixed_rows::<3>(0).norm() - r - 200e3;
    let ev = [Event {
        name: "200 km",
        g: &g,
        direction: Direction::Rising,
        terminal: true,
    }];
    let sol = integrate(
        &eom,
        0.0,
        d.entry_state(),
        -86_400.0,
        &models.tolerances.options(),
        &ev,
        |_| {},
    )
    .expect("integrates");
    let alt = sol.y.fixed_rows::<3>(0).norm() - r;
    println!(
        "backward crossing of 200 km at t = {:.6} s, altitude there {alt:.6} m",
        sol.t
    );
    assert_eq!(sol.terminated_by, Some(0));
    assert!(
        sol.t < 0.0 && sol.t > -120.0,
        "crossing expected within 2 minutes before entry, got {}",
        sol.t
    );
    assert!((alt - 200e3).abs() < 0.01, "event altitude {alt}");
}
