//! Truths: Albert & Schaub Section VI — the delivered network stays "well within the assumed
//! requirement of placing probes between 10 and 200 km apart", and its errors are dominated by
//! whole-network shifts (center error) rather than shape distortions — plus a regression
//! reference from the full default run, checked at a tolerance set by sampling error.

mod common;

use marsnet_probes::mc;
use marsnet_stats::Shard;
use marsnet_validation::{Check, Tolerance, verify};

/// Full default run (`marsnet target mc`, 5000 trials, seed 1): mean and σ (= 3σ/3) of the
/// center and shape errors, km.
const FULL_CENTER_MEAN_KM: f64 = 5.950;
const FULL_CENTER_SIGMA_KM: f64 = 13.505 / 3.0;
const FULL_SHAPE_MEAN_KM: f64 = 2.727;
const FULL_SHAPE_SIGMA_KM: f64 = 2.814 / 3.0;
const FULL_TRIALS: f64 = 5000.0;

#[test]
fn paper_section6_reduced_run_network_within_10_to_200_km_and_means_within_sampling_error() {
    let mut sc = common::cerberus();
    let n = 300;
    sc.mc.trials = n;
    let (design, records) = common::run_mc(&sc, Shard::whole());
    let r = mc::results(&design.nominal, &records);
    assert_eq!(r.counts.ok, n, "every trial lands: {:?}", r.not_ok);
    let (minsep, maxsep) = (
        r.min_separation_km.expect("stats"),
        r.max_separation_km.expect("stats"),
    );
    println!(
        "separations over {n} trials: min {:.2} km, max {:.2} km (paper requirement 10-200 km)",
        minsep.min, maxsep.max
    );
    let test =
        "paper_section6_reduced_run_network_within_10_to_200_km_and_means_within_sampling_error";
    let truth = "Albert & Schaub §VI (probes 10–200 km apart)";
    let mut checks = vec![
        Check {
            test: "paper_section6_reduced_run_network_within_10_to_200_km_and_means_within_sampling_error",
            case: format!("smallest probe separation over {n} trials"),
            truth,
            unit: "km",
            expected: 10.0,
            got: minsep.min,
            tolerance: Tolerance::Above,
            decimals: 2,
        },
        Check {
            test,
            case: format!("largest probe separation over {n} trials"),
            truth,
            unit: "km",
            expected: 200.0,
            got: maxsep.max,
            tolerance: Tolerance::Below,
            decimals: 2,
        },
    ];
    let (c, s) = (
        r.center_error_km.expect("stats"),
        r.shape_error_km.expect("stats"),
    );
    // Paper: dispersions shift the network as a whole; the shape error stays small.
    checks.push(Check {
        test,
        case: format!("mean shape error over {n} trials (bound: the mean center error)"),
        truth: "Albert & Schaub §VI (shape error below center error)",
        unit: "km",
        expected: c.mean,
        got: s.mean,
        tolerance: Tolerance::Below,
        decimals: 3,
    });
    // The first n trials are a subset of the full run's 5000: the standard error of their mean
    // about the full mean is σ √(1/n − 1/N). Tolerance: 4 standard errors.
    for (label, got, mean, sigma) in [
        ("center", c.mean, FULL_CENTER_MEAN_KM, FULL_CENTER_SIGMA_KM),
        ("shape", s.mean, FULL_SHAPE_MEAN_KM, FULL_SHAPE_SIGMA_KM),
    ] {
        let se = sigma * (1.0 / n as f64 - 1.0 / FULL_TRIALS).sqrt();
        println!(
            "{label} error mean: full run {mean:.3} km, {n} trials {got:.3} km, 4 SE = {:.3} km",
            4.0 * se
        );
        checks.push(Check {
            test,
            case: format!("mean {label} error, first {n} trials (tolerance 4 standard errors)"),
            truth: "full default run (5000 trials, seed 1)",
            unit: "km",
            expected: mean,
            got,
            tolerance: Tolerance::Abs(4.0 * se),
            decimals: 3,
        });
    }
    verify(&checks);
}
