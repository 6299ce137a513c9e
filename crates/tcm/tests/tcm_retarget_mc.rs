//! Landing-site retargeting flown by `tcm mc` (`[mc.retarget]`, Raofi Figs. 9–11).

mod common;

use common::{mc_design, quiet, scenario};
use marsnet_scenario::{Override, Source, load};
use marsnet_tcm::mc;
use marsnet_tcm::scenario::TcmScenario;
use marsnet_validation::{Check, Tolerance, verify};

/// The embedded `name` with the `--set` overrides `sets`.
fn with(name: &str, sets: &[&str]) -> TcmScenario {
    let sets: Vec<Override> = sets.iter().map(|s| s.parse().expect("key=value")).collect();
    load::<TcmScenario>(&Source::embedded(name, "tcm").expect("embedded"), &sets)
        .expect("loads")
        .scenario
}

/// Truth: the nonlinear retargeting of `tcm design` (`marsnet_tcm::retarget`). In the
/// deterministic chain (no errors) nothing is left to correct after TCM-3 (TCM-1/2 remove the
/// bias in B·R, B·T, time; TCM-3's entry targets take the v∞ part that leaves, ~3e-4 m/s, so
/// the minimum burn is 0 here, or TCM-4 would take it too), so
/// TCM-4 sees only the retargeting's deviation −Φ₄ΔV_ret and commands exactly ΔV_ret
/// (K₄⁻¹ M₄ Φ₄ = I): Table 6's deterministic TCM-4 equals |ΔV_ret| of the nonlinear solve.
#[test]
fn deterministic_tcm4_equals_the_nonlinear_retargeting_dv_phoenix_open() {
    let sc = with(
        "phoenix-open",
        &[
            "aimpoint.angle_from=\"site\"",
            "aimpoint.site={lat_deg=65.0, lon_deg=220.0}",
            "mc.retarget={tcm=\"TCM-4\", lat_deg=72.0, lon_deg=240.0}",
            "mc.min_burn_m_s=0.0",
        ],
    );
    let d = mc_design(&sc);
    let rt = d.mc_retarget.as_ref().expect("retargeting computed");
    let run = mc::run(&sc, &d, &[0, 1], &quiet()).expect("mc");
    let det = run.results.tcms[3].dv_m_s.deterministic;
    println!(
        "retarget 65N 220E -> 72N 240E at TCM-4: nonlinear |dV| {:.6} m/s, deterministic TCM-4 {:.6} m/s, linear {:.6}",
        rt.dv_m_s.norm(),
        det,
        rt.linear_dv_m_s.norm()
    );
    let info = run
        .results
        .context
        .retarget
        .as_ref()
        .expect("in the results");
    assert_eq!(info.tcm, "TCM-4");
    assert!((info.lat_deg - 72.0).abs() < 1e-9 && (info.lon_deg - 240.0).abs() < 1e-9);
    verify(&[Check {
        test: "deterministic_tcm4_equals_the_nonlinear_retargeting_dv_phoenix_open",
        case: "deterministic TCM-4 dV with the site retargeted at TCM-4".into(),
        truth: "nonlinear retargeting (tcm design's [[retarget]])",
        unit: "m/s",
        expected: rt.dv_m_s.norm(),
        got: det,
        tolerance: Tolerance::Rel(1e-9),
        decimals: 9,
    }]);
}

/// Truth: Raofi 2007, Fig. 9 text (values withheld): retargeting from the region's south-west
/// to its north-east corner "at TCM-2 costs [little], but as the retargeting is delayed, ΔV
/// cost increases significantly", and "the current ΔV allocation enables a landing site
/// retargeting within a region as late as TCM-3". Checked: ΔV99 rises with every later TCM,
/// by more than 10 m/s from TCM-2 to TCM-5, and stays within 56 m/s up to TCM-3.
#[test]
fn paper_fig9_retargeting_later_costs_more_and_tcm3_fits_56_m_s_phoenix_open() {
    let base = [
        "aimpoint.angle_from=\"site\"",
        "aimpoint.site={lat_deg=65.0, lon_deg=220.0}",
    ];
    let trials: Vec<u64> = (0..5000).collect();
    let mut p99 = Vec::new();
    for tcm in ["TCM-2", "TCM-3", "TCM-4", "TCM-5"] {
        let set = format!("mc.retarget={{tcm=\"{tcm}\", lat_deg=72.0, lon_deg=240.0}}");
        let sc = with("phoenix-open", &[base[0], base[1], &set]);
        let d = mc_design(&sc);
        let r = mc::run(&sc, &d, &trials, &quiet()).expect("mc").results;
        println!(
            "retarget at {tcm}: deterministic {:.3} m/s, total dV99 {:.3} m/s",
            r.context.retarget.as_ref().expect("retarget").dv_m_s,
            r.total_dv_m_s.p99
        );
        p99.push(r.total_dv_m_s.p99);
    }
    assert!(p99.windows(2).all(|w| w[1] > w[0]), "{p99:?}");
    assert!(p99[3] - p99[0] > 10.0, "{p99:?}");
    assert!(p99[1] <= 56.0, "{p99:?}");
}

/// The scenario without `[mc.retarget]` writes no retarget table: the embedded Phoenix
/// scenarios' config.toml is unchanged by the key.
#[test]
fn no_retarget_is_left_out_of_the_resolved_scenario() {
    let sc = scenario("phoenix-open");
    assert!(sc.mc.retarget.is_off());
    let text = serde_json::to_string(&sc).expect("serializes");
    assert!(!text.contains("retarget"), "{text}");
}
