//! Truth: an independent solution of the TCM-1 longitude retargeting in Python
//! (`scripts/crosscheck/retarget_crosscheck.py`, output committed as
//! `scripts/crosscheck/retarget_reference.json`), written without reading marsnet's code: DE421
//! n-body with Mars J2, its own nominal and biased injection, a full ballistic EDL flight for
//! every landing point, and |ΔV1| + |ΔV2| minimized over both burns by sequential convex
//! programming with the entry epoch free (KKT residual ≤ 5e-6, a second start within 1e-5 m/s).
//!
//! Compared: marsnet's deterministic chain of `tcm mc` with `[mc.retarget]` (the joint TCM-1/2
//! split of bias removal and retargeting, B-plane evaluation at E−8 h, as the study files
//! fly it) against the reference optimum, PHX Open and Close at Δλ = −93, −46.5, 0, +46.5,
//! +93°, and the asymmetry ΔV(+Δλ) − ΔV(−Δλ).
//!
//! Tolerance 0.1 m/s on each sum and each asymmetry: the two nominals differ by ~1.5 km in the
//! aimpoint and 1.3 km in the landing site (0.012 m/s at 0° for Open, 0.006 for Close), and
//! marsnet's chain splits the retargeting linearly (a first-order model about the nominal:
//! the second-order part of a ~10 m/s pair of burns is of the order of 0.1 m/s, as the
//! difference between the linear and nonlinear single-impulse retargeting at Open −93°,
//! 0.12 m/s, shows).

mod common;

use common::mc_design;
use marsnet_scenario::{Override, Source, load};
use marsnet_tcm::chain::Chain;
use marsnet_tcm::scenario::TcmScenario;
use marsnet_validation::{Check, Tolerance, verify};

const REFERENCE: &str = include_str!("../../../scripts/crosscheck/retarget_reference.json");

/// marsnet's deterministic |ΔV1| + |ΔV2| for the site moved by `delta_lon_deg` at TCM-1, on
/// the embedded `name` with the `--set` overrides `extra`.
fn marsnet_pair(name: &str, extra: &[&str], delta_lon_deg: f64) -> f64 {
    let mut sets = vec!["trajectory.bplane_eval_before_entry_h=8.0".to_string()];
    if delta_lon_deg != 0.0 {
        sets.push(format!(
            "mc.retarget={{tcm=\"TCM-1\", delta_lon_deg={delta_lon_deg}}}"
        ));
    }
    sets.extend(extra.iter().map(|s| (*s).to_string()));
    let sets: Vec<Override> = sets.iter().map(|s| s.parse().expect("key=value")).collect();
    let sc = load::<TcmScenario>(&Source::embedded(name, "tcm").expect("embedded"), &sets)
        .expect("loads")
        .scenario;
    let d = mc_design(&sc);
    let chain = Chain::new(&sc, &d).expect("chain");
    let mut out = Vec::new();
    chain.run(None, 0.0, &mut out).expect("deterministic chain");
    out[0].dv_m_s.norm() + out[1].dv_m_s.norm()
}

/// A comparison with the reference, 0.1 m/s; a test sets `test`, [`compare`] the rest.
const BASE: Check = Check {
    test: "",
    case: String::new(),
    truth: "independent nonlinear optimum (SciPy, DE421 n-body)",
    unit: "m/s",
    expected: f64::NAN,
    got: f64::NAN,
    tolerance: Tolerance::Abs(0.1),
    decimals: 4,
};

/// The checks of `test` (a [`BASE`] with its test name): the five points and the two
/// asymmetries of scenario `name`.
fn compare(test: &Check, name: &str, extra: &[&str]) -> Vec<Check> {
    let reference: serde_json::Value = serde_json::from_str(REFERENCE).expect("reference JSON");
    let points = &reference["scenarios"][name]["points"];
    let check = |case: String, expected: f64, got: f64| Check {
        case,
        expected,
        got,
        ..test.clone()
    };
    let mut checks = Vec::new();
    let mut sums = std::collections::BTreeMap::new();
    for (key, delta) in [
        ("-93", -93.0),
        ("-46.5", -46.5),
        ("0", 0.0),
        ("46.5", 46.5),
        ("93", 93.0),
    ] {
        let want = points[key]["dv1_plus_dv2_m_s"]
            .as_f64()
            .expect("reference sum");
        let got = marsnet_pair(name, extra, delta);
        println!("{name} {delta:+} deg: reference |dV1| + |dV2| {want:.4} m/s, marsnet {got:.4}");
        sums.insert(key, (want, got));
        checks.push(check(
            format!("{name} TCM-1 + TCM-2 dV, site moved {delta:+} deg in longitude"),
            want,
            got,
        ));
    }
    for (east, west) in [("93", "-93"), ("46.5", "-46.5")] {
        let ((we, ge), (ww, gw)) = (sums[east], sums[west]);
        println!(
            "{name} asymmetry dV(+{east}) - dV(-{east}): reference {:+.4} m/s, marsnet {:+.4}",
            we - ww,
            ge - gw
        );
        checks.push(check(
            format!("{name} asymmetry dV(+{east} deg) - dV(-{east} deg)"),
            we - ww,
            ge - gw,
        ));
    }
    checks
}

#[test]
fn crosscheck_python_retarget_longitude_tcm12_dv_within_0_1_m_s_phoenix_open() {
    verify(&compare(
        &Check {
            test: "crosscheck_python_retarget_longitude_tcm12_dv_within_0_1_m_s_phoenix_open",
            ..BASE
        },
        "phoenix-open",
        &[],
    ));
}

/// The reference solves the TCM-1/TCM-2 pair without TCM-3 and without TCM-2's radial bias,
/// so Close is compared with both switched off.
#[test]
fn crosscheck_python_retarget_longitude_tcm12_dv_within_0_1_m_s_phoenix_close() {
    verify(&compare(
        &Check {
            test: "crosscheck_python_retarget_longitude_tcm12_dv_within_0_1_m_s_phoenix_close",
            ..BASE
        },
        "phoenix-close",
        &["mc.joint_tcm3=false", "mc.tcm2_radial_bias_km=0.0"],
    ));
}
