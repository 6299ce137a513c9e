//! Truth: the closed-form two-body solution (Kepler's equation) and the J2 secular theory.

use marsnet_atmosphere::Vacuum;
use marsnet_dynamics::conics::{Elements, propagate_kepler, state_from_elements};
use marsnet_dynamics::integrator::{Direction, Event, Options, integrate};
use marsnet_dynamics::{Body, CartesianEom, Vehicle};
use marsnet_validation::{Check, Tolerance, verify};
use nalgebra::{Vector3, Vector6};

fn eom(body: Body) -> CartesianEom<'static> {
    CartesianEom {
        body,
        vehicle: Vehicle::ballistic(10.0),
        atmosphere: &Vacuum,
    }
}

/// Mars as a point mass (no J2), for comparison with the two-body solution.
fn point_mass_mars() -> Body {
    Body {
        j2: 0.0,
        ..Body::mars_albert_schaub()
    }
}

fn tight() -> Options<6> {
    let atol = Vector6::new(1e-6, 1e-6, 1e-6, 1e-9, 1e-9, 1e-9);
    Options::new(1e-13, 1.0).with_atol(atol)
}

#[test]
fn analytic_kepler_ellipse_10_revolutions_within_1_m() {
    let body = point_mass_mars();
    let el = Elements {
        a_m: 10_000e3,
        e: 0.3,
        i_rad: 0.6,
        raan_rad: 1.0,
        argp_rad: 0.5,
        nu_rad: 0.3,
    };
    let x0 = state_from_elements(body.mu_m3_s2, &el);
    let period = std::f64::consts::TAU * (el.a_m.powi(3) / body.mu_m3_s2).sqrt();
    let t1 = 10.0 * period + 1234.0; // end away from a whole revolution
    let sol = integrate(&eom(body), 0.0, x0, t1, &tight(), &[], |_| {}).expect("integrates");
    let truth = propagate_kepler(body.mu_m3_s2, &x0, t1);
    let err = (sol.y - truth).fixed_rows::<3>(0).norm();
    println!(
        "analytic Kepler, 10 revolutions: position error {err:.4} m (tolerance 1 m), {} steps",
        sol.steps_accepted
    );
    verify(&[Check {
        test: "analytic_kepler_ellipse_10_revolutions_within_1_m",
        case: "ellipse e = 0.3, 10 revolutions + 1234 s: position error".into(),
        truth: "Kepler's equation (two-body)",
        unit: "m",
        expected: 0.0,
        got: err,
        tolerance: Tolerance::Abs(1.0),
        decimals: 4,
    }]);
}

#[test]
fn analytic_kepler_backward_propagation_within_1_m() {
    let body = point_mass_mars();
    // A hyperbolic approach like the carrier's: back from periapsis for one day.
    let el = Elements {
        a_m: -1_200e3,
        e: 3.9,
        i_rad: 0.4,
        raan_rad: 2.0,
        argp_rad: 1.0,
        nu_rad: 0.0,
    };
    let x0 = state_from_elements(body.mu_m3_s2, &el);
    let sol = integrate(&eom(body), 0.0, x0, -86_400.0, &tight(), &[], |_| {}).expect("integrates");
    let truth = propagate_kepler(body.mu_m3_s2, &x0, -86_400.0);
    let err = (sol.y - truth).fixed_rows::<3>(0).norm();
    println!(
        "analytic Kepler, hyperbola 1 day backward: position error {err:.4} m (tolerance 1 m)"
    );
    verify(&[Check {
        test: "analytic_kepler_backward_propagation_within_1_m",
        case: "hyperbola e = 3.9, 1 day backward from periapsis: position error".into(),
        truth: "Kepler's equation (two-body)",
        unit: "m",
        expected: 0.0,
        got: err,
        tolerance: Tolerance::Abs(1.0),
        decimals: 6,
    }]);
}

/// With J2 only (no drag) the field is axisymmetric: h_z = (r × v)·ẑ is conserved, and the
/// node regresses at the secular rate dΩ/dt = −(3/2) n J2 (R/p)² cos i (Vallado Eq. 9-41).
#[test]
fn analytic_j2_polar_momentum_conserved_and_nodal_regression_within_half_percent() {
    let body = Body::mars_albert_schaub();
    let el = Elements {
        a_m: 3.0 * body.radius_m,
        e: 0.01,
        i_rad: 50f64.to_radians(),
        raan_rad: 0.3,
        argp_rad: 0.2,
        nu_rad: 0.1,
    };
    let x0 = state_from_elements(body.mu_m3_s2, &el);
    let period = std::f64::consts::TAU * (el.a_m.powi(3) / body.mu_m3_s2).sqrt();
    let hz = |y: &Vector6<f64>| y[0] * y[4] - y[1] * y[3];
    let h0 = hz(&x0);
    let node = |_t: f64, y: &Vector6<f64>| y[2];
    let events = [Event {
        name: "ascending node",
        g: &node,
        direction: Direction::Rising,
        terminal: false,
    }];
    let mut worst = 0.0_f64;
    let sol = integrate(
        &eom(body),
        0.0,
        x0,
        60.0 * period,
        &tight(),
        &events,
        |seg| {
            worst = worst.max(((hz(&seg.y_end()) - h0) / h0).abs());
        },
    )
    .expect("integrates");
    println!("J2: max relative change of h_z {worst:.3e} (tolerance 1e-10)");
    let test = "analytic_j2_polar_momentum_conserved_and_nodal_regression_within_half_percent";
    let mut checks = vec![Check {
        test: "analytic_j2_polar_momentum_conserved_and_nodal_regression_within_half_percent",
        case: "largest relative change of h_z over 60 orbits".into(),
        truth: "axisymmetric field (h_z conserved)",
        unit: "",
        expected: 0.0,
        got: worst,
        tolerance: Tolerance::Abs(1e-10),
        decimals: 13,
    }];

    // Least-squares slope of the node longitude at each ascending-node crossing.
    let pts: Vec<(f64, f64)> = sol
        .events
        .iter()
        .map(|h| (h.t, Vector3::new(h.y[0], h.y[1], h.y[2])))
        .scan(None::<f64>, |prev, (t, r)| {
            let mut om = r.y.atan2(r.x);
            if let Some(p) = *prev {
                while om - p > std::f64::consts::PI {
                    om -= std::f64::consts::TAU;
                }
                while om - p < -std::f64::consts::PI {
                    om += std::f64::consts::TAU;
                }
            }
            *prev = Some(om);
            Some((t, om))
        })
        .collect();
    assert!(
        pts.len() >= 50,
        "expected ~60 node crossings, got {}",
        pts.len()
    );
    let n = pts.len() as f64;
    let (st, so) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    let (mt, mo) = (st / n, so / n);
    let (num, den) = pts.iter().fold((0.0, 0.0), |a, p| {
        (a.0 + (p.0 - mt) * (p.1 - mo), a.1 + (p.0 - mt).powi(2))
    });
    let rate = num / den;
    let p = el.a_m * (1.0 - el.e * el.e);
    let mean_motion = (body.mu_m3_s2 / el.a_m.powi(3)).sqrt();
    let expected = -1.5 * mean_motion * body.j2 * (body.radius_m / p).powi(2) * el.i_rad.cos();
    let r = (rate - expected).abs() / expected.abs();
    println!(
        "J2 nodal regression: expected {expected:.6e} rad/s, got {rate:.6e} rad/s, relative difference {r:.2e} (tolerance 5e-3)"
    );
    checks.push(Check {
        test,
        case: "nodal regression rate over 60 orbits".into(),
        truth: "J2 secular theory −(3/2) n J2 (R/p)² cos i",
        unit: "deg/day",
        expected: expected.to_degrees() * 86_400.0,
        got: rate.to_degrees() * 86_400.0,
        tolerance: Tolerance::Rel(5e-3),
        decimals: 6,
    });
    verify(&checks);
}
