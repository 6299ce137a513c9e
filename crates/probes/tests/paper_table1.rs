//! Truth: Albert & Schaub, Table 1 (open rows at E-1 day), with the default scenario
//! (Mars-GRAM 2010 nominal atmosphere). Tolerances from 10-target.md: minimum distance within
//! 1 %, maximum distance within 3 %.

mod common;

use marsnet_probes::sweep;
use marsnet_validation::{Check, Tolerance, verify};

/// (Vj cm/s, min km, max km) — Table 1, separation E-1 day.
const TABLE1_E1: [(f64, f64, f64); 8] = [
    (5.0, 5.014, 81.315),
    (10.0, 10.028, 163.926),
    (15.0, 15.042, 249.332),
    (20.0, 20.056, 339.516),
    (25.0, 25.070, 437.490),
    (30.0, 30.083, 548.555),
    (35.0, 35.096, 684.054),
    (40.0, 40.108, 877.297),
];

#[test]
fn paper_table1_e_minus_1_day_min_within_1_percent_max_within_3_percent() {
    let sc = common::cerberus();
    let models = sc.models().expect("models");
    let result = sweep::run(&models, &sc.sweep).expect("sweep runs");
    let mut checks = Vec::new();
    for (vj, min_p, max_p) in TABLE1_E1 {
        let row = result
            .rows
            .iter()
            .find(|r| r.case.vj_cm_s == vj && r.case.separation_days == 1.0)
            .unwrap_or_else(|| panic!("no row for {vj} cm/s at E-1 day"));
        for (what, expected, got, tol) in [
            ("min", min_p, row.min_distance_km, 0.01),
            ("max", max_p, row.max_distance_km, 0.03),
        ] {
            checks.push(Check {
                test: "paper_table1_e_minus_1_day_min_within_1_percent_max_within_3_percent",
                case: format!("{what} distance, {vj} cm/s at E-1 d"),
                truth: "Albert & Schaub Table 1",
                unit: "km",
                expected,
                got,
                tolerance: Tolerance::Rel(tol),
                decimals: 3,
            });
        }
        // The paper's pairing: the cross-track pair is closest, the along-track pair farthest.
        assert_eq!(row.min_pair, ["+h".to_string(), "-h".to_string()]);
        assert_eq!(row.max_pair, ["+theta".to_string(), "-theta".to_string()]);
    }
    verify(&checks);
}

#[test]
fn paper_section3_distances_scale_linearly_with_speed_and_time() {
    // Section III: "a clear linear relationship between jettison speed and the resulting
    // changes in landing location, and a similar linear relationship ... for separation time".
    // The cross-track (minimum) distance is the cleanest measure: check it is proportional to
    // Vj within 1 % and grows monotonically with separation time.
    let sc = common::cerberus();
    let models = sc.models().expect("models");
    let result = sweep::run(&models, &sc.sweep).expect("sweep runs");
    let e1: Vec<_> = result
        .rows
        .iter()
        .filter(|r| r.case.separation_days == 1.0)
        .collect();
    let per_cm_s = e1[0].min_distance_km / e1[0].case.vj_cm_s;
    let mut checks = Vec::new();
    for r in &e1 {
        let expected = per_cm_s * r.case.vj_cm_s;
        let rel = common::rel(r.min_distance_km, expected);
        println!(
            "{} cm/s: min {:.4} km, linear {:.4} km ({:.3}%)",
            r.case.vj_cm_s,
            r.min_distance_km,
            expected,
            100.0 * rel
        );
        checks.push(Check {
            test: "paper_section3_distances_scale_linearly_with_speed_and_time",
            case: format!(
                "min distance, {} cm/s at E-1 d, vs proportional to Vj",
                r.case.vj_cm_s
            ),
            truth: "Albert & Schaub §III (linear in Vj)",
            unit: "km",
            expected,
            got: r.min_distance_km,
            tolerance: Tolerance::Rel(0.01),
            decimals: 3,
        });
    }
    verify(&checks);
    let t10: Vec<_> = result
        .rows
        .iter()
        .filter(|r| r.case.vj_cm_s == 10.0)
        .collect();
    assert!(
        t10.windows(2)
            .all(|w| w[1].min_distance_km > w[0].min_distance_km
                && w[1].max_distance_km > w[0].max_distance_km)
    );
}
