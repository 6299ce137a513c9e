//! Statistics for marsnet Monte Carlo: descriptive summaries of results, and
//! the machinery to produce them reproducibly — per-trial random streams,
//! multivariate normal dispersions, covariance ellipses, the parallel trial
//! runner with sharding, and Sobol sensitivity indices.
//!
//! All functions here are deterministic, allocation-light and never panic on
//! any input: invalid input is reported through [`StatsError`]. Random draws
//! come only from [`TrialStream`], a pure function of `(seed, trial)`, so
//! Monte Carlo results do not depend on thread count, trial order or
//! sharding.
//!
//! # Definitions
//!
//! For a sample `x_1, …, x_n` of finite `f64` values:
//!
//! * **count** `n`.
//! * **mean** `m = (1/n) · Σ x_i`.
//! * **sample variance** `s² = Σ (x_i − m)² / (n − 1)` (Bessel-corrected,
//!   divisor `n − 1`); defined as `0` when `n = 1`.
//! * **sample standard deviation** `s = √s²`.
//! * **three sigma** `3 · s`.
//! * **min / max** the smallest / largest value.
//! * **percentile** `P(p)`, `p ∈ [0, 100]`, by linear interpolation between
//!   closest ranks (Hyndman & Fan 1996 type 7, NumPy's default
//!   `method="linear"`): with the data sorted ascending as
//!   `x[0] ≤ … ≤ x[n−1]` (0-based), `h = (n − 1) · p / 100`,
//!   `P(p) = x[⌊h⌋] + (h − ⌊h⌋) · (x[⌊h⌋ + 1] − x[⌊h⌋])`, where the second
//!   term is omitted when `⌊h⌋ = n − 1`. So `P(0) = min`, `P(100) = max`, and
//!   `P(50)` is the usual median.
//!
//! Non-finite values (NaN, ±∞) are rejected with
//! [`StatsError::NonFinite`] naming the first offending index; sorting uses
//! [`f64::total_cmp`] on the validated data.
//!
//! # Example
//!
//! ```
//! use marsnet_stats::{Accumulator, Histogram, Summary, percentiles};
//!
//! let miss_km = [3.0, 1.0, 4.0, 1.0, 5.0, 9.0, 2.0, 6.0];
//! let s = Summary::from_values(&miss_km)?;
//! assert_eq!((s.count, s.min, s.max, s.p50), (8, 1.0, 9.0, 3.5));
//! assert_eq!(percentiles(&miss_km, &[0.0, 100.0])?, vec![1.0, 9.0]);
//!
//! let (a, b) = miss_km.split_at(3);
//! let mut acc: Accumulator = a.iter().collect();
//! acc.merge(&b.iter().collect());
//! assert!((acc.std_dev().unwrap_or(0.0) - s.std_dev).abs() < 1e-12);
//!
//! let h = Histogram::from_values(&miss_km, 4)?;
//! assert_eq!(h.counts, vec![3, 2, 2, 1]);
//! # Ok::<(), marsnet_stats::StatsError>(())
//! ```
//!
//! # Modules
//!
//! * [`summary`] — [`Summary`] (one-shot descriptive summary of a slice).
//! * [`percentile`](mod@percentile) — [`percentile()`] and [`percentiles()`].
//! * [`accumulator`] — [`Accumulator`], streaming and mergeable
//!   mean/variance/min/max (Welford, Chan et al.).
//! * [`histogram`] — [`Histogram`], fixed-width bins with under/overflow counts.
//! * [`stream`] — [`TrialStream`], counter-based ChaCha20 streams per
//!   `(seed, trial[, source])`, with uniform, normal and index variates.
//! * [`mvn`] — [`MultivariateNormal`], `N(μ, Σ)` sampling via Cholesky (PSD
//!   fallback by eigen-decomposition).
//! * [`ellipse`] — [`CovarianceEllipse`], 1σ/kσ ellipses of 2-D dispersions.
//! * [`runner`] — [`run_trials`], [`Shard`], [`ProgressOptions`]: the
//!   parallel Monte Carlo runner.
//! * [`sensitivity`] — [`first_order_saltelli`], [`total_effect_jansen`]:
//!   Sobol indices from pick-freeze samples.
//! * [`error`] — [`StatsError`].
//! * `sample` (private) — the input checks every routine shares (non-empty, finite).

pub mod accumulator;
pub mod cubature;
pub mod disc;
pub mod ellipse;
pub mod error;
pub mod histogram;
pub mod mvn;
pub mod normal;
pub mod percentile;
pub mod runner;
mod sample;
pub mod sensitivity;
pub mod stream;
pub mod summary;

pub use accumulator::Accumulator;
pub use disc::gaussian_disc_probability;
pub use ellipse::CovarianceEllipse;
pub use error::StatsError;
pub use histogram::Histogram;
pub use mvn::MultivariateNormal;
pub use normal::{normal_cdf, normal_outside, normal_quantile};
pub use percentile::{percentile, percentiles};
pub use runner::{ProgressOptions, Shard, run_trials, thread_pool};
pub use sensitivity::{first_order_saltelli, total_effect_jansen};
pub use stream::TrialStream;
pub use summary::Summary;
