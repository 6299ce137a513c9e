//! The parallel Monte Carlo runner: trials, shards and progress.
//!
//! # Reproducibility contract
//!
//! A trial is identified only by its index `t: u64`. The trial closure builds
//! its own random stream from `(seed, t)` with
//! [`TrialStream::new`](crate::TrialStream::new) (or one
//! [`TrialStream::substream`](crate::TrialStream::substream) per dispersion
//! source), so each trial's result
//! is a pure function of `(seed, t)` and the inputs captured by the closure.
//! Hence [`run_trials`] needs no seed and returns the same results for any
//! thread count, any scheduling, and any split into shards:
//!
//! * [`run_trials`] returns results in the order of the given trial list;
//! * on failure it returns the error of the failing trial with the lowest
//!   trial index `t` (ties — a repeated index — broken by position in the
//!   list), also independent of scheduling. Trials with a higher index than
//!   a failure already seen may be skipped.
//!
//! Aggregate statistics should then be computed from the ordered results (or
//! merged in a fixed order), never accumulated in completion order; see the
//! [`accumulator`](crate::accumulator) module's reproducibility notes.
//!
//! # Shards
//!
//! `--shard K/N` (1 ≤ K ≤ N) selects the trials `t` with `t mod N = K − 1`
//! ([`Shard::contains`], [`Shard::trials`]). The `N` shards partition any
//! trial range, and since each trial depends only on `(seed, t)`, shard
//! results merged by trial index equal the unsharded run.
//!
//! # Progress
//!
//! With [`ProgressOptions::enabled`] and stderr a terminal
//! ([`std::io::IsTerminal`]), an `indicatif` bar on stderr shows the label,
//! elapsed time, trials done / total, rate (trials/s) and ETA; it is cleared
//! when the run ends. Otherwise nothing is drawn. Stdout is never touched.
//!
//! # Example
//!
//! ```
//! use marsnet_stats::{ProgressOptions, Shard, TrialStream, run_trials};
//!
//! let seed = 2026;
//! let shard: Shard = "2/4".parse()?;
//! let trials = shard.trials(1000); // 1, 5, 9, …
//! let progress = ProgressOptions { enabled: true, label: "entry MC".into() };
//! let miss_km: Vec<f64> = run_trials(&trials, &progress, |t| {
//!     let mut rng = TrialStream::new(seed, t); // per-trial stream
//!     let dv = rng.normal(0.0, 0.01);
//!     Ok::<f64, String>(120.0 * dv.abs())
//! })?;
//! assert_eq!(miss_km.len(), 250);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::fmt;
use std::io::IsTerminal;
use std::str::FromStr;
use std::sync::atomic::{AtomicU64, Ordering};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::StatsError;

/// One of `count` interleaved shards of a Monte Carlo run: `--shard K/N` is
/// `Shard { index: K, count: N }`, 1-based, `1 ≤ K ≤ N`. Shard `K/N` holds
/// the trials `t` with `t mod N = K − 1`.
///
/// The fields are public; a shard violating `1 ≤ index ≤ count` (only
/// constructible directly, never by [`Shard::new`] or parsing) contains no
/// trials.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Shard {
    /// 1-based shard number `K`.
    pub index: usize,
    /// Number of shards `N ≥ 1`.
    pub count: usize,
}

impl Shard {
    /// The most shards a run is split into (a bound that keeps a merge's bookkeeping and its
    /// messages small; far above any cluster's job-array size).
    pub const MAX_COUNT: usize = 1_000_000;

    /// The single shard `1/1` holding every trial.
    pub const fn whole() -> Self {
        Shard { index: 1, count: 1 }
    }

    /// Shard `index/count`.
    ///
    /// # Errors
    ///
    /// [`StatsError::BadShard`] unless `1 ≤ index ≤ count ≤` [`Shard::MAX_COUNT`].
    pub fn new(index: usize, count: usize) -> Result<Self, StatsError> {
        let reason = if count == 0 {
            "shard count N must be at least 1"
        } else if count > Self::MAX_COUNT {
            "shard count N must be at most 1000000"
        } else if index == 0 {
            "shard number K is 1-based: need 1 <= K <= N"
        } else if index > count {
            "shard number K exceeds the shard count N: need 1 <= K <= N"
        } else {
            return Ok(Shard { index, count });
        };
        Err(StatsError::BadShard {
            spec: format!("{index}/{count}"),
            reason,
        })
    }

    /// Whether trial `trial` belongs to this shard: `trial mod N = K − 1`.
    pub fn contains(&self, trial: u64) -> bool {
        self.is_valid() && trial % self.count as u64 == (self.index - 1) as u64
    }

    /// The trials of `0..total` in this shard, ascending:
    /// `K − 1, K − 1 + N, K − 1 + 2N, …`.
    pub fn trials(&self, total: u64) -> Vec<u64> {
        if !self.is_valid() {
            return Vec::new();
        }
        (((self.index - 1) as u64)..total)
            .step_by(self.count)
            .collect()
    }

    fn is_valid(&self) -> bool {
        self.index >= 1 && self.index <= self.count
    }
}

impl Default for Shard {
    fn default() -> Self {
        Shard::whole()
    }
}

impl fmt::Display for Shard {
    /// `K/N`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = StatsError;

    /// Parses `K/N` (decimal integers, surrounding whitespace allowed) with
    /// `1 ≤ K ≤ N`.
    fn from_str(s: &str) -> Result<Self, StatsError> {
        let bad = |reason| StatsError::BadShard {
            spec: s.to_string(),
            reason,
        };
        let (k, n) = s
            .trim()
            .split_once('/')
            .ok_or_else(|| bad("expected K/N, e.g. 2/8"))?;
        let k: usize = k
            .trim()
            .parse()
            .map_err(|_| bad("shard number K is not a non-negative integer"))?;
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| bad("shard count N is not a non-negative integer"))?;
        Shard::new(k, n).map_err(|e| match e {
            StatsError::BadShard { reason, .. } => bad(reason),
            other => other,
        })
    }
}

/// Progress display options for [`run_trials`].
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ProgressOptions {
    /// Draw a bar (only when stderr is a terminal).
    pub enabled: bool,
    /// Text shown before the bar.
    pub label: String,
}

/// Outcome of one trial slot.
enum Slot<R, E> {
    Done(R),
    Failed(E),
    /// Not run: a trial with a lower index had already failed.
    Skipped,
}

/// Runs `f(t)` for every `t` in `trials` on the current rayon pool and
/// returns the results in the order of `trials`, independent of the number
/// of threads. See the [module docs](self) for the reproducibility contract
/// and the usage pattern (the closure builds its own
/// [`TrialStream`](crate::TrialStream) from `t`).
///
/// # Errors
///
/// If any trial fails, the error of the failing trial with the lowest trial
/// index (ties: the earliest position in `trials`); deterministic.
pub fn run_trials<R, E, F>(trials: &[u64], progress: &ProgressOptions, f: F) -> Result<Vec<R>, E>
where
    F: Fn(u64) -> Result<R, E> + Sync,
    R: Send,
    E: Send,
{
    let bar = progress_bar(trials.len() as u64, progress);
    // Lowest failing trial index seen so far (an optimisation only: the
    // answer is taken from the slots).
    let lowest_failure = AtomicU64::new(u64::MAX);
    let slots: Vec<Slot<R, E>> = trials
        .par_iter()
        .map(|&t| {
            if t > lowest_failure.load(Ordering::Relaxed) {
                return Slot::Skipped;
            }
            let slot = match f(t) {
                Ok(r) => Slot::Done(r),
                Err(e) => {
                    lowest_failure.fetch_min(t, Ordering::Relaxed);
                    Slot::Failed(e)
                }
            };
            bar.inc(1);
            slot
        })
        .collect();
    bar.finish_and_clear();

    let mut results = Vec::with_capacity(slots.len());
    // (trial index, position) and error of the lowest failure.
    let mut failure: Option<((u64, usize), E)> = None;
    for (pos, (slot, &t)) in slots.into_iter().zip(trials).enumerate() {
        match slot {
            Slot::Done(r) => results.push(r),
            Slot::Failed(e) => {
                if failure.as_ref().is_none_or(|(key, _)| (t, pos) < *key) {
                    failure = Some(((t, pos), e));
                }
            }
            Slot::Skipped => {}
        }
    }
    match failure {
        Some((_, e)) => Err(e),
        // No failure, so nothing was skipped: one result per trial.
        None => Ok(results),
    }
}

/// A bar on stderr if enabled and stderr is a terminal, else a hidden one.
fn progress_bar(total: u64, options: &ProgressOptions) -> ProgressBar {
    if !(options.enabled && std::io::stderr().is_terminal()) {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template(
        "{prefix} [{elapsed_precise}] {wide_bar} {pos}/{len} trials ({per_sec}, ETA {eta})",
    ) {
        bar.set_style(style);
    }
    bar.set_prefix(options.label.clone());
    bar
}

/// A rayon pool of `threads` workers: runs whose thread count is part of the experiment
/// (determinism tests across thread counts, benchmarks on a fixed number of cores).
///
/// # Errors
/// rayon's error when the workers cannot be started.
pub fn thread_pool(threads: usize) -> Result<rayon::ThreadPool, rayon::ThreadPoolBuildError> {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build()
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::stream::TrialStream;

    const SEED: u64 = 0x5eed;

    /// A trial with a variable amount of work so threads finish out of order.
    fn trial(t: u64) -> Result<(u64, f64), String> {
        let mut s = TrialStream::new(SEED, t);
        let draws = 1 + s.index(200);
        let x: f64 = (0..draws).map(|_| s.standard_normal()).sum();
        Ok((t, x))
    }

    fn pool(threads: usize) -> rayon::ThreadPool {
        thread_pool(threads).unwrap()
    }

    fn bits(v: &[(u64, f64)]) -> Vec<(u64, u64)> {
        v.iter().map(|&(t, x)| (t, x.to_bits())).collect()
    }

    #[test]
    fn thread_count_independent() {
        let trials: Vec<u64> = (0..2000).collect();
        let off = ProgressOptions::default();
        let one = pool(1)
            .install(|| run_trials(&trials, &off, trial))
            .unwrap();
        let two = pool(2)
            .install(|| run_trials(&trials, &off, trial))
            .unwrap();
        let on = ProgressOptions {
            enabled: true,
            label: "test".into(),
        };
        let four = pool(4).install(|| run_trials(&trials, &on, trial)).unwrap();
        println!(
            "1 vs 2 vs 4 threads: first results {:?} / {:?} / {:?}",
            one[..2].to_vec(),
            two[..2].to_vec(),
            four[..2].to_vec()
        );
        assert_eq!(bits(&one), bits(&two), "1 vs 2 threads");
        assert_eq!(bits(&one), bits(&four), "1 vs 4 threads");
        assert!(
            one.iter().zip(&trials).all(|(r, &t)| r.0 == t),
            "order of trials"
        );
        // Arbitrary order in → same order out.
        let shuffled: Vec<u64> = (0..2000).map(|i| (i * 7919) % 2000).collect();
        let got = pool(2)
            .install(|| run_trials(&shuffled, &off, trial))
            .unwrap();
        assert!(got.iter().zip(&shuffled).all(|(r, &t)| r.0 == t));
        assert!(
            got.iter()
                .all(|r| r.1.to_bits() == one[r.0 as usize].1.to_bits())
        );
        assert!(run_trials(&[], &off, trial).unwrap().is_empty());
    }

    #[test]
    fn shards_merge_to_whole() {
        let total = 1001;
        let off = ProgressOptions::default();
        let whole = run_trials(&Shard::whole().trials(total), &off, trial).unwrap();
        let mut merged = Vec::new();
        for k in 1..=4 {
            let shard: Shard = format!("{k}/4").parse().unwrap();
            let trials = shard.trials(total);
            assert!(trials.iter().all(|&t| shard.contains(t)));
            assert_eq!(
                trials.len(),
                (0..total).filter(|&t| shard.contains(t)).count()
            );
            merged.extend(
                pool(2)
                    .install(|| run_trials(&trials, &off, trial))
                    .unwrap(),
            );
        }
        merged.sort_by_key(|r| r.0);
        println!(
            "merged 4 shards: expected {} results = whole run, got {}",
            whole.len(),
            merged.len()
        );
        assert_eq!(bits(&merged), bits(&whole));
    }

    #[test]
    fn lowest_failing_trial_reported() {
        let failing = [1500u64, 37, 512, 900];
        let f = |t: u64| {
            if failing.contains(&t) {
                Err(format!("trial {t} failed"))
            } else {
                trial(t)
            }
        };
        let off = ProgressOptions::default();
        let trials: Vec<u64> = (0..2000).rev().collect();
        for threads in [1, 2, 3] {
            for _ in 0..5 {
                let e = pool(threads)
                    .install(|| run_trials(&trials, &off, f))
                    .unwrap_err();
                println!("{threads} threads: expected \"trial 37 failed\", got {e:?}");
                assert_eq!(e, "trial 37 failed");
            }
        }
    }

    #[test]
    fn shard_parsing_and_display() {
        let s: Shard = " 3 / 8 ".parse().unwrap();
        assert_eq!(s, Shard { index: 3, count: 8 });
        assert_eq!(s.to_string(), "3/8");
        assert_eq!(Shard::whole().to_string(), "1/1");
        assert_eq!(Shard::default(), Shard::whole());
        assert_eq!(s.trials(30), vec![2, 10, 18, 26]);
        assert!(s.contains(2) && s.contains(u64::MAX - 5) && !s.contains(3));
        assert_eq!(Shard::whole().trials(3), vec![0, 1, 2]);
        for (input, needle) in [
            ("3", "expected K/N"),
            ("0/4", "1-based"),
            ("5/4", "exceeds"),
            ("1/0", "at least 1"),
            ("a/4", "K is not"),
            ("1/-4", "N is not"),
            ("1/4/2", "N is not"),
        ] {
            let e = input.parse::<Shard>().unwrap_err();
            println!("{input:?}: expected error containing {needle:?}, got {e}");
            assert!(e.to_string().contains(needle));
            assert!(e.to_string().contains(&format!("{input:?}")));
        }
        // Invalid hand-built shards contain nothing and never panic.
        for bad in [
            Shard { index: 0, count: 0 },
            Shard { index: 0, count: 3 },
            Shard { index: 4, count: 3 },
        ] {
            assert!(!bad.contains(0) && !bad.contains(1) && bad.trials(10).is_empty());
        }
    }
}
