//! Truth: the determinism contract (00-product.md) — each trial's draws depend only on
//! (seed, trial index), so results cannot depend on thread count or sharding.

mod common;

use marsnet_probes::mc;
use marsnet_stats::{Shard, thread_pool};

#[test]
fn determinism_threads_and_shards_give_identical_records_and_results() {
    let mut sc = common::cerberus();
    sc.mc.trials = 24;
    let run_with = |threads: usize, shard: Shard| {
        thread_pool(threads)
            .expect("pool")
            .install(|| common::run_mc(&sc, shard))
    };
    let (one_design, one) = run_with(1, Shard::whole());
    let (_, two) = run_with(2, Shard::whole());
    assert_eq!(one, two, "records differ between 1 and 2 threads");
    let mut merged = Vec::new();
    for k in 1..=4 {
        let (_, part) = run_with(2, Shard { index: k, count: 4 });
        assert!(part.iter().all(|r| r.trial % 4 == (k as u64 - 1)));
        merged.extend(part);
    }
    merged.sort_by_key(|r| r.trial);
    assert_eq!(one, merged, "4 shards merged differ from the whole run");
    let a = mc::results(&one_design.nominal, &one);
    let b = mc::results(&one_design.nominal, &merged);
    assert_eq!(a, b);
    println!(
        "24 trials: ok {}, center error mean {:.4} km, shape error mean {:.4} km — identical for 1/2 threads and 4 shards",
        a.counts.ok,
        a.center_error_km.map(|s| s.mean).unwrap_or(f64::NAN),
        a.shape_error_km.map(|s| s.mean).unwrap_or(f64::NAN)
    );
}

#[test]
fn nominal_trial_has_zero_errors_and_records_round_trip_exactly() {
    let mut sc = common::cerberus();
    sc.mc.trials = 6;
    let (design, records) = common::run_mc(&sc, Shard::whole());
    // An undispersed trial reproduces the nominal network: ε_c = ε_s = 0.
    let mut zero = sc.clone();
    zero.mc.fpa_3sigma_deg = 0.0;
    zero.mc.speed_3sigma_m_s = 0.0;
    zero.mc.beta_uniform_fraction = 0.0;
    zero.mc.vj_uniform_fraction = 0.0;
    zero.mc.atmosphere = marsnet_probes::scenario::AtmosphereDispersion::None;
    zero.mc.trials = 2;
    let (_, z) = common::run_mc(&zero, Shard::whole());
    for r in &z {
        assert_eq!(
            r.center_error_km, 0.0,
            "undispersed trial must have zero center error"
        );
        assert_eq!(
            r.shape_error_km, 0.0,
            "undispersed trial must have zero shape error"
        );
    }
    // A shard's records travel as MessagePack (records.msgpack): every bit comes back.
    let bytes = rmp_serde::to_vec(&records).expect("encodes");
    let back: Vec<mc::TrialRecord> = rmp_serde::from_slice(&bytes).expect("decodes");
    assert_eq!(back.len(), records.len());
    for (a, b) in records.iter().zip(&back) {
        // NaN != NaN, so compare through the CSV text of each and the bits.
        assert_eq!(
            mc::record::to_csv(&design.probes, std::slice::from_ref(a)),
            mc::record::to_csv(&design.probes, std::slice::from_ref(b))
        );
        assert_eq!(a.center_error_km.to_bits(), b.center_error_km.to_bits());
        assert_eq!(a.sites_deg, b.sites_deg);
    }
}
