//! Shared set-up for the `marsnet-probes` validation tests.
#![allow(dead_code)]

use marsnet_engine::{Context, compute};
use marsnet_probes::TargetScenario;
use marsnet_probes::mc::TrialRecord;
use marsnet_probes::study::{Mc, McDesign};
use marsnet_scenario::{Source, load};
use marsnet_stats::Shard;

/// The embedded default `target` scenario, loaded as the CLI loads it.
pub fn cerberus() -> TargetScenario {
    let src = Source::embedded("cerberus-network", "target").expect("embedded scenario");
    load::<TargetScenario>(&src, &[]).expect("loads").scenario
}

/// Relative difference |got − expected| / |expected|.
pub fn rel(got: f64, expected: f64) -> f64 {
    (got - expected).abs() / expected.abs()
}

/// `target mc` as the engine runs it, without outputs: the design step for `shard`, then the
/// shard's trials in index order (on the current rayon pool).
pub fn run_mc(sc: &TargetScenario, shard: Shard) -> (McDesign, Vec<TrialRecord>) {
    let ctx = Context {
        shard,
        ..Context::quiet(sc)
    };
    let c = compute(&Mc, &ctx).expect("target mc");
    (c.design, c.records)
}
