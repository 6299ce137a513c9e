//! The launch vehicle's probability of command shutdown (`injection.pcs`, `marsnet_tcm::shutdown`)
//! in `tcm mc`: the deficit's mapping to the start state, common random numbers across PCS
//! levels, and the paper's open statements on Table 9.

mod common;

use common::{mc_design, quiet, scenario};
use marsnet_tcm::chain::Chain;
use marsnet_tcm::design;
use marsnet_tcm::mc;
use marsnet_tcm::shutdown::EARTH_RADIUS_M;
use marsnet_validation::{Check, Tolerance, verify};

/// Truth: two-body energy, nonlinear. A perigee speed 1 m/s short (C3' = (v_p − 1)² − 2μ/r_p)
/// leaves the start radius r_s at v_s' = √(C3' + 2μ/r_s); the linear factor v_p/v_s of the
/// model must equal (v_s − v_s')/1 m/s within 1e-3. And the deviation per m/s is Φ(t_eval, t0)
/// applied to that speed change along the Earth-relative start velocity.
#[test]
fn deficit_maps_to_the_start_state_by_two_body_energy_phoenix_open() {
    let mut sc = scenario("phoenix-open");
    sc.injection.pcs = 0.99;
    let d = mc_design(&sc);
    let chain = Chain::new(&sc, &d).expect("chain");
    let sh = chain.shutdown.expect("a shutdown model below PCS 100 %");
    let mu = design::mu_m3_s2(&sc)[1];
    let rel = d.start_earth_relative;
    let (r_s, v_s) = (rel.fixed_rows::<3>(0).norm(), rel.fixed_rows::<3>(3).norm());
    let r_p = EARTH_RADIUS_M + sc.injection.perigee_altitude_km * 1e3;
    let v_p = (d.c3_m2_s2 + 2.0 * mu / r_p).sqrt();
    let c3_short = (v_p - 1.0).powi(2) - 2.0 * mu / r_p;
    let v_s_short = (c3_short + 2.0 * mu / r_s).sqrt();
    println!(
        "C3 {:.4} km2/s2, v_p {:.2} m/s, v_s {:.2} m/s: start speed change per perigee m/s {:.6} (model {:.6})",
        d.c3_m2_s2 / 1e6,
        v_p,
        v_s,
        v_s - v_s_short,
        sh.start_per_perigee
    );
    let dv = -(rel.fixed_rows::<3>(3) / v_s) * sh.start_per_perigee;
    let want = d.phi_eval_start.fixed_view::<6, 3>(0, 3) * dv;
    assert!((sh.dx_per_m_s - want).norm() <= 1e-12 * want.norm());
    verify(&[Check {
        test: "deficit_maps_to_the_start_state_by_two_body_energy_phoenix_open",
        case: "start speed change per m/s of perigee deficit".into(),
        truth: "two-body energy, 1 m/s finite deficit",
        unit: "",
        expected: v_s - v_s_short,
        got: sh.start_per_perigee,
        tolerance: Tolerance::Rel(1e-3),
        decimals: 5,
    }]);
}

/// Truth: the sampling design (common random numbers) and the binomial law. At PCS 95 % the
/// samples whose stage shut down on command are bit for bit those of the PCS 100 % run; the
/// depleted fraction is within 4σ of 5 % (binomial, 5000 samples); every depleted sample has a
/// positive deficit and different maneuvers.
#[test]
fn pcs_draws_leave_the_other_draws_alone_and_deplete_one_minus_pcs_phoenix_open() {
    let full = scenario("phoenix-open");
    let mut low = full.clone();
    low.injection.pcs = 0.95;
    let d = mc_design(&full);
    let trials: Vec<u64> = (0..5000).collect();
    let a = mc::run(&full, &d, &trials, &quiet()).expect("mc 100 %");
    let b = mc::run(&low, &d, &trials, &quiet()).expect("mc 95 %");
    assert!(a.chain.shutdown.is_none());
    let mut depleted = 0usize;
    for (x, y) in a.records.iter().zip(&b.records) {
        assert_eq!(x.injection_deficit_m_s, 0.0);
        if y.injection_deficit_m_s == 0.0 {
            assert_eq!(x, y, "sample {}", x.sample);
        } else {
            depleted += 1;
            assert!(y.injection_deficit_m_s > 0.0);
            assert_ne!(x.tcms, y.tcms);
        }
    }
    let n = trials.len() as f64;
    let sigma = (0.05 * 0.95 / n).sqrt();
    let frac = depleted as f64 / n;
    println!(
        "PCS 95 %: {depleted} of 5000 depleted ({frac:.4}; expected 0.05 +/- {:.4} at 4 sigma); mean deficit {:.2} m/s",
        4.0 * sigma,
        b.results.launch_vehicle.mean_deficit_m_s
    );
    assert!((frac - 0.05).abs() <= 4.0 * sigma);
    assert_eq!(b.results.launch_vehicle.depleted_samples, depleted);
}

/// Truth: Raofi 2007, Table 9 text (the values are withheld): "Although the 99% ΔV requirement
/// for a 99% PCS remains below the 56 m/s ΔV allocation, for a 95% PCS, it well exceeds the
/// allocation", and ΔV grows as PCS falls. Checked: ΔV99 rises monotonically from PCS 100 % to
/// 95 %, stays within 56 m/s at 99 % and exceeds it by more than 5 m/s at 95 %.
#[test]
fn paper_table9_statements_hold_for_pcs_100_to_95_percent_phoenix_open() {
    let base = scenario("phoenix-open");
    let d = mc_design(&base);
    let trials: Vec<u64> = (0..5000).collect();
    let mut p99 = Vec::new();
    for pcs in [1.0, 0.997, 0.99, 0.95] {
        let mut sc = base.clone();
        sc.injection.pcs = pcs;
        let r = mc::run(&sc, &d, &trials, &quiet()).expect("mc").results;
        println!(
            "PCS {:.1} %: total dV p90 {:.2}, p95 {:.2}, p99 {:.2} m/s; within 56 m/s {:.4}",
            100.0 * pcs,
            r.total_dv_m_s.p90,
            r.total_dv_m_s.p95,
            r.total_dv_m_s.p99,
            r.total_dv_m_s.within_allocation
        );
        p99.push(r.total_dv_m_s.p99);
    }
    assert!(p99.windows(2).all(|w| w[1] >= w[0]), "{p99:?}");
    assert!(p99[2] <= 56.0, "99 % PCS: {}", p99[2]);
    assert!(p99[3] > 61.0, "95 % PCS: {}", p99[3]);
}
