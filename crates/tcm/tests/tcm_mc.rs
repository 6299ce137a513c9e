//! Truths for `tcm mc` (20-tcm.md acceptance):
//! * LinCov and Monte Carlo delivery σ's agree within 3 % at 5000 samples;
//! * same seed: identical records for any thread count and for shards concatenated;
//! * the TCM-1/TCM-2 joint optimization never spends more than correcting fully at TCM-1 on
//!   the chain's own samples.

mod common;

use common::{injection_miss, linear_open, mc_design, on_threads, quiet, scenario};
use marsnet_scenario::{Source, load};
use marsnet_stats::Shard;
use marsnet_tcm::chain::Chain;
use marsnet_tcm::design;
use marsnet_tcm::mc;
use marsnet_tcm::scenario::{Targets, TcmScenario};
use marsnet_validation::{Check, Tolerance, verify};

#[test]
fn lincov_and_monte_carlo_delivery_sigmas_agree_within_3_percent() {
    // The two nonlinear parts of the chain switched off (the TCM-1/TCM-2 joint optimization and
    // the minimum-burn threshold): LinCov's moments are exact for the linear chain.
    let sc = linear_open();
    let d = mc_design(&sc);
    let trials: Vec<u64> = (0..5000).collect();
    let t = std::time::Instant::now();
    let run = mc::run(&sc, &d, &trials, &quiet()).expect("mc");
    println!("5000 samples in {:.3?}", t.elapsed());
    let test = Check {
        test: "lincov_and_monte_carlo_delivery_sigmas_agree_within_3_percent",
        ..LINCOV
    };
    verify(&lincov_checks(&test, &run.results.tcms, ""));
}

/// A Monte Carlo delivery σ within 3 % of its LinCov value; a test sets `test`, and
/// [`lincov_checks`] the case and values.
const LINCOV: Check = Check {
    test: "",
    case: String::new(),
    truth: "LinCov",
    unit: "",
    expected: f64::NAN,
    got: f64::NAN,
    tolerance: Tolerance::Rel(0.03),
    decimals: 5,
};

/// The [`LINCOV`] checks of `test` (a [`LINCOV`] with its test name): every delivery σ of
/// `rows` and its LinCov value (both printed), case `<TCM><label> <what>`.
fn lincov_checks(
    test: &Check,
    rows: &[marsnet_tcm::mc::results::TcmStats],
    label: &str,
) -> Vec<Check> {
    let mut out = Vec::new();
    for row in rows {
        let (m, l) = (&row.delivery, &row.lincov);
        for (what, unit, got, want) in [
            ("sigma B.R", "km", m.sigma_b_r_km, l.sigma_b_r_km),
            ("sigma B.T", "km", m.sigma_b_t_km, l.sigma_b_t_km),
            ("sigma LTOF", "s", m.sigma_ltof_s, l.sigma_ltof_s),
            ("sigma FPA", "deg", m.sigma_fpa_deg, l.sigma_fpa_deg),
        ] {
            println!(
                "{}{label} {what} {unit}: LinCov {want:.5}, Monte Carlo {got:.5} ({:+.2} %)",
                row.name,
                100.0 * (got / want - 1.0)
            );
            out.push(Check {
                case: format!("{}{label} {what}", row.name),
                unit,
                expected: want,
                got,
                ..test.clone()
            });
        }
    }
    out
}

#[test]
fn same_seed_identical_for_1_and_2_threads_and_for_4_shards_concatenated() {
    let sc = scenario("phoenix-open");
    let d = mc_design(&sc);
    let trials: Vec<u64> = (0..2000).collect();
    let run = || mc::run(&sc, &d, &trials, &quiet()).expect("mc");
    let (one, two) = (on_threads(1, run), on_threads(2, run));
    assert_eq!(one.records, two.records);
    assert_eq!(one.results, two.results);
    let mut sharded = Vec::new();
    for k in 0..4 {
        let shard = Shard::new(k + 1, 4).expect("shard");
        sharded.extend(
            mc::run(&sc, &d, &shard.trials(2000), &quiet())
                .expect("shard run")
                .records,
        );
    }
    sharded.sort_by_key(|r| r.sample);
    assert_eq!(sharded, one.records);
    let merged = mc::results::results(&one.results.context, &sharded).expect("stats");
    assert_eq!(merged, one.results);
    println!(
        "2000 samples: identical records and statistics for 1 and 2 threads and 4 shards; total dV99 {:.4} m/s",
        one.results.total_dv_m_s.p99
    );
}

/// Property (spec acceptance): on the chain's own injection misses, the joint TCM-1/TCM-2
/// solution never costs more than correcting fully at TCM-1.
#[test]
fn property_joint_tcm12_never_worse_than_full_correction_at_tcm1_on_phoenix_misses() {
    let sc = scenario("phoenix-open");
    let d = mc_design(&sc);
    let chain = Chain::new(&sc, &d).expect("chain");
    let joint = chain.joint.expect("joint on by default");
    let k1_inv = chain.tcms[0].k.try_inverse().expect("K1");
    let o2 = chain.tcms[1].offset;
    let mut worst: f64 = 0.0;
    let mut saved = 0.0;
    for i in 0..5000u64 {
        let miss = injection_miss(&chain, 99, i);
        let full = (k1_inv * (miss - o2)).norm();
        let sol = joint.solve(&miss, &o2).expect("solves");
        worst = worst.max(sol.total_m_s / full);
        saved += 1.0 - sol.total_m_s / full;
    }
    println!(
        "5000 PHX Open injection misses: worst (|dV1| + |dV2|) / |full TCM-1| = {worst:.12}, mean saving {:.1} %",
        100.0 * saved / 5000.0
    );
    assert!(worst <= 1.0 + 1e-12, "{worst}");
}

/// Truth: two-body geometry. At fixed |B|, cos γ_E = B v∞/(r_E v_E) makes γ_E move with v∞
/// (0.077°/(m/s) for PHX Open), so B-plane targets leave a γ_E dispersion from the v∞ that
/// earlier TCMs changed; entry targets (|B| following v∞) remove it. Checked: with entry
/// targets for TCM-3…6 the σγ after TCM-6 equals, within 15 %, the part of the B-plane-targets
/// σγ that the B-plane miss alone explains, σ(B̂·δB)·dγ/d|B| — the v∞ part is gone — and is
/// less than half of the B-plane-targets σγ. (With entry targets the B-plane miss itself
/// grows: |B| now absorbs the v∞ dispersion.)
#[test]
fn entry_targets_hold_the_entry_fpa_that_bplane_targets_leave_to_vinf() {
    // The B-plane/time law for every TCM (the study file) against the default (entry
    // conditions for TCM-3…6, the embedded phoenix-open scenario).
    let plain = load::<TcmScenario>(
        &Source::from_path(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../configs/studies/phoenix-open-bplane-targets.toml"
        )))
        .expect("study file"),
        &[],
    )
    .expect("loads")
    .scenario;
    let study = scenario("phoenix-open");
    assert!(plain.tcms.iter().all(|t| t.targets == Targets::Three));
    assert!(study.tcms[2..].iter().all(|t| t.targets == Targets::Entry));
    let trials: Vec<u64> = (0..5000).collect();
    let mut sigmas = Vec::new();
    for sc in [&plain, &study] {
        let d = mc_design(sc);
        let run = mc::run(sc, &d, &trials, &quiet()).expect("mc");
        let last = run.results.tcms.last().expect("tcm");
        // B-plane-only mapping: dγ/d|B| = (v∞/(r_E v_E)) / |sin γ_E| (rad per m).
        let (v, r) = (d.vinf_arrival_m_s, d.r_entry_m);
        let mu = design::mu_m3_s2(sc)[2];
        let v_e = (v * v + 2.0 * mu / r).sqrt();
        let dgdb = v / (r * v_e) / d.entry_fpa_rad.sin().abs();
        let bhat = nalgebra::Vector2::new(d.nominal.target.x, d.nominal.target.y).normalize();
        let k = run.results.tcms.len() - 1;
        let proj: Vec<f64> = run
            .records
            .iter()
            .map(|s| 1e3 * (bhat.x * s.tcms[k].delivery[0] + bhat.y * s.tcms[k].delivery[1]))
            .collect();
        let m = proj.iter().sum::<f64>() / proj.len() as f64;
        let sb =
            (proj.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (proj.len() - 1) as f64).sqrt();
        let b_only = (sb * dgdb).to_degrees();
        println!(
            "{}: sigma FPA after {}: {:.4} deg; B-plane-only mapping {:.4} deg; NNIP total {:.3e}",
            if std::ptr::eq(sc, &plain) {
                "B-plane targets"
            } else {
                "entry targets"
            },
            last.name,
            last.delivery.sigma_fpa_deg,
            b_only,
            run.results.nnip_total
        );
        sigmas.push((last.delivery.sigma_fpa_deg, b_only));
    }
    let (plain_s, plain_b) = sigmas[0];
    let (entry_s, _) = sigmas[1];
    assert!(entry_s < 0.5 * plain_s, "{entry_s} vs {plain_s}");
    verify(&[Check {
        test: "entry_targets_hold_the_entry_fpa_that_bplane_targets_leave_to_vinf",
        case: "sigma FPA after TCM-6 with entry targets".into(),
        truth: "B-plane-only part of the B-plane-targets sigma FPA (two-body geometry)",
        unit: "deg",
        expected: plain_b,
        got: entry_s,
        tolerance: Tolerance::Rel(0.15),
        decimals: 4,
    }]);
}

/// Truth: the ellipse model itself. A 6 × 6 injection covariance at the start state that is
/// the ellipse model's covariance mapped back through Φ(t_eval, t0)⁻¹ must reproduce the
/// ellipse model's FOM, σLTOF, biased-aimpoint impact probability and every LinCov row; and a
/// chain with 6 × 6 OD state covariances (RTN) for TCM-3…6 must still agree with its LinCov
/// within 3 % (5000 samples, the nonlinear joint optimization and minimum burn off), σFPA included.
#[test]
fn covariance_inputs_reproduce_the_ellipse_model_and_agree_with_lincov() {
    use marsnet_tcm::covariance::{CovarianceFrame, StateCovariance};
    let sc = linear_open();
    let d = mc_design(&sc);
    let phi1 = d.tcms[0].phi_to_eval.fixed_view::<6, 3>(0, 3).into_owned();
    let p_x = phi1 * d.fom.p_v * phi1.transpose();
    let inv = d.phi_eval_start.try_inverse().expect("invertible STM");
    let mut p0 = inv * p_x * inv.transpose();
    p0 = (p0 + p0.transpose()) * 0.5;
    let as_rows = |m: &nalgebra::Matrix6<f64>, floor: [f64; 2]| -> Vec<Vec<f64>> {
        (0..6)
            .map(|i| {
                (0..6)
                    .map(|j| {
                        m[(i, j)] / 1e6
                            + if i == j {
                                floor[usize::from(i >= 3)]
                            } else {
                                0.0
                            }
                    })
                    .collect()
            })
            .collect()
    };
    let mut alt = sc.clone();
    alt.injection.covariance = Some(StateCovariance {
        frame: CovarianceFrame::Eme2000,
        // A floor of (1 m)² and (1 µm/s)² keeps the rank-3 matrix PSD after the round trip.
        matrix_km_km_s: as_rows(&p0, [1e-6, 1e-18]),
    });
    let d2 = mc_design(&alt);
    println!(
        "FOM: ellipse {:.6} m/s, covariance {:.6}; sigma LTOF {:.3} vs {:.3} s; impact probability {:.6e} vs {:.6e}",
        d.fom.fom_m_s,
        d2.fom.fom_m_s,
        d.fom.sigma_ltof_s,
        d2.fom.sigma_ltof_s,
        d.bias.impact_probability,
        d2.bias.impact_probability
    );
    let same = |case: String, unit, expected, got, decimals| Check {
        test: "covariance_inputs_reproduce_the_ellipse_model_and_agree_with_lincov",
        case,
        truth: "the ellipse model",
        unit,
        expected,
        got,
        tolerance: Tolerance::Rel(1e-6),
        decimals,
    };
    let mut checks = vec![
        same("FOM".into(), "m/s", d.fom.fom_m_s, d2.fom.fom_m_s, 6),
        same(
            "sigma LTOF".into(),
            "s",
            d.fom.sigma_ltof_s,
            d2.fom.sigma_ltof_s,
            3,
        ),
        same(
            "impact probability of the biased aimpoint".into(),
            "",
            d.bias.impact_probability,
            d2.bias.impact_probability,
            8,
        ),
    ];
    let l1 = marsnet_tcm::lincov::run(&Chain::new(&sc, &d).expect("chain")).expect("lincov");
    let l2 = marsnet_tcm::lincov::run(&Chain::new(&alt, &d2).expect("chain")).expect("lincov");
    for (k, (a, b)) in l1.iter().zip(&l2).enumerate() {
        let rows = [
            ("sigma B.R", "km", 1e3),
            ("sigma B.T", "km", 1e3),
            ("sigma LTOF", "s", 1.0),
        ];
        for (i, (what, unit, per_unit)) in rows.into_iter().enumerate() {
            checks.push(same(
                format!("LinCov row {} {what}", k + 1),
                unit,
                a.cov[(i, i)].sqrt() / per_unit,
                b.cov[(i, i)].sqrt() / per_unit,
                3,
            ));
        }
    }

    // OD state covariances for the approach TCMs: 2 km / 2 km / 1 km and 1 mm/s per axis, RTN.
    for t in alt.tcms.iter_mut().skip(2) {
        let mut m = nalgebra::Matrix6::<f64>::zeros();
        for (i, s) in [2.0, 2.0, 1.0, 1e-6, 1e-6, 1e-6].into_iter().enumerate() {
            m[(i, i)] = s * s * 1e6;
        }
        t.od.covariance = Some(StateCovariance {
            frame: CovarianceFrame::Rtn,
            matrix_km_km_s: as_rows(&m, [0.0, 0.0]),
        });
    }
    let trials: Vec<u64> = (0..5000).collect();
    let run = mc::run(&alt, &d2, &trials, &quiet()).expect("mc");
    let test = Check {
        test: "covariance_inputs_reproduce_the_ellipse_model_and_agree_with_lincov",
        ..LINCOV
    };
    checks.extend(lincov_checks(
        &test,
        &run.results.tcms[2..],
        " (OD state covariance)",
    ));
    verify(&checks);
}
