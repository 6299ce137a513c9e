//! What the link integration tests share: quiet progress, a rayon pool of a given size and
//! the finite-difference range-rate truth of the Doppler tests ([`doppler`]).
#![allow(dead_code)]

pub mod doppler;

use marsnet_stats::ProgressOptions;

/// No progress bar.
pub fn quiet() -> ProgressOptions {
    ProgressOptions::default()
}

/// `f` run on a rayon pool of 1 and then of 2 worker threads.
pub fn on_1_and_2_threads<T: Send>(f: impl Fn() -> T + Sync) -> (T, T) {
    let on = |threads| {
        marsnet_stats::thread_pool(threads)
            .expect("pool")
            .install(&f)
    };
    (on(1), on(2))
}
