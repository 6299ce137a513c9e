//! Truth: the sampled chain itself. LinCov ([`marsnet_tcm::lincov`]) takes the moments of the
//! guidance law the Monte Carlo flies (the joint plans, entry targets, the minimum burn), so on
//! the three Phoenix scenarios as embedded (5000 samples, their seeds) every delivery σ and
//! the mean after the last TCM must agree with the Monte Carlo's within its sampling error.
//!
//! Allowed error, per comparison: 4 standard errors of the Monte Carlo statistic plus 2 % of
//! the LinCov value.
//! * The standard error of a sample σ is σ/2 · √((κ − 1)/N) (delta method on the variance,
//!   κ the sample kurtosis, measured: the delivery after the joint plan is heavy-tailed,
//!   κ up to 5.6), that of a sample mean σ/√N. Four of them keep a false alarm below 1e-4 per
//!   comparison (about 80 here).
//! * 2 %: LinCov's own rule error — its rows move by up to 1.8 % (σLTOF after TCM-2) from a 15-
//!   to a 21-point split of the mixture.

mod common;

use common::{mc_design, quiet, scenario};
use marsnet_tcm::mc;
use marsnet_validation::{Check, Tolerance, verify};

/// σ and its standard error (module docs) of `x`.
fn sigma_and_error(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let m2 = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
    let m4 = x.iter().map(|v| (v - mean).powi(4)).sum::<f64>() / n;
    let sigma = (m2 * n / (n - 1.0)).sqrt();
    let kurtosis = m4 / (m2 * m2);
    (sigma, 0.5 * sigma * ((kurtosis - 1.0) / n).sqrt())
}

#[test]
fn lincov_with_the_monte_carlo_guidance_agrees_within_sampling_error_on_the_three_phoenix_scenarios()
 {
    let mut checks = Vec::new();
    for name in ["phoenix-open", "phoenix-day16", "phoenix-close"] {
        let sc = scenario(name);
        let d = mc_design(&sc);
        let trials: Vec<u64> = (0..sc.mc.samples as u64).collect();
        let run = mc::run(&sc, &d, &trials, &quiet()).expect("mc");
        let last = run.results.tcms.len() - 1;
        for (k, row) in run.results.tcms.iter().enumerate() {
            let l = &row.lincov;
            let column = |i: usize| -> Vec<f64> {
                run.records.iter().map(|s| s.tcms[k].delivery[i]).collect()
            };
            let fpa: Vec<f64> = run.records.iter().map(|s| s.tcms[k].dfpa_deg).collect();
            let mut compare = vec![
                ("sigma B.R", "km", column(0), l.sigma_b_r_km),
                ("sigma B.T", "km", column(1), l.sigma_b_t_km),
                ("sigma LTOF", "s", column(2), l.sigma_ltof_s),
            ];
            if row.lincov_sigma_fpa_valid {
                compare.push(("sigma FPA", "deg", fpa, l.sigma_fpa_deg));
            }
            for (what, unit, x, want) in compare {
                let (got, se) = sigma_and_error(&x);
                let allowed = 4.0 * se + 0.02 * want;
                println!(
                    "{name} {} {what} {unit}: LinCov {want:.5}, Monte Carlo {got:.5} ({:+.2} standard errors, allowed {allowed:.5})",
                    row.name,
                    (got - want) / se
                );
                checks.push(Check {
                    test: "lincov_with_the_monte_carlo_guidance_agrees_within_sampling_error_on_the_three_phoenix_scenarios",
                    case: format!("{name} {} {what}", row.name),
                    truth: "Monte Carlo of the same chain",
                    unit,
                    expected: want,
                    got,
                    tolerance: Tolerance::Abs(allowed),
                    decimals: 4,
                });
            }
            if k == last {
                for (what, i, want) in [
                    ("mean B.R", 0, l.mean_b_r_km),
                    ("mean B.T", 1, l.mean_b_t_km),
                ] {
                    let x = column(i);
                    let got = x.iter().sum::<f64>() / x.len() as f64;
                    let (sigma, _) = sigma_and_error(&x);
                    let allowed = 4.0 * sigma / (x.len() as f64).sqrt() + 0.02 * sigma;
                    println!(
                        "{name} {} {what} km: LinCov {want:.4}, Monte Carlo {got:.4} (allowed {allowed:.4})",
                        row.name
                    );
                    checks.push(Check {
                        test: "lincov_with_the_monte_carlo_guidance_agrees_within_sampling_error_on_the_three_phoenix_scenarios",
                        case: format!("{name} {} {what}", row.name),
                        truth: "Monte Carlo of the same chain",
                        unit: "km",
                        expected: want,
                        got,
                        tolerance: Tolerance::Abs(allowed),
                        decimals: 4,
                    });
                }
            }
        }
    }
    verify(&checks);
}
