//! What the tcm integration tests share: the embedded scenarios, quiet progress, the Monte
//! Carlo scope design of a scenario, and a rayon pool of a given size.
#![allow(dead_code)]

use marsnet_scenario::{Source, load};
use marsnet_stats::ProgressOptions;
use marsnet_tcm::design::{self, TcmDesign};
use marsnet_tcm::scenario::TcmScenario;

/// The embedded tcm scenario `name` (`phoenix-open`, …).
pub fn scenario(name: &str) -> TcmScenario {
    load::<TcmScenario>(&Source::embedded(name, "tcm").expect("embedded"), &[])
        .expect("loads")
        .scenario
}

/// No progress bar.
pub fn quiet() -> ProgressOptions {
    ProgressOptions {
        enabled: false,
        label: String::new(),
    }
}

/// The design of `sc` for the Monte Carlo (`design::Scope::MonteCarlo`), on the scenario's
/// ephemeris, launch and arrival, with its `[mc.retarget]` (as `tcm mc` designs it).
pub fn mc_design(sc: &TcmScenario) -> TcmDesign {
    let (eph, launch, arrival) = design::ephemeris(sc).expect("ephemeris");
    let mut d =
        design::run_with(sc, &eph, launch, arrival, design::Scope::MonteCarlo).expect("design");
    d.mc_retarget = marsnet_tcm::retarget::mc_case(sc, &eph, &d).expect("mc retarget");
    d
}

/// PHX Open with the two nonlinear parts of the chain switched off (the TCM-1/TCM-2 joint
/// optimization and the minimum-burn threshold), so that the chain is linear and LinCov's
/// moments are exact.
pub fn linear_open() -> TcmScenario {
    let mut sc = scenario("phoenix-open");
    sc.mc.joint_tcm12 = false;
    sc.mc.min_burn_m_s = 0.0;
    sc
}

/// `f` run on a rayon pool of `threads` worker threads.
pub fn on_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    marsnet_stats::thread_pool(threads)
        .expect("pool")
        .install(f)
}

/// The target-space miss seen at TCM-1 of injection sample `i` of stream seed `seed` (the bias
/// included, no OD error): the injection draws of the chain's own first three normals.
pub fn injection_miss(
    chain: &marsnet_tcm::chain::Chain,
    seed: u64,
    i: u64,
) -> nalgebra::Vector3<f64> {
    let mut s = marsnet_stats::TrialStream::new(seed, i);
    let z = [
        s.standard_normal(),
        s.standard_normal(),
        s.standard_normal(),
        0.0,
        0.0,
        0.0,
    ];
    chain.m * chain.injection(z)
}
