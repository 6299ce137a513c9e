//! Truth: an independent implementation of the same model in Python (SciPy DOP853,
//! rtol 1e-12, integrating one atmosphere-table interval at a time), written without reading
//! marsnet's code: `scripts/crosscheck/sweep_crosscheck.py`, output committed as
//! `scripts/crosscheck/sweep_reference.json` (converged to 3e-4 m against rtol 1e-13).
//!
//! Tolerance 0.5 m on every landing site and every min/max distance: marsnet runs at its
//! default tolerances (rtol 1e-9), whose integration error on these trajectories is up to
//! ~0.3 m (measured: the largest site difference is 0.30 m, for the 3-day coasts; 0.12 m at
//! rtol 1e-10), so 0.5 m leaves margin for that and nothing for a modelling difference (a
//! 1 cm/s jettison error moves a site by ~800 m). The tight-tolerance comparison below checks
//! the same cases to 5 cm.

mod common;

use marsnet_dynamics::sphere::{LatLon, distance_m};
use marsnet_probes::sweep;
use marsnet_validation::{Check, Tolerance, verify};

const REFERENCE: &str = include_str!("../../../scripts/crosscheck/sweep_reference.json");

#[test]
fn crosscheck_python_dop853_all_table1_cases_sites_within_half_metre() {
    compare(Run {
        test: "crosscheck_python_dop853_all_table1_cases_sites_within_half_metre",
        sc: common::cerberus(),
        tol_m: 0.5,
    });
}

#[test]
fn crosscheck_python_dop853_tight_tolerances_sites_within_5_cm() {
    // Both implementations converged (marsnet at rtol 1e-12, the reference at 1e-12 and
    // checked against 1e-13 to 3e-4 m): what is left is the difference of the two models.
    let mut sc = common::cerberus();
    sc.integrator.rtol = 1e-12;
    sc.integrator.atol_position_m = 1e-5;
    sc.integrator.atol_velocity_m_s = 1e-8;
    compare(Run {
        test: "crosscheck_python_dop853_tight_tolerances_sites_within_5_cm",
        sc,
        tol_m: 0.05,
    });
}

/// One comparison with the Python reference: the test making it, marsnet's scenario (its
/// integrator tolerances) and the tolerance on the landing sites.
struct Run {
    /// The test function (its harness rows carry this name).
    test: &'static str,
    sc: marsnet_probes::TargetScenario,
    /// Landing-site tolerance, m (distances are always held to 0.5 m).
    tol_m: f64,
}

fn compare(run: Run) {
    let Run { test, sc, tol_m } = run;
    let reference: serde_json::Value = serde_json::from_str(REFERENCE).expect("reference JSON");
    let models = sc.models().expect("models");
    let result = sweep::run(&models, &sc.sweep).expect("sweep");
    let r_m = models.body.radius_m;
    let cases = reference["cases"].as_array().expect("cases");
    assert_eq!(cases.len(), result.rows.len(), "same set of cases");
    let mut worst_site = 0.0_f64;
    let mut worst_dist = 0.0_f64;
    for c in cases {
        let vj = c["vj_cm_s"].as_f64().expect("vj");
        let sep = c["separation_days"].as_f64().expect("sep");
        let row = result
            .rows
            .iter()
            .find(|r| r.case.vj_cm_s == vj && r.case.separation_days == sep)
            .unwrap_or_else(|| panic!("no marsnet row for {vj} cm/s E-{sep}"));
        for (k, key) in [(0, "min_distance_km"), (1, "max_distance_km")] {
            let expected = c[key].as_f64().expect("distance");
            let got = if k == 0 {
                row.min_distance_km
            } else {
                row.max_distance_km
            };
            let diff_m = (got - expected).abs() * 1000.0;
            if diff_m > worst_dist {
                println!("{vj} cm/s E-{sep} {key}: expected {expected} km got {got} km");
            }
            worst_dist = worst_dist.max(diff_m);
        }
        let probes = c["probes"].as_array().expect("probes");
        for (p, site) in probes.iter().zip(&row.sites) {
            let truth = LatLon::from_deg(
                p["lat_deg"].as_f64().expect("lat"),
                p["lon_deg"].as_f64().expect("lon"),
            );
            let got = LatLon::from_deg(site.lat_deg, site.lon_deg);
            let d = distance_m(truth, got, r_m);
            if d > worst_site {
                println!(
                    "{vj} cm/s E-{sep} probe {}: expected ({}, {}) got ({}, {}), {d} m apart",
                    site.probe,
                    truth.lat_deg(),
                    truth.lon_deg(),
                    site.lat_deg,
                    site.lon_deg
                );
            }
            worst_site = worst_site.max(d);
        }
    }
    let nominal = &reference["nominal"]["from_entry"];
    let t_ref = nominal["impact_time_s"]
        .as_f64()
        .expect("nominal impact time");
    println!(
        "vs Python DOP853: worst landing-site difference {worst_site:.3} m, worst distance difference {worst_dist:.3} m (tolerance {tol_m} m); nominal impact {:.6} s vs {t_ref:.6} s",
        result.nominal.impact_s
    );
    let truth = "independent Python model (SciPy DOP853, scripts/crosscheck/)";
    let n = cases.len();
    verify(&[
        Check {
            test,
            case: format!("worst landing-site difference over {n} cases"),
            truth,
            unit: "m",
            expected: 0.0,
            got: worst_site,
            tolerance: Tolerance::Abs(tol_m),
            decimals: 4,
        },
        Check {
            test,
            case: format!("worst min/max distance difference over {n} cases"),
            truth,
            unit: "m",
            expected: 0.0,
            got: worst_dist,
            tolerance: Tolerance::Abs(0.5),
            decimals: 4,
        },
        Check {
            test,
            case: "nominal impact time from entry".into(),
            truth,
            unit: "s",
            expected: t_ref,
            got: result.nominal.impact_s,
            tolerance: Tolerance::Abs(1e-3),
            decimals: 6,
        },
    ]);
}
