//! `target mc` hot paths: one trial (atmosphere profile, 3 back-propagations, 6 flights) and a
//! 500-trial run on 2 threads (the study's design step — models, network design, set-up,
//! nominal network — then its trials, as the engine runs them, without writing outputs). The
//! whole default run (5000 trials) is timed in the README with `/usr/bin/time` (spec target
//! ≤ 5 s wall on 2 cores).

use criterion::{Criterion, criterion_group, criterion_main};
use marsnet_dynamics::sphere::LatLon;
use marsnet_engine::{Context, Run, Study};
use marsnet_probes::TargetScenario;
use marsnet_probes::delivery::Delivery;
use marsnet_probes::mc::{McSetup, trial_record};
use marsnet_probes::study::Mc;
use marsnet_scenario::{Source, load};
use marsnet_stats::{ProgressOptions, run_trials, thread_pool};
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let src = Source::embedded("cerberus-network", "target").expect("embedded");
    let mut sc = load::<TargetScenario>(&src, &[]).expect("loads").scenario;
    let models = sc.models().expect("models");
    let d = Delivery::new(&models).with_tolerances(sc.design.tolerances(&models.tolerances));
    let design = marsnet_probes::design::run(&d, &sc.design).expect("design");
    let setup = McSetup::new(sc.models().expect("models"), &design, &sc.mc).expect("setup");
    let nominal: Vec<LatLon> = setup
        .fly(&marsnet_probes::mc::Draws::nominal(setup.probes.len()))
        .unwrap_or_else(|_| panic!("nominal network"));
    let mut k = 0u64;
    c.bench_function("mc_one_trial_ensemble", |b| {
        b.iter(|| {
            k += 1;
            trial_record(&setup, &nominal, &setup.draws(1, black_box(k)), k)
        })
    });
    sc.mc.trials = 500;
    let quiet = ProgressOptions::default();
    let pool = thread_pool(2).expect("pool");
    c.bench_function("mc_500_trials_2_threads_including_design", |b| {
        b.iter(|| {
            pool.install(|| {
                let design = Mc.design(&Context::quiet(&sc)).expect("design");
                let run = Run::<Mc> {
                    scenario: &sc,
                    design: &design,
                };
                run_trials(&(0..500).collect::<Vec<u64>>(), &quiet, |i| {
                    Mc.trial(run, sc.mc.seed, i)
                })
                .expect("mc")
            })
        })
    });
}

criterion_group! {
    name = mc;
    config = Criterion::default().sample_size(10).measurement_time(std::time::Duration::from_secs(8));
    targets = benches
}
criterion_main!(mc);
