//! Truth: Raofi, Phoenix 2007 flight path control. (1) Table 4 / trajectory list — launch C3
//! of the Open, Day 16 and Close trajectories. (2) Table 5 — impact probability of the biased
//! injection aimpoint under the Table 4 1σ B-plane ellipse. Here from a patched-conic Lambert arc between
//! VSOP87 Earth at launch and VSOP87 Mars at arrival (the first guess that `tcm design` will
//! refine with n-body differential correction), Type 2 (transfer angle > 180°, as the paper's
//! "180° transfer angle occurs at L + 14…27 days" implies).
//!
//! Tolerance 3 % (spec acceptance for C3). Launch and arrival are taken at 00:00 UTC of the
//! paper's dates (times of day are not given); the paper's C3 are for the launch-period
//! design, so a patched conic is expected to be close but not exact.

use marsnet_dynamics::ephemeris::frames::ecliptic_to_icrf;
use marsnet_dynamics::ephemeris::{Body, Ephemeris, Vsop87Ephemeris};
use marsnet_dynamics::lambert::{TransferType, c3_dla_rla, lambert_type};
use marsnet_dynamics::time::{parse_utc, tdb_seconds_j2000};
use marsnet_stats::gaussian_disc_probability;
use marsnet_validation::{Check, Tolerance, verify};
use nalgebra::{Matrix2, Vector2, Vector3};

const MU_SUN: f64 = 1.327_124_400_18e20;

/// Launch C3, DLA, RLA and the arrival v∞ of a Lambert arc, per trajectory.
fn lambert_arcs() -> Vec<(&'static str, f64, f64, f64)> {
    let e = Vsop87Ephemeris::new();
    let pole = ecliptic_to_icrf(&Vector3::z());
    [
        (
            "Open",
            "2007-08-03T00:00:00 UTC",
            "2008-05-26T00:00:00 UTC",
            29.1,
        ),
        (
            "Day 16",
            "2007-08-18T00:00:00 UTC",
            "2008-06-05T00:00:00 UTC",
            24.1,
        ),
        (
            "Close",
            "2007-08-24T00:00:00 UTC",
            "2008-06-05T00:00:00 UTC",
            26.9,
        ),
    ]
    .iter()
    .map(|&(name, launch, arrival, c3_paper)| {
        let t1 = tdb_seconds_j2000(parse_utc(launch).expect("date"));
        let t2 = tdb_seconds_j2000(parse_utc(arrival).expect("date"));
        let earth = e.state_icrf(Body::Earth, t1).expect("earth");
        let mars = e.state_icrf(Body::Mars, t2).expect("mars");
        let r1 = Vector3::new(earth[0], earth[1], earth[2]);
        let r2 = Vector3::new(mars[0], mars[1], mars[2]);
        let sol =
            lambert_type(&r1, &r2, t2 - t1, MU_SUN, TransferType::Type2, &pole).expect("lambert");
        let v_inf_dep = sol.v1_m_s - Vector3::new(earth[3], earth[4], earth[5]);
        let v_inf_arr = sol.v2_m_s - Vector3::new(mars[3], mars[4], mars[5]);
        (
            name,
            c3_paper,
            c3_dla_rla(&v_inf_dep).0 / 1e6,
            v_inf_arr.norm(),
        )
    })
    .collect()
}

/// Table 5 (spacecraft): the probability mass of the 2-D Gaussian of Table 4 (semi-axes and
/// orientation from T̂ toward R̂), centred at the biased aimpoint, inside the impact circle
/// B_imp = r √(1 + 2μ/(r v∞²)) at r = 3497.2 km (100 km altitude), with v∞ of the Lambert arc.
/// Tolerance 3 % (spec acceptance).
#[test]
fn paper_table5_biased_aimpoint_impact_probability_within_3_percent() {
    let mu_mars = 4.282_837e13;
    let r = 3_497_200.0;
    let table = [
        // (B·T, B·R) km, SMAA km, SMIA km, θ deg, P
        (
            (-74_400.0, -430_000.0),
            562_070.0,
            84_970.0,
            59.0_f64,
            0.7994e-4,
        ),
        (
            (-63_700.0, -390_000.0),
            615_846.0,
            96_596.0,
            56.1,
            0.8001e-4,
        ),
        (
            (-153_100.0, -430_000.0),
            677_572.0,
            102_272.0,
            51.3,
            0.8005e-4,
        ),
    ];
    let mut checks = Vec::new();
    for ((name, _, _, vinf), ((bt, br), a, b, th, p_paper)) in lambert_arcs().into_iter().zip(table)
    {
        let b_imp = r * (1.0 + 2.0 * mu_mars / (r * vinf * vinf)).sqrt();
        let (s, c) = th.to_radians().sin_cos();
        let rot = Matrix2::new(c, -s, s, c);
        let cov = rot * Matrix2::new(a * a * 1e6, 0.0, 0.0, b * b * 1e6) * rot.transpose();
        let p = gaussian_disc_probability(
            &Vector2::new(bt * 1e3, br * 1e3),
            &cov,
            &Vector2::zeros(),
            b_imp,
        )
        .expect("p");
        let rel = (p - p_paper).abs() / p_paper;
        println!(
            "{name}: impact radius {:.1} km (v_inf {:.3} km/s); P expected {p_paper:.4e}, got {p:.4e} ({:.2} %)",
            b_imp / 1e3,
            vinf / 1e3,
            100.0 * rel
        );
        checks.push(Check {
            test: "paper_table5_biased_aimpoint_impact_probability_within_3_percent",
            case: format!("{name}: impact probability, Lambert v∞"),
            truth: "Raofi Table 5",
            unit: "",
            expected: p_paper,
            got: p,
            tolerance: Tolerance::Rel(0.03),
            decimals: 8,
        });
    }
    verify(&checks);
}

#[test]
fn paper_phoenix_lambert_c3_within_3_percent() {
    let mut checks = Vec::new();
    for (name, c3_paper, c3_km, vinf) in lambert_arcs() {
        let rel = (c3_km - c3_paper).abs() / c3_paper;
        println!(
            "{name}: C3 expected {c3_paper} km2/s2, got {c3_km:.2} ({:.2} %); v_inf at Mars {:.3} km/s",
            100.0 * rel,
            vinf / 1000.0
        );
        checks.push(Check {
            test: "paper_phoenix_lambert_c3_within_3_percent",
            case: format!("{name}: C3 of the VSOP87 Lambert arc"),
            truth: "Raofi Table 4",
            unit: "km²/s²",
            expected: c3_paper,
            got: c3_km,
            tolerance: Tolerance::Rel(0.03),
            decimals: 2,
        });
    }
    verify(&checks);
}
