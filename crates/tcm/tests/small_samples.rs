//! `tcm mc` with the fewest samples (issue 20 item 10): `--samples 2`, the allowed minimum,
//! and a shard holding 2 samples (`--samples 8 --shard 4/4`) used to fail with "covariance
//! matrix is not positive semi-definite: most negative eigenvalue 0e0 < -0e0" — the sample
//! covariance of two deliveries is rank 1 and the impact probability took only positive
//! definite ones. Truths:
//! * two samples (PHX Open, Day 16, Close): every statistic is defined, and P(i) of each
//!   B-plane row is the mass of the rank-1 Gaussian through the two deliveries (a 1-D
//!   Gaussian on the line through them, σ the sample σ along it) on the line's chord of the
//!   impact circle (chord ends by bisection, Simpson's rule over the normal density);
//! * a shard of two samples runs, and the four shards merged give the unsharded statistics;
//! * one record (what a shard's own preview may hold): σ's are 0 and each P(i) is the point
//!   mass's, i.e. equal to the sample fraction; its figures can be drawn.

mod common;

use common::scenario;
use marsnet_engine::{Computed, Context, compute};
use marsnet_stats::Shard;
use marsnet_tcm::mc::record::SampleRecord;
use marsnet_tcm::mc::results::{self, McResults};
use marsnet_tcm::scenario::TcmScenario;
use marsnet_tcm::study::Mc;

/// The embedded tcm scenario `name` with `samples` samples.
fn with_samples(name: &str, samples: usize) -> TcmScenario {
    let mut sc = scenario(name);
    sc.mc.samples = samples;
    sc
}

/// `tcm mc` as the engine computes it (design, the trials of `shard`, results).
fn run(sc: &TcmScenario, shard: Shard) -> Computed<Mc> {
    let ctx = Context {
        shard,
        ..Context::quiet(sc)
    };
    compute(&Mc, &ctx).expect("tcm mc")
}

/// Every number of `r` finite (and of its printed report), probabilities in [0, 1], σ's and
/// percentiles ordered.
fn assert_defined(r: &McResults) {
    for t in &r.tcms {
        let d = &t.delivery;
        let numbers = [
            t.dv_m_s.mean,
            t.dv_m_s.sigma,
            t.dv_m_s.p99,
            d.sigma_b_r_km,
            d.sigma_b_t_km,
            d.rho,
            d.sigma_ltof_s,
            d.smaa_km,
            d.smia_km,
            d.theta_deg,
            d.sigma_fpa_deg,
            t.impact_probability,
            t.nnip,
        ];
        assert!(
            numbers.iter().all(|v| v.is_finite()),
            "{}: {numbers:?}",
            t.name
        );
        assert!(t.dv_m_s.sigma >= 0.0 && d.smia_km >= 0.0 && d.smia_km <= d.smaa_km);
        assert!((-1.0..=1.0).contains(&d.rho), "rho {}", d.rho);
        assert!((0.0..=1.0).contains(&t.impact_probability));
    }
    let report = marsnet_tcm::report::mc(r, 0);
    assert!(!report.contains("NaN"), "{report}");
    let total = &r.total_dv_m_s;
    assert!(total.percentiles.windows(2).all(|w| w[0][1] <= w[1][1]));
    assert!(total.p90 <= total.p99 && r.nnip_total.is_finite());
}

/// P that a 1-D Gaussian N(m, σ²) along the unit direction `axis` through `m` (B-plane, about
/// Mars's centre, km) lies inside the circle of `radius`: the chord's ends by bisection on the
/// distance from the centre, then composite Simpson of the normal density over it.
fn line_mass(m: [f64; 2], axis: [f64; 2], sigma: f64, radius: f64) -> f64 {
    let dist = |t: f64| (m[0] + sigma * t * axis[0]).hypot(m[1] + sigma * t * axis[1]);
    let closest = -(m[0] * axis[0] + m[1] * axis[1]) / sigma;
    if dist(closest) >= radius {
        return 0.0;
    }
    // The crossing between `inside` (in the circle) and `outside`, or `outside` if none.
    let end = |inside: f64, outside: f64| {
        if dist(outside) <= radius {
            return outside;
        }
        let (mut a, mut b) = (inside, outside);
        for _ in 0..200 {
            let c = 0.5 * (a + b);
            if dist(c) <= radius { a = c } else { b = c }
        }
        0.5 * (a + b)
    };
    let (lo, hi) = (end(closest, closest - 1e9), end(closest, closest + 1e9));
    let (lo, hi) = (lo.max(-12.0), hi.min(12.0));
    if lo >= hi {
        return 0.0;
    }
    let n = 200_000;
    let h = (hi - lo) / n as f64;
    let phi = |t: f64| (-0.5 * t * t).exp() / std::f64::consts::TAU.sqrt();
    let inner: f64 = (1..n)
        .map(|i| phi(lo + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
        .sum();
    (phi(lo) + inner + phi(hi)) * h / 3.0
}

#[test]
fn tcm_mc_with_two_samples_gives_every_statistic() {
    for name in ["phoenix-open", "phoenix-day16", "phoenix-close"] {
        two_samples(name);
    }
}

/// The checks of [`tcm_mc_with_two_samples_gives_every_statistic`] on scenario `name`.
fn two_samples(name: &str) {
    let sc = with_samples(name, 2);
    let c = run(&sc, Shard::whole());
    let r = &c.results;
    assert_eq!(r.samples, 2);
    assert_defined(r);
    let ctx = &r.context;
    let last = r.tcms.len() - 1;
    for (k, t) in r.tcms.iter().enumerate().take(last) {
        // Two points: the line through them; the sample σ along it is |x₁ − x₀|/√2.
        let [a, b] = [&c.records[0], &c.records[1]].map(|s| {
            let d = s.tcms[k].delivery;
            [ctx.aimpoint_b_r_km + d[0], ctx.aimpoint_b_t_km + d[1]]
        });
        let (dr, dt) = (b[0] - a[0], b[1] - a[1]);
        let len = dr.hypot(dt);
        let mid = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
        let want = line_mass(
            mid,
            [dr / len, dt / len],
            len / 2f64.sqrt(),
            ctx.impact_radius_km,
        );
        println!(
            "{name} {}: |rho| {:.15}, SMIA {:e} km; P expected {want:.6e}, got {:.6e}",
            t.name,
            t.delivery.rho.abs(),
            t.delivery.smia_km,
            t.impact_probability
        );
        assert!(1.0 - t.delivery.rho.abs() <= 1e-12, "{}", t.name);
        assert!(
            t.delivery.smia_km <= 1e-6 * t.delivery.smaa_km,
            "{}",
            t.name
        );
        assert!(
            (t.impact_probability - want).abs() <= 1e-6 * want.min(1.0 - want) + 1e-12,
            "{}: {} vs {want}",
            t.name,
            t.impact_probability
        );
    }
}

#[test]
fn tcm_mc_shard_of_two_samples_runs_and_the_shards_merge_to_the_whole_run() {
    let sc = with_samples("phoenix-open", 8);
    let whole = run(&sc, Shard::whole());
    let mut merged: Vec<SampleRecord> = Vec::new();
    for k in 1..=4 {
        let shard = run(&sc, Shard::new(k, 4).expect("shard"));
        assert_eq!(shard.results.samples, 2, "shard {k}/4");
        assert_defined(&shard.results);
        merged.extend(shard.records);
    }
    merged.sort_by_key(|s| s.sample);
    assert_eq!(merged, whole.records);
    let stats = results::results(&whole.results.context, &merged).expect("merged statistics");
    assert_eq!(stats, whole.results);
    println!(
        "shards 1-4/4 of 8 samples: 2 samples each; merged = unsharded (NNIP total {:.3e})",
        stats.nnip_total
    );
}

#[test]
fn one_record_gives_zero_sigmas_and_point_mass_probabilities() {
    let sc = with_samples("phoenix-open", 3);
    let c = run(&sc, Shard::whole());
    let one = results::results(&c.results.context, &c.records[2..]).expect("one record");
    assert_eq!(one.samples, 1);
    assert_defined(&one);
    for t in &one.tcms {
        println!(
            "{}: P {} (sample fraction {}), sigma dV {}, SMAA {}",
            t.name, t.impact_probability, t.impact_fraction, t.dv_m_s.sigma, t.delivery.smaa_km
        );
        assert_eq!(t.impact_probability, t.impact_fraction, "{}", t.name);
        let d = &t.delivery;
        assert_eq!(
            [t.dv_m_s.sigma, d.sigma_b_r_km, d.smaa_km, d.sigma_fpa_deg],
            [0.0; 4]
        );
    }
    assert_eq!(one.total_dv_m_s.p90, one.total_dv_m_s.p99);
    assert!(results::results(&c.results.context, &[]).is_err());
    // The preview's figures can be drawn from one record.
    let dir = std::env::temp_dir().join(format!("marsnet-small-samples-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let drawn = marsnet_tcm::plots::mc(&dir, &one, &c.records[2..]);
    std::fs::remove_dir_all(&dir).expect("temp dir removed");
    drawn.expect("figures of one record");
}

/// A shard of one sample (`--samples 3 --shard 3/3`) runs: its preview has σ's of 0 and
/// point-mass probabilities.
#[test]
fn tcm_mc_shard_of_one_sample_runs() {
    let c = run(
        &with_samples("phoenix-open", 3),
        Shard::new(3, 3).expect("shard"),
    );
    assert_eq!(c.results.samples, 1);
    assert_defined(&c.results);
}
