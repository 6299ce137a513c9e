//! `tcm` hot paths (20-tcm.md "Performance"): the whole `tcm design` (nominal by differential
//! correction, STMs at every TCM, biased trajectory and its nonlinear removal, FOM; target
//! ≤ 2 s), the 5000-sample linear Monte Carlo with its LinCov on a computed design (target
//! ≤ 1 s), one sample of the chain, and LinCov alone on PHX Open (TCM-1/2 plan) and Close
//! (TCMs 1–3 plan, whose TCM-2 plan is solved per mixture component).

use criterion::{Criterion, criterion_group, criterion_main};
use marsnet_scenario::{Source, load};
use marsnet_stats::ProgressOptions;
use marsnet_tcm::chain::Chain;
use marsnet_tcm::design;
use marsnet_tcm::mc;
use marsnet_tcm::scenario::TcmScenario;
use marsnet_tcm::selection;
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let src = Source::embedded("phoenix-open", "tcm").expect("embedded");
    let sc = load::<TcmScenario>(&src, &[]).expect("loads").scenario;
    c.bench_function("tcm_design_phoenix_open", |b| {
        b.iter(|| selection::run(black_box(&sc)).expect("design"))
    });
    let (eph, launch, arrival) = design::ephemeris(&sc).expect("ephemeris");
    let d =
        design::run_with(&sc, &eph, launch, arrival, design::Scope::MonteCarlo).expect("design");
    let trials: Vec<u64> = (0..5000).collect();
    let quiet = ProgressOptions::default();
    c.bench_function("tcm_mc_5000_samples_with_lincov", |b| {
        b.iter(|| mc::run(&sc, &d, black_box(&trials), &quiet).expect("mc"))
    });
    let chain = Chain::new(&sc, &d).expect("chain");
    let mut i = 0u64;
    c.bench_function("tcm_mc_one_sample", |b| {
        b.iter(|| {
            i += 1;
            mc::sample(&chain, 7, black_box(i)).expect("sample")
        })
    });
    c.bench_function("tcm_lincov_phoenix_open", |b| {
        b.iter(|| marsnet_tcm::lincov::run(black_box(&chain)).expect("lincov"))
    });
    let src = Source::embedded("phoenix-close", "tcm").expect("embedded");
    let close = load::<TcmScenario>(&src, &[]).expect("loads").scenario;
    let (eph, launch, arrival) = design::ephemeris(&close).expect("ephemeris");
    let d_close =
        design::run_with(&close, &eph, launch, arrival, design::Scope::MonteCarlo).expect("design");
    let chain_close = Chain::new(&close, &d_close).expect("chain");
    c.bench_function("tcm_lincov_phoenix_close", |b| {
        b.iter(|| marsnet_tcm::lincov::run(black_box(&chain_close)).expect("lincov"))
    });
}

criterion_group! {
    name = tcm;
    config = Criterion::default().sample_size(10).measurement_time(std::time::Duration::from_secs(5));
    targets = benches
}
criterion_main!(tcm);
