//! Truth: Albert & Schaub Sections IV–V (Figs. 3, 4, 6 and the text around Table 2), and
//! finite-difference consistency of the Jacobian.

mod common;

use marsnet_dynamics::sphere::{LatLon, distance_m};
use marsnet_probes::delivery::Delivery;
use marsnet_probes::design;
use marsnet_probes::targeting::{Differencing, Jacobian};
use marsnet_probes::{Models, TargetError, TargetScenario, demo, linearity};
use marsnet_validation::{Check, Tolerance, verify};

/// The set-up of every test here: a scenario and its models.
struct Setup {
    sc: TargetScenario,
    models: Models,
}

impl Setup {
    /// `sc` and its models.
    fn of(sc: TargetScenario) -> Self {
        let models = sc.models().expect("models");
        Self { sc, models }
    }

    /// The embedded default scenario.
    fn cerberus() -> Self {
        Self::of(common::cerberus())
    }

    /// The delivery problem as `target design` runs it (design tolerances).
    fn delivery(&self) -> Delivery<'_> {
        Delivery::new(&self.models)
            .with_tolerances(self.sc.design.tolerances(&self.models.tolerances))
    }
}

#[test]
fn paper_fig3_max_error_within_1_km_of_2_3_km_and_positive_downrange() {
    let s = Setup::cerberus();
    let r = demo::run(&s.delivery(), &s.sc.design).expect("demo");
    assert_eq!(r.cases.len(), 32, "16 targets x 2 carriers");
    println!(
        "Fig. 3: max error expected 2.3 km (paper), got {:.3} km (tolerance 1 km)",
        r.max_error_km
    );
    let test = "paper_fig3_max_error_within_1_km_of_2_3_km_and_positive_downrange";
    let truth = "Albert & Schaub Fig. 3";
    let mut checks = vec![
        Check {
            test: "paper_fig3_max_error_within_1_km_of_2_3_km_and_positive_downrange",
            case: "max targeting error over the 32 cases".into(),
            truth,
            unit: "km",
            expected: 2.3,
            got: r.max_error_km,
            tolerance: Tolerance::Abs(1.0),
            decimals: 3,
        },
        // Paper: the error is positive along downrange for all targets.
        Check {
            test,
            case: "smallest downrange error over the 32 cases".into(),
            truth,
            unit: "km",
            expected: 0.0,
            got: r
                .cases
                .iter()
                .map(|c| c.error_downrange_km)
                .fold(f64::INFINITY, f64::min),
            tolerance: Tolerance::Above,
            decimals: 3,
        },
    ];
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
        checks.push(Check {
            test,
            case: format!("heading {h}°: ‖Vj‖ crossrange / downrange"),
            truth: "Albert & Schaub Fig. 3 (far more ‖Vj‖ crossrange; bound 5×)",
            unit: "",
            expected: 5.0,
            got: v(90.0) / v(0.0),
            tolerance: Tolerance::Above,
            decimals: 2,
        });
    }
    verify(&checks);
}

#[test]
fn paper_fig4_linearity_bounds_and_miss_beyond_6_5_to_7_deg() {
    let s = Setup::cerberus();
    let pts = linearity::run(&s.delivery(), &s.sc.design).expect("linearity");
    let find = |dir: &str, deg: f64| {
        pts.iter()
            .find(|p| p.direction == dir && (p.offset_deg - deg).abs() < 1e-9)
            .expect("point")
    };
    let test = "paper_fig4_linearity_bounds_and_miss_beyond_6_5_to_7_deg";
    let truth = "Albert & Schaub Fig. 4";
    let mut checks = Vec::new();
    for (dir, at1, at3) in [("downrange", 5.0, 50.0), ("crossrange", 10.0, 100.0)] {
        let (e1, e3) = (find(dir, 1.0).error_km, find(dir, 3.0).error_km);
        println!(
            "Fig. 4 {dir}: error at 1 deg {e1:.3} km (paper < {at1}), at 3 deg {e3:.3} km (paper < {at3})"
        );
        // Within 1 deg every point (1 deg included) is below the 1-deg bound.
        let worst_within_1 = pts
            .iter()
            .filter(|p| p.direction == dir && p.offset_deg <= 1.0)
            .map(|p| p.error_km)
            .fold(f64::NEG_INFINITY, f64::max);
        checks.push(Check {
            test: "paper_fig4_linearity_bounds_and_miss_beyond_6_5_to_7_deg",
            case: format!("{dir}: largest error at offsets ≤ 1°"),
            truth,
            unit: "km",
            expected: at1,
            got: worst_within_1,
            tolerance: Tolerance::Below,
            decimals: 3,
        });
        checks.push(Check {
            test,
            case: format!("{dir}: error at 3°"),
            truth,
            unit: "km",
            expected: at3,
            got: e3,
            tolerance: Tolerance::Below,
            decimals: 3,
        });
        let first_miss = pts
            .iter()
            .filter(|p| p.direction == dir && p.missed)
            .map(|p| p.offset_deg)
            .fold(f64::INFINITY, f64::min);
        println!("Fig. 4 {dir}: first miss at {first_miss} deg (paper: about 6.5-7 deg)");
        checks.push(Check {
            test,
            case: format!("{dir}: first offset where the probe misses"),
            truth: "Albert & Schaub Fig. 4 (about 6.5–7°)",
            unit: "deg",
            expected: 6.75,
            got: first_miss,
            tolerance: Tolerance::Abs(0.5),
            decimals: 2,
        });
        checks.push(Check {
            test,
            case: format!("{dir}: misses at offsets below 6°"),
            truth,
            unit: "",
            expected: 0.0,
            got: pts
                .iter()
                .filter(|p| p.direction == dir && p.offset_deg < 6.0 && p.missed)
                .count() as f64,
            tolerance: Tolerance::Abs(0.0),
            decimals: 0,
        });
        // |Vj| grows exactly linearly with the offset (linear targeting).
        let base = find(dir, 1.0).vj_m_s;
        let worst_rel = pts
            .iter()
            .filter(|p| p.direction == dir)
            .map(|p| common::rel(p.vj_m_s, base * p.offset_deg))
            .fold(f64::NEG_INFINITY, f64::max);
        checks.push(Check {
            test,
            case: format!("{dir}: worst relative departure of ‖Vj‖ from offset × ‖Vj‖(1°)"),
            truth: "linear targeting (‖Vj‖ proportional to the offset)",
            unit: "",
            expected: 0.0,
            got: worst_rel,
            tolerance: Tolerance::Abs(0.01),
            decimals: 6,
        });
    }
    verify(&checks);
}

#[test]
fn finite_differences_jacobian_forward_vs_central_within_1_percent_and_linear_in_step() {
    let s = Setup::cerberus();
    let d = s.delivery();
    let carrier = d.carrier(-86_400.0).expect("carrier");
    let fwd = Jacobian::evaluate(&d, &carrier, 1e-4, Differencing::Forward).expect("forward");
    let cen = Jacobian::evaluate(&d, &carrier, 1e-4, Differencing::Central).expect("central");
    let rel = (fwd.matrix - cen.matrix).norm() / cen.matrix.norm();
    println!("J forward vs central (dV 1e-4 m/s): relative difference {rel:.2e} (tolerance 1e-2)");
    println!("J (rad per m/s) = {:.6e}", cen.matrix);
    let test = "finite_differences_jacobian_forward_vs_central_within_1_percent_and_linear_in_step";
    let mut checks = vec![Check {
        test: "finite_differences_jacobian_forward_vs_central_within_1_percent_and_linear_in_step",
        case: "forward vs central differences (dV 1e-4 m/s): relative difference of J".into(),
        truth: "central finite differences",
        unit: "",
        expected: 0.0,
        got: rel,
        tolerance: Tolerance::Abs(1e-2),
        decimals: 6,
    }];
    for step in [1e-5, 1e-3] {
        let j = Jacobian::evaluate(&d, &carrier, step, Differencing::Forward).expect("J");
        for col in 0..3 {
            let a = j.matrix.column(col);
            let b = fwd.matrix.column(col);
            let rel = (a - b).norm() / b.norm();
            println!(
                "column {col}: dV {step:e} vs 1e-4: relative difference {rel:.2e} (tolerance 1e-2)"
            );
            checks.push(Check {
                test,
                case: format!("column {col}, dV {step:e} vs 1e-4 m/s: relative difference"),
                truth: "linearity in the step (forward differences at dV 1e-4 m/s)",
                unit: "",
                expected: 0.0,
                got: rel,
                tolerance: Tolerance::Abs(1e-2),
                decimals: 6,
            });
        }
    }
    verify(&checks);
}

#[test]
fn paper_table2_network_design_text_claims_and_newton_within_10_m() {
    let s = Setup::cerberus();
    let r = design::run(&s.delivery(), &s.sc.design).expect("design");
    let r_m = s.models.body.radius_m;
    println!("pair  t_j d     Vj.r     Vj.th     Vj.h   err+ km  err- km  refined+ m  refined- m");
    let test = "paper_table2_network_design_text_claims_and_newton_within_10_m";
    let truth = "Albert & Schaub §V (text around Table 2)";
    let mut checks = Vec::new();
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
        let pair = &p.name;
        checks.push(Check {
            test: "paper_table2_network_design_text_claims_and_newton_within_10_m",
            case: format!("pair {pair}: jettison time, lower end"),
            truth,
            unit: "d",
            expected: 0.5,
            got: p.jettison_days,
            tolerance: Tolerance::Above,
            decimals: 3,
        });
        checks.push(Check {
            test,
            case: format!("pair {pair}: jettison time, upper end"),
            truth,
            unit: "d",
            expected: 5.0,
            got: p.jettison_days,
            tolerance: Tolerance::Below,
            decimals: 3,
        });
        checks.push(Check {
            test,
            case: format!("pair {pair}: radial component of the unit Vj, absolute"),
            truth,
            unit: "",
            expected: 0.1,
            got: p.vj_hat_rtn[0].abs(),
            tolerance: Tolerance::Below,
            decimals: 4,
        });
        checks.push(Check {
            test,
            case: format!("pair {pair}: larger linear targeting error of the two probes"),
            truth,
            unit: "km",
            expected: 5.0,
            got: p
                .probes
                .iter()
                .map(|x| x.error_km)
                .fold(f64::NEG_INFINITY, f64::max),
            tolerance: Tolerance::Below,
            decimals: 3,
        });
        // Refinement: every probe within 10 m of its target (acceptance), verified here from
        // the reported achieved site rather than trusted.
        for (probe, refined) in p.probes.iter().zip([a, b]) {
            assert!(
                refined.converged,
                "{}: refinement did not converge",
                probe.name
            );
            checks.push(Check {
                test,
                case: format!("probe {}: Newton-refined landing error", probe.name),
                truth: "the probe's target site",
                unit: "m",
                expected: 0.0,
                got: refined.error_m,
                tolerance: Tolerance::Abs(10.0),
                decimals: 3,
            });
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
    checks.push(Check {
        test,
        case: "pair A: along-track component of the unit Vj, absolute (bound: its cross-track one)"
            .into(),
        truth,
        unit: "",
        expected: by("A").vj_hat_rtn[2].abs(),
        got: by("A").vj_hat_rtn[1].abs(),
        tolerance: Tolerance::Above,
        decimals: 4,
    });
    for n in ["B", "C"] {
        checks.push(Check {
            test,
            case: format!("pair {n}: cross-track component of the unit Vj, absolute"),
            truth,
            unit: "",
            expected: 0.9,
            got: by(n).vj_hat_rtn[2].abs(),
            tolerance: Tolerance::Above,
            decimals: 4,
        });
    }
    let worst = |n: &str| by(n).probes.iter().map(|p| p.error_km).fold(0.0, f64::max);
    checks.push(Check {
        test,
        case: "pair A: its larger targeting error (bound: the larger of pairs B and C)".into(),
        truth,
        unit: "km",
        expected: worst("B").max(worst("C")),
        got: worst("A"),
        tolerance: Tolerance::Above,
        decimals: 3,
    });
    // Fig. 6: |Vj| falls as the jettison moves earlier.
    for p in &r.pairs {
        assert!(
            p.curve.windows(2).all(|w| w[1].vj_m_s < w[0].vj_m_s),
            "{}: curve not decreasing",
            p.name
        );
        assert!(p.curve.len() >= 50);
    }
    verify(&checks);
}

#[test]
fn no_root_in_bracket_is_a_typed_error() {
    let mut sc = common::cerberus();
    sc.design.jettison_speed_m_s = 20.0;
    let s = Setup::of(sc);
    let e = design::run(&s.delivery(), &s.sc.design).expect_err("no root at 20 m/s");
    println!("{e}");
    assert!(matches!(e, TargetError::NoRoot { .. }), "{e:?}");
    assert!(e.to_string().contains("does not reach 20 m/s"), "{e}");
}
