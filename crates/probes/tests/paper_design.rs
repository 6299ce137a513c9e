//! Truth: Albert & Schaub Sections IV–V (Figs. 3, 4, 6 and the text around Table 2), and
//! finite-difference consistency of the Jacobian.

mod common;

use marsnet_dynamics::sphere::{LatLon, distance_m};
use marsnet_probes::delivery::Delivery;
use marsnet_probes::design;
use marsnet_probes::targeting::{Differencing, Jacobian};
use marsnet_probes::{Models, TargetError, TargetScenario, demo, linearity};

/// The delivery problem as `target design` runs it (design tolerances).
fn design_delivery<'m>(models: &'m Models, sc: &TargetScenario) -> Delivery<'m> {
    Delivery::new(models).with_tolerances(sc.design.tolerances(&models.tolerances))
}

#[test]
fn paper_fig3_max_error_within_1_km_of_2_3_km_and_positive_downrange() {
    let sc = common::cerberus();
    let models = sc.models().expect("models");
    let r = demo::run(&design_delivery(&models, &sc), &sc.design).expect("demo");
    assert_eq!(r.cases.len(), 32, "16 targets x 2 carriers");
    println!(
        "Fig. 3: max error expected 2.3 km (paper), got {:.3} km (tolerance 1 km)",
        r.max_error_km
    );
    assert!(
        (r.max_error_km - 2.3).abs() <= 1.0,
        "max error {} km",
        r.max_error_km
    );
    for c in &r.cases {
        assert!(
            c.error_downrange_km > 0.0,
            "paper: the error is positive along downrange for all targets; heading {} offset {} deg: {} km",
            c.heading_deg,
            c.offset_angle_deg,
            c.error_downrange_km
        );
    }
    // Paper: crossrange offsets need far more |Vj| than downrange ones.
    for h in [90.0, 0.0] {
        let v = |a: f64| {
            r.cases
                .iter()
                .find(|c| c.heading_deg == h && c.offset_angle_deg == a)
                .map(|c| c.vj_m_s)
                .expect("case")
        };
        println!(
            "heading {h}: |Vj| downrange {:.4} m/s, crossrange {:.4} m/s",
            v(0.0),
            v(90.0)
        );
        assert!(v(90.0) > 5.0 * v(0.0));
    }
}

#[test]
fn paper_fig4_linearity_bounds_and_miss_beyond_6_5_to_7_deg() {
    let sc = common::cerberus();
    let models = sc.models().expect("models");
    let d = design_delivery(&models, &sc);
    let pts = linearity::run(&d, &sc.design).expect("linearity");
    let find = |dir: &str, deg: f64| {
        pts.iter()
            .find(|p| p.direction == dir && (p.offset_deg - deg).abs() < 1e-9)
            .expect("point")
    };
    for (dir, at1, at3) in [("downrange", 5.0, 50.0), ("crossrange", 10.0, 100.0)] {
        let (e1, e3) = (find(dir, 1.0).error_km, find(dir, 3.0).error_km);
        println!(
            "Fig. 4 {dir}: error at 1 deg {e1:.3} km (paper < {at1}), at 3 deg {e3:.3} km (paper < {at3})"
        );
        assert!(
            e1 < at1 && e3 < at3,
            "{dir}: {e1} km at 1 deg, {e3} km at 3 deg"
        );
        // Within 1 deg every point is below the 1-deg bound.
        for p in pts
            .iter()
            .filter(|p| p.direction == dir && p.offset_deg <= 1.0)
        {
            assert!(
                p.error_km < at1,
                "{dir} {} deg: {} km",
                p.offset_deg,
                p.error_km
            );
        }
        let first_miss = pts
            .iter()
            .filter(|p| p.direction == dir && p.missed)
            .map(|p| p.offset_deg)
            .fold(f64::INFINITY, f64::min);
        println!("Fig. 4 {dir}: first miss at {first_miss} deg (paper: about 6.5-7 deg)");
        assert!(
            (6.25..=7.25).contains(&first_miss),
            "{dir}: first miss at {first_miss} deg"
        );
        assert!(
            pts.iter()
                .filter(|p| p.direction == dir && p.offset_deg < 6.0)
                .all(|p| !p.missed)
        );
        // |Vj| grows exactly linearly with the offset (linear targeting).
        let base = find(dir, 1.0).vj_m_s;
        for p in pts.iter().filter(|p| p.direction == dir) {
            let rel = common::rel(p.vj_m_s, base * p.offset_deg);
            assert!(
                rel < 0.01,
                "{dir} {} deg: |Vj| {} not linear",
                p.offset_deg,
                p.vj_m_s
            );
        }
    }
}

#[test]
fn finite_differences_jacobian_forward_vs_central_within_1_percent_and_linear_in_step() {
    let sc = common::cerberus();
    let models = sc.models().expect("models");
    let d = design_delivery(&models, &sc);
    let carrier = d.carrier(-86_400.0).expect("carrier");
    let fwd = Jacobian::evaluate(&d, &carrier, 1e-4, Differencing::Forward).expect("forward");
    let cen = Jacobian::evaluate(&d, &carrier, 1e-4, Differencing::Central).expect("central");
    let rel = (fwd.matrix - cen.matrix).norm() / cen.matrix.norm();
    println!("J forward vs central (dV 1e-4 m/s): relative difference {rel:.2e} (tolerance 1e-2)");
    println!("J (rad per m/s) = {:.6e}", cen.matrix);
    assert!(rel < 1e-2, "forward and central Jacobians differ by {rel}");
    for step in [1e-5, 1e-3] {
        let j = Jacobian::evaluate(&d, &carrier, step, Differencing::Forward).expect("J");
        for col in 0..3 {
            let a = j.matrix.column(col);
            let b = fwd.matrix.column(col);
            let rel = (a - b).norm() / b.norm();
            println!(
                "column {col}: dV {step:e} vs 1e-4: relative difference {rel:.2e} (tolerance 1e-2)"
            );
            assert!(rel < 1e-2, "column {col} not linear in dV: {rel} at {step}");
        }
    }
}

#[test]
fn paper_table2_network_design_text_claims_and_newton_within_10_m() {
    let sc = common::cerberus();
    let models = sc.models().expect("models");
    let d = design_delivery(&models, &sc);
    let r = design::run(&d, &sc.design).expect("design");
    let r_m = models.body.radius_m;
    println!("pair  t_j d     Vj.r     Vj.th     Vj.h   err+ km  err- km  refined+ m  refined- m");
    for p in &r.pairs {
        let (a, b) = (
            p.probes[0].refined.as_ref().expect("refined"),
            p.probes[1].refined.as_ref().expect("refined"),
        );
        println!(
            "{:>4} {:>7.4} {:>8.4} {:>8.4} {:>8.4} {:>8.3} {:>8.3} {:>10.3} {:>10.3}",
            p.name,
            p.jettison_days,
            p.vj_hat_rtn[0],
            p.vj_hat_rtn[1],
            p.vj_hat_rtn[2],
            p.probes[0].error_km,
            p.probes[1].error_km,
            a.error_m,
            b.error_m
        );
        // The root: |Vj| equals the common speed.
        assert!(
            (p.vj_m_s - 0.1).abs() < 1e-6,
            "{}: |Vj| {} at the root",
            p.name,
            p.vj_m_s
        );
        // Paper: jettisons between 0.5 and 5 days, no large radial component, errors within 5 km.
        assert!(
            p.jettison_days > 0.5 && p.jettison_days < 5.0,
            "{}: t_j {}",
            p.name,
            p.jettison_days
        );
        assert!(
            p.vj_hat_rtn[0].abs() < 0.1,
            "{}: radial component {}",
            p.name,
            p.vj_hat_rtn[0]
        );
        assert!(p.probes.iter().all(|x| x.error_km < 5.0));
        // Refinement: every probe within 10 m of its target (acceptance), verified here from
        // the reported achieved site rather than trusted.
        for (probe, refined) in p.probes.iter().zip([a, b]) {
            assert!(
                refined.converged && refined.error_m <= 10.0,
                "{}: refined error {} m",
                probe.name,
                refined.error_m
            );
        }
        // The second probe targets the negated offsets: targets symmetric about the centre.
        let centre = LatLon::from_deg(r.central_lat_deg, r.central_lon_deg);
        let t1 = LatLon::from_deg(p.probes[0].target_lat_deg, p.probes[0].target_lon_deg);
        let t2 = LatLon::from_deg(p.probes[1].target_lat_deg, p.probes[1].target_lon_deg);
        let expected = p.downrange_km.hypot(p.crossrange_km) * 1000.0;
        assert!(
            (distance_m(centre, t1, r_m) - expected).abs() < 1.0
                && (distance_m(centre, t2, r_m) - expected).abs() < 1.0
        );
    }
    let by = |n: &str| r.pairs.iter().find(|p| p.name == n).expect("pair");
    // Paper: A mostly along-track, B and C mostly cross-track; A has the largest error.
    assert!(by("A").vj_hat_rtn[1].abs() > by("A").vj_hat_rtn[2].abs());
    assert!(by("B").vj_hat_rtn[2].abs() > 0.9 && by("C").vj_hat_rtn[2].abs() > 0.9);
    let worst = |n: &str| by(n).probes.iter().map(|p| p.error_km).fold(0.0, f64::max);
    assert!(worst("A") > worst("B") && worst("A") > worst("C"));
    // Fig. 6: |Vj| falls as the jettison moves earlier.
    for p in &r.pairs {
        assert!(
            p.curve.windows(2).all(|w| w[1].vj_m_s < w[0].vj_m_s),
            "{}: curve not decreasing",
            p.name
        );
        assert!(p.curve.len() >= 50);
    }
}

#[test]
fn no_root_in_bracket_is_a_typed_error() {
    let mut sc = common::cerberus();
    sc.design.jettison_speed_m_s = 20.0;
    let models = sc.models().expect("models");
    let d = design_delivery(&models, &sc);
    let e = design::run(&d, &sc.design).expect_err("no root at 20 m/s");
    println!("{e}");
    assert!(matches!(e, TargetError::NoRoot { .. }), "{e:?}");
    assert!(e.to_string().contains("does not reach 20 m/s"), "{e}");
}
