//! Truth: two independent formulations of the same dynamics — the inertial Cartesian equations
//! and Albert & Schaub's planet-relative spherical Eqs. 11–13 — must land the same trajectory.

mod common;

use marsnet_dynamics::eom::{planet_relative_from_spherical, spherical_from_planet_relative};
use marsnet_dynamics::integrator::{Direction, Event, Options, integrate};
use marsnet_dynamics::sphere::{LatLon, distance_m};
use marsnet_dynamics::{PlanetRelative, SphericalEom, Vehicle};
use marsnet_probes::delivery::{Delivery, Outcome};
use marsnet_validation::{Check, Tolerance, verify};
use nalgebra::Vector6;

fn spherical_landing(
    eom: &SphericalEom<'_>,
    t0: f64,
    y0: Vector6<f64>,
    radius: f64,
) -> (f64, LatLon) {
    let g = move |_t: f64, y: &Vector6<f64>| y[0] - radius;
    let ev = [Event {
        name: "impact",
        g: &g,
        direction: Direction::Falling,
        terminal: true,
    }];
    let atol = Vector6::new(1e-5, 1e-13, 1e-13, 1e-8, 1e-12, 1e-12);
    let opts = Options::new(1e-12, 1.0)
        .with_atol(atol)
        .with_max_step(600.0);
    let sol = integrate(eom, t0, y0, t0 + 30.0 * 86_400.0, &opts, &ev, |_| {}).expect("integrates");
    assert_eq!(
        sol.terminated_by,
        Some(0),
        "spherical propagation must impact"
    );
    let p = planet_relative_from_spherical(&eom.body, &sol.y);
    (
        sol.t,
        LatLon {
            lat_rad: p.lat_rad,
            lon_rad: p.lon_rad,
        },
    )
}

/// One comparison: the test that makes it, what flies, and from where.
struct Case {
    /// The test function (its harness rows carry this name).
    test: &'static str,
    label: &'static str,
    vehicle: Vehicle,
    t0: f64,
    /// Start from the carrier at `t0` (else from the entry state).
    use_carrier: bool,
}

/// Fly `case` with both formulations and check the landing sites and impact times agree.
fn compare(case: Case) {
    let Case {
        test,
        label,
        vehicle,
        t0,
        use_carrier,
    } = case;
    let mut sc = common::cerberus();
    sc.integrator.rtol = 1e-12;
    sc.integrator.atol_position_m = 1e-5;
    sc.integrator.atol_velocity_m_s = 1e-8;
    sc.probe.beta_kg_m2 = vehicle.beta_kg_m2;
    sc.probe.lift_to_drag = vehicle.lift_to_drag;
    sc.probe.bank_deg = vehicle.bank_rad.to_degrees();
    let models = sc.models().expect("models");
    let d = Delivery::new(&models);
    let x0 = if use_carrier {
        d.carrier(t0).expect("carrier").state
    } else {
        d.entry_state()
    };
    let (tc, site_c) = match d.fly(t0, x0).expect("flies") {
        Outcome::Landed { t_s, site, .. } => (t_s, site),
        o => panic!("{label}: Cartesian propagation must land, got {o:?}"),
    };
    let body = models.body;
    let p0 = PlanetRelative::from_inertial(&body, t0, &x0);
    let eom = SphericalEom {
        body,
        vehicle,
        atmosphere: models.atmosphere.as_ref(),
    };
    let (ts, site_s) = spherical_landing(
        &eom,
        t0,
        spherical_from_planet_relative(&body, &p0),
        body.radius_m,
    );
    let miss = distance_m(site_c, site_s, body.radius_m);
    println!(
        "{label}: Cartesian lands ({:.6}, {:.6}) at {tc:.4} s, spherical ({:.6}, {:.6}) at {ts:.4} s; distance {miss:.6} m (tolerance 10 m)",
        site_c.lat_deg(),
        site_c.lon_deg(),
        site_s.lat_deg(),
        site_s.lon_deg()
    );
    let truth = "the other formulation (Cartesian vs spherical Eqs. 11–13)";
    verify(&[
        Check {
            test,
            case: format!("{label}: distance between the landing sites"),
            truth,
            unit: "m",
            expected: 0.0,
            got: miss,
            tolerance: Tolerance::Abs(10.0),
            decimals: 4,
        },
        Check {
            test,
            case: format!("{label}: impact time, spherical − Cartesian"),
            truth,
            unit: "s",
            expected: 0.0,
            got: ts - tc,
            tolerance: Tolerance::Abs(0.01),
            decimals: 6,
        },
    ]);
}

#[test]
fn formulations_cartesian_vs_spherical_e_minus_1_day_to_impact_within_10_m() {
    compare(Case {
        test: "formulations_cartesian_vs_spherical_e_minus_1_day_to_impact_within_10_m",
        label: "ballistic probe, E-1 day",
        vehicle: Vehicle::ballistic(10.0),
        t0: -86_400.0,
        use_carrier: true,
    });
}

#[test]
fn formulations_cartesian_vs_spherical_lifting_entry_within_10_m() {
    // Lift with a bank angle exercises the L cos σ and L sin σ terms of Eqs. 12b–c.
    let v = Vehicle {
        beta_kg_m2: 130.0,
        lift_to_drag: 0.25,
        bank_rad: 110f64.to_radians(),
    };
    compare(Case {
        test: "formulations_cartesian_vs_spherical_lifting_entry_within_10_m",
        label: "lifting carrier (L/D 0.25, bank 110°), entry to impact",
        vehicle: v,
        t0: 0.0,
        use_carrier: false,
    });
}
