//! Carrier recoil from unbalanced pairs (beyond the paper; its "future study").
//! Truths: momentum conservation makes a balanced pair (equal and opposite V_j) recoil-free;
//! the chronologically first pair cannot feel any recoil; a light carrier feels a lot.

mod common;

use marsnet_dynamics::sphere::{LatLon, distance_m};
use marsnet_stats::Shard;
use marsnet_validation::{Check, Tolerance, verify};

fn sites(sc: &marsnet_probes::TargetScenario) -> (Vec<String>, Vec<Vec<[f64; 2]>>) {
    let (design, records) = common::run_mc(sc, Shard::whole());
    (
        design.probes.clone(),
        records.iter().map(|r| r.sites_deg.clone()).collect(),
    )
}

fn worst_shift_m(a: &[Vec<[f64; 2]>], b: &[Vec<[f64; 2]>], probe: usize) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            distance_m(
                LatLon::from_deg(x[probe][0], x[probe][1]),
                LatLon::from_deg(y[probe][0], y[probe][1]),
                3_397_200.0,
            )
        })
        .fold(0.0, f64::max)
}

#[test]
fn recoil_balanced_pairs_change_nothing_and_first_pair_is_untouched() {
    let mut sc = common::cerberus();
    sc.mc.trials = 8;
    sc.mc.vj_uniform_fraction = 0.0; // balanced pairs: V_j+ = −V_j−
    let (probes, off) = sites(&sc);
    sc.mc.carrier_recoil = true;
    let (_, on) = sites(&sc);
    // Forward coasting between jettisons instead of independent back-propagations changes
    // the carrier path only by integration error (~0.1 m per leg at the default tolerances).
    let mut checks = Vec::new();
    for (k, name) in probes.iter().enumerate() {
        let d = worst_shift_m(&off, &on, k);
        println!(
            "balanced pairs, probe {name}: largest site shift with recoil on {d:.3} m (tolerance 0.5 m)"
        );
        checks.push(Check {
            test: "recoil_balanced_pairs_change_nothing_and_first_pair_is_untouched",
            case: format!("balanced pairs, probe {name}: largest site shift with recoil on"),
            truth: "momentum conservation (a balanced pair does not recoil)",
            unit: "m",
            expected: 0.0,
            got: d,
            tolerance: Tolerance::Abs(0.5),
            decimals: 3,
        });
    }
    verify(&checks);
}

#[test]
fn recoil_unbalanced_light_carrier_moves_later_pairs_only() {
    let mut sc = common::cerberus();
    sc.mc.trials = 8;
    let (probes, off) = sites(&sc);
    sc.mc.carrier_recoil = true;
    sc.mc.carrier_mass_kg = 100.0; // 6 probes of 12 kg: a very light carrier
    let (_, light) = sites(&sc);
    sc.mc.carrier_mass_kg = 3000.0;
    let (_, heavy) = sites(&sc);
    // Pair B (E-3.13 d) leaves first: its probes see no recoil at all.
    let test = "recoil_unbalanced_light_carrier_moves_later_pairs_only";
    let mut checks = Vec::new();
    for name in ["B", "-B"] {
        let k = probes.iter().position(|p| p == name).expect("probe");
        checks.push(Check {
            test: "recoil_unbalanced_light_carrier_moves_later_pairs_only",
            case: format!("probe {name} (first pair), 100 kg carrier: largest site shift"),
            truth: "causality (the first pair leaves before any recoil)",
            unit: "m",
            expected: 0.0,
            got: worst_shift_m(&off, &light, k),
            tolerance: Tolerance::Abs(0.0),
            decimals: 3,
        });
    }
    for name in ["A", "-A", "C", "-C"] {
        let k = probes.iter().position(|p| p == name).expect("probe");
        let (l, h) = (
            worst_shift_m(&off, &light, k),
            worst_shift_m(&off, &heavy, k),
        );
        println!(
            "probe {name}: largest site shift from recoil: {l:.1} m (100 kg carrier), {h:.2} m (3000 kg carrier)"
        );
        checks.push(Check {
            test,
            case: format!("probe {name}, 100 kg carrier: largest site shift"),
            truth: "momentum conservation (a light carrier recoils)",
            unit: "m",
            expected: 50.0,
            got: l,
            tolerance: Tolerance::Above,
            decimals: 1,
        });
        checks.push(Check {
            test,
            case: format!(
                "probe {name}, 3000 kg carrier: largest site shift (bound: 1/5 of the 100 kg one)"
            ),
            truth: "momentum conservation (recoil shrinks with carrier mass)",
            unit: "m",
            expected: l / 5.0,
            got: h,
            tolerance: Tolerance::Below,
            decimals: 2,
        });
    }
    verify(&checks);
}
