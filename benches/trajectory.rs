//! Hot paths of `marsnet target`: one probe trajectory (spec target ≤ 200 µs on one core),
//! the density lookup inside it, and a whole `target sweep` (52 trajectories + 5 carriers).

use criterion::{Criterion, criterion_group, criterion_main};
use marsnet_atmosphere::{Atmosphere, DensityTable, RangePolicy};
use marsnet_probes::TargetScenario;
use marsnet_probes::delivery::Delivery;
use marsnet_scenario::{Source, load};
use std::hint::black_box;

fn scenario() -> TargetScenario {
    let src = Source::embedded("cerberus-network", "target").expect("embedded");
    load::<TargetScenario>(&src, &[]).expect("loads").scenario
}

fn benches(c: &mut Criterion) {
    let sc = scenario();
    let models = sc.models().expect("models");
    let d = Delivery::new(&models);
    let carrier = d.carrier(-86_400.0).expect("carrier");
    let vj = nalgebra::Vector3::new(0.0, 0.1, 0.0);

    c.bench_function("probe_trajectory_e1_day_to_impact", |b| {
        b.iter(|| {
            d.jettison_rtn(black_box(&carrier), black_box(&vj))
                .expect("flies")
        })
    });

    c.bench_function("carrier_backprop_entry_to_e1_day", |b| {
        b.iter(|| d.carrier(black_box(-86_400.0)).expect("backprop"))
    });

    let table =
        DensityTable::embedded("marsgram2010-nominal", RangePolicy::default()).expect("table");
    c.bench_function("density_lookup_uniform_table", |b| {
        let mut h = 0.0;
        b.iter(|| {
            h = (h + 1234.5) % 200_000.0;
            table.density_kg_m3(black_box(h)).expect("in range")
        })
    });

    let pool = marsnet_stats::thread_pool(1).expect("pool");
    c.bench_function("target_sweep_default_1_thread", |b| {
        b.iter(|| pool.install(|| marsnet_probes::sweep::run(&models, &sc.sweep).expect("sweep")))
    });
}

criterion_group! {
    name = target;
    config = Criterion::default().sample_size(30).measurement_time(std::time::Duration::from_secs(4));
    targets = benches
}
criterion_main!(target);
