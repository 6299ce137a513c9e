//! TCMs 1–3 optimized together with a radially biased TCM-2 aimpoint (`mc.joint_tcm3`,
//! `marsnet_tcm::joint3`) on the PHX Close chain.

mod common;

use common::{injection_miss, mc_design, quiet, scenario};
use marsnet_tcm::chain::Chain;
use marsnet_tcm::mc;
use nalgebra::Vector3;

/// Truth: feasibility of the TCM-1/2 plan in the TCM-1/2/3 problem. The plan of the TCM-1/2
/// joint optimization with TCM-2 aimed exactly at the 500 km bias (and TCM-3 removing it)
/// satisfies the 1/2/3 problem's constraint ĉᵀb₂ ≥ 500 km, so the 1/2/3 optimum can never cost
/// more; and its own b₂ must satisfy the constraint. Checked on 2000 PHX Close injection
/// misses with the real K matrices.
#[test]
fn joint3_plan_never_costs_more_than_the_tcm12_plan_and_keeps_the_bias_phoenix_close() {
    let sc = scenario("phoenix-close");
    assert!(sc.mc.joint_tcm3 && sc.mc.tcm2_radial_bias_km == 500.0);
    let d = mc_design(&sc);
    let chain = Chain::new(&sc, &d).expect("chain");
    let j3 = chain.joint3.expect("joint3 on for Close");
    let mut plain = sc.clone();
    plain.mc.joint_tcm3 = false;
    let chain12 = Chain::new(&plain, &d).expect("chain");
    let j12 = chain12.joint.expect("joint12");
    let o2 = chain12.tcms[1].offset;
    let b_hat = nalgebra::Vector2::new(d.nominal.target.x, d.nominal.target.y).normalize();
    let c = Vector3::new(b_hat.x, b_hat.y, 0.0);
    let k3_inv = (d.m * chain.tcms[2].phi_v)
        .try_inverse()
        .expect("TCM-3 B-plane partials invertible");
    let (mut worst, mut saved, mut tight) = (0.0_f64, 0.0, 0usize);
    for i in 0..2000u64 {
        let miss = injection_miss(&chain, 5, i);
        let p12 = j12.solve(&miss, &o2).expect("joint12");
        let p3 = j3.solve_at_tcm1(&miss, &Vector3::zeros()).expect("joint3");
        // The TCM-1/2 plan as a TCM-1/2/3 plan: TCM-3 then removes the bias (o2 → 0).
        let cost12 = p12.total_m_s + (k3_inv * o2).norm();
        worst = worst.max(p3.total_m_s / cost12 - 1.0);
        saved += cost12 - p3.total_m_s;
        let radial = c.dot(&p3.b2);
        assert!(
            radial >= 500e3 * (1.0 - 1e-9),
            "sample {i}: c.b2 = {radial} m"
        );
        if radial <= 500e3 * (1.0 + 1e-6) {
            tight += 1;
        }
    }
    println!(
        "2000 PHX Close misses: worst (joint3 / joint12) - 1 = {worst:.3e}; mean saving {:.4} m/s; bias active in {tight}",
        saved / 2000.0
    );
    assert!(worst <= 1e-8, "{worst}");
}

/// Truth: Raofi 2007 ("Non-nominal impact", Close): "The result of optimizing TCMs 1, 2, and 3
/// together was a zero net increase to the mission total ΔV requirement for the close case."
/// Checked: ΔV99 with the 500 km TCM-2 bias and TCMs 1–3 optimized together is within 0.5 m/s
/// (5000 samples) of the unbiased TCM-1/2 strategy's; and the bias lowers P(i) after TCM-2.
#[test]
fn paper_close_bias_with_tcm123_optimization_adds_no_net_dv_phoenix_close() {
    let close = scenario("phoenix-close");
    let d = mc_design(&close);
    let trials: Vec<u64> = (0..5000).collect();
    let mut unbiased = close.clone();
    unbiased.mc.tcm2_radial_bias_km = 0.0;
    unbiased.mc.joint_tcm3 = false;
    let a = mc::run(&unbiased, &d, &trials, &quiet()).expect("unbiased");
    let b = mc::run(&close, &d, &trials, &quiet()).expect("biased, TCMs 1-3");
    let (ra, rb) = (&a.results, &b.results);
    println!(
        "Close, no bias, TCM-1/2: dV99 {:.3} m/s, P(TCM-2) {:.4}, NNIP {:.3e}; 500 km bias, TCMs 1-3: dV99 {:.3} m/s, P(TCM-2) {:.4}, NNIP {:.3e}",
        ra.total_dv_m_s.p99,
        ra.tcms[1].impact_probability,
        ra.nnip_total,
        rb.total_dv_m_s.p99,
        rb.tcms[1].impact_probability,
        rb.nnip_total
    );
    assert!(rb.context.joint_tcm3 && !ra.context.joint_tcm3);
    assert!((rb.total_dv_m_s.p99 - ra.total_dv_m_s.p99).abs() <= 0.5);
    assert!(rb.tcms[1].impact_probability < ra.tcms[1].impact_probability);
}
