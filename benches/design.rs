//! `target design` hot paths: one Jacobian (4 propagations at the design tolerances) and the
//! whole default design (Fig. 6 curves at 60 jettison times per pair, root solves, Newton
//! refinement, Figs. 3–4). Spec target: the whole design ≤ 5 s wall on 2 cores.

use criterion::{Criterion, criterion_group, criterion_main};
use marsnet_probes::TargetScenario;
use marsnet_probes::delivery::Delivery;
use marsnet_probes::targeting::Jacobian;
use marsnet_scenario::{Source, load};
use std::hint::black_box;

/// A rayon pool of `threads` worker threads.
fn pool(threads: usize) -> rayon::ThreadPool {
    marsnet_stats::thread_pool(threads).expect("pool")
}

fn benches(c: &mut Criterion) {
    let src = Source::embedded("cerberus-network", "target").expect("embedded");
    let sc = load::<TargetScenario>(&src, &[]).expect("loads").scenario;
    let models = sc.models().expect("models");
    let d = Delivery::new(&models).with_tolerances(sc.design.tolerances(&models.tolerances));
    let carrier = d.carrier(-86_400.0).expect("carrier");
    let pool1 = pool(1);
    c.bench_function("jacobian_forward_e1_day_1_thread", |b| {
        b.iter(|| {
            pool1.install(|| {
                Jacobian::evaluate(&d, black_box(&carrier), 1e-4, sc.design.differencing)
                    .expect("J")
            })
        })
    });
    let pool2 = pool(2);
    c.bench_function("target_design_default_2_threads", |b| {
        b.iter(|| {
            pool2.install(|| {
                marsnet_probes::design_report::report(&models, &sc.design).expect("design")
            })
        })
    });
}

criterion_group! {
    name = design;
    config = Criterion::default().sample_size(10).measurement_time(std::time::Duration::from_secs(5));
    targets = benches
}
criterion_main!(design);
