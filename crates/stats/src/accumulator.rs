//! Streaming, mergeable mean / variance / min / max.
//!
//! # Algorithm
//!
//! [`Accumulator::push`] uses Welford's (1962) update, which avoids the
//! catastrophic cancellation of the naive `Σx² − (Σx)²/n` formula. It is
//! applied to shifted data `y = x − K`, where the shift `K` is the first value
//! pushed (mean and variance are shift-equivariant / -invariant); this removes
//! the rounding drift of a running mean carried at a large offset (e.g.
//! `1e9 + noise`). With `M₂ = Σ (y_i − ȳ)² = Σ (x_i − mean)²`, after the
//! `k`-th value:
//!
//! ```text
//! y     = x − K
//! δ     = y − ȳ_{k−1}
//! ȳ_k   = ȳ_{k−1} + δ / k
//! M₂,k  = M₂,k−1 + δ · (y − ȳ_k)
//! mean  = K + ȳ_k
//! ```
//!
//! [`Accumulator::merge`] combines two partial accumulators `A`, `B` (shifts
//! `K_A`, `K_B`) with the parallel formula of Chan, Golub & LeVeque (1979),
//! keeping `K_A`:
//!
//! ```text
//! n  = n_A + n_B,   δ = mean_B − mean_A = (K_B − K_A) + (ȳ_B − ȳ_A)
//! ȳ  = ȳ_A + δ · n_B / n
//! M₂ = M₂,A + M₂,B + δ² · n_A · n_B / n
//! ```
//!
//! Reported statistics: `variance = M₂ / (n − 1)` (sample variance; `0` for
//! `n = 1`), `std_dev = √variance`; `min`/`max` are exact.
//!
//! # Reproducibility
//!
//! Merged results equal the sequential ones **mathematically**, and
//! numerically to within rounding (relative differences of order
//! `n · ε` at worst, typically far smaller), but not necessarily bit for bit:
//! floating-point addition is not associative. Bit-identical results across
//! runs (e.g. with a parallel runner and varying thread counts) require
//! accumulating in a fixed order — e.g. fixed chunks merged in a fixed tree or
//! left-to-right order — independent of scheduling. `count`, `min` and `max`
//! are always exact and order-independent.
//!
//! # Limits
//!
//! [`Accumulator::push`] does not check its argument: a NaN or ±∞ makes the
//! mean and variance non-finite (use [`Accumulator::try_push`] to reject such
//! values). `M₂` is formed from squared deviations, so for deviations beyond
//! about `1e154` it overflows to `+∞`, and below about `1e-154` it underflows;
//! [`Summary::from_values`](crate::Summary::from_values) rescales and has no
//! such limit.

use serde::{Deserialize, Serialize};

use crate::error::StatsError;

/// Streaming accumulator of count, mean, sample variance, min and max
/// (Welford update, Chan et al. merge). See the [module docs](self).
///
/// An empty accumulator reports `None` for every statistic except
/// [`count`](Self::count).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Accumulator {
    count: usize,
    /// Shift K (first value pushed).
    shift: f64,
    /// Mean of the shifted values x − K.
    mean: f64,
    /// Σ (x_i − mean)².
    m2: f64,
    /// Meaningful only when `count > 0` (kept finite so serde round-trips).
    min: f64,
    /// Meaningful only when `count > 0`.
    max: f64,
}

impl Accumulator {
    /// An empty accumulator.
    pub const fn new() -> Self {
        Accumulator {
            count: 0,
            shift: 0.0,
            mean: 0.0,
            m2: 0.0,
            min: 0.0,
            max: 0.0,
        }
    }

    /// Adds one value (Welford update). Not checked: a non-finite `x` makes
    /// mean and variance non-finite; see [`try_push`](Self::try_push).
    pub fn push(&mut self, x: f64) {
        if self.count == 0 {
            self.min = x;
            self.max = x;
            self.shift = x;
            self.mean = 0.0;
            self.m2 = 0.0;
        } else {
            self.min = self.min.min(x);
            self.max = self.max.max(x);
        }
        self.count = self.count.saturating_add(1);
        let y = x - self.shift;
        let delta = y - self.mean;
        self.mean += delta / self.count as f64;
        self.m2 += delta * (y - self.mean);
    }

    /// Adds `x` if it is finite.
    ///
    /// # Errors
    ///
    /// [`StatsError::NonFinite`] (with `index` = number of values accumulated
    /// so far) for NaN or ±∞; the accumulator is left unchanged.
    pub fn try_push(&mut self, x: f64) -> Result<(), StatsError> {
        if !x.is_finite() {
            return Err(StatsError::NonFinite {
                index: self.count,
                value: x,
            });
        }
        self.push(x);
        Ok(())
    }

    /// Merges `other` into `self` (Chan et al. parallel formula). The result
    /// equals accumulating both streams sequentially, to rounding.
    pub fn merge(&mut self, other: &Accumulator) {
        if other.count == 0 {
            return;
        }
        if self.count == 0 {
            *self = *other;
            return;
        }
        let na = self.count as f64;
        let nb = other.count as f64;
        let n = na + nb;
        let delta = (other.shift - self.shift) + (other.mean - self.mean);
        self.mean += delta * (nb / n);
        self.m2 += other.m2 + delta * delta * (na * (nb / n));
        self.min = self.min.min(other.min);
        self.max = self.max.max(other.max);
        self.count = self.count.saturating_add(other.count);
    }

    /// Number of values accumulated.
    pub const fn count(&self) -> usize {
        self.count
    }

    /// Mean, or `None` if empty.
    pub fn mean(&self) -> Option<f64> {
        (self.count > 0).then_some(self.shift + self.mean)
    }

    /// Sample variance `M₂ / (n − 1)`; `Some(0.0)` for one value, `None` if
    /// empty.
    pub fn variance(&self) -> Option<f64> {
        match self.count {
            0 => None,
            1 => Some(0.0),
            n => Some((self.m2 / (n - 1) as f64).max(0.0)),
        }
    }

    /// Sample standard deviation `√variance`; `None` if empty.
    pub fn std_dev(&self) -> Option<f64> {
        self.variance().map(f64::sqrt)
    }

    /// Smallest value, or `None` if empty.
    pub fn min(&self) -> Option<f64> {
        (self.count > 0).then_some(self.min)
    }

    /// Largest value, or `None` if empty.
    pub fn max(&self) -> Option<f64> {
        (self.count > 0).then_some(self.max)
    }
}

impl Extend<f64> for Accumulator {
    fn extend<I: IntoIterator<Item = f64>>(&mut self, iter: I) {
        for x in iter {
            self.push(x);
        }
    }
}

impl<'a> Extend<&'a f64> for Accumulator {
    fn extend<I: IntoIterator<Item = &'a f64>>(&mut self, iter: I) {
        self.extend(iter.into_iter().copied());
    }
}

impl FromIterator<f64> for Accumulator {
    fn from_iter<I: IntoIterator<Item = f64>>(iter: I) -> Self {
        let mut acc = Accumulator::new();
        acc.extend(iter);
        acc
    }
}

impl<'a> FromIterator<&'a f64> for Accumulator {
    fn from_iter<I: IntoIterator<Item = &'a f64>>(iter: I) -> Self {
        iter.into_iter().copied().collect()
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn rel_close(got: f64, expected: f64, rel: f64, what: &str) {
        let err = ((got - expected) / expected).abs();
        assert!(
            err <= rel,
            "{what}: expected {expected:?}, got {got:?} (rel err {err:e} > {rel:e})"
        );
    }

    /// Same count, min and max, and mean and variance to 1e-12 relative.
    fn same_summary(got: &Accumulator, want: &Accumulator, what: &str) {
        assert_eq!(got.count(), want.count(), "{what}: count");
        assert_eq!(got.min(), want.min(), "{what}: min");
        assert_eq!(got.max(), want.max(), "{what}: max");
        let mean = &format!("{what}: mean");
        rel_close(got.mean().unwrap(), want.mean().unwrap(), 1e-12, mean);
        let variance = &format!("{what}: variance");
        rel_close(
            got.variance().unwrap(),
            want.variance().unwrap(),
            1e-12,
            variance,
        );
    }

    /// Deterministic noise in [0, 1): 64-bit LCG (Knuth MMIX constants), top 53 bits.
    fn noise(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (s >> 11) as f64 / (1u64 << 53) as f64
            })
            .collect()
    }

    #[test]
    fn welford_vs_two_pass_large_offset() {
        let offset = 1e9;
        let x: Vec<f64> = noise(100_000, 42).iter().map(|d| offset + d).collect();
        // Reference: x − 1e9 is exact (Sterbenz: x, 1e9 in the same binade), and
        // variance is shift-invariant, so a two-pass on the shifted data is an
        // essentially exact truth.
        let y: Vec<f64> = x.iter().map(|v| v - offset).collect();
        let n = y.len() as f64;
        let my = y.iter().sum::<f64>() / n;
        let var_ref = y.iter().map(|v| (v - my) * (v - my)).sum::<f64>() / (n - 1.0);
        let mean_ref = offset + my;

        let acc: Accumulator = x.iter().collect();
        assert_eq!(
            acc.count(),
            x.len(),
            "count: expected {}, got {}",
            x.len(),
            acc.count()
        );
        rel_close(acc.mean().unwrap(), mean_ref, 1e-15, "mean");
        rel_close(acc.variance().unwrap(), var_ref, 1e-12, "variance");
        // Sanity: the data really is ill-conditioned for the naive formula.
        let s1: f64 = x.iter().sum();
        let s2: f64 = x.iter().map(|v| v * v).sum();
        let naive = (s2 - s1 * s1 / n) / (n - 1.0);
        let naive_err = ((naive - var_ref) / var_ref).abs();
        assert!(
            naive_err > 1e-3,
            "naive formula unexpectedly accurate: rel err {naive_err:e}"
        );
    }

    #[test]
    fn welford_exact_known_distribution() {
        // x = 1e9 + d, d cycling (−5..=5)·0.125, n = 100_001 = 11·9091:
        // mean 1e9, sample variance 9091·1.71875/100000 = 0.1562515625.
        let acc: Accumulator = (0..100_001usize)
            .map(|i| 1e9 + ((i % 11) as f64 - 5.0) * 0.125)
            .collect();
        rel_close(acc.mean().unwrap(), 1e9, 1e-15, "mean");
        rel_close(acc.variance().unwrap(), 0.1562515625, 1e-9, "variance");
        assert_eq!(acc.min(), Some(1e9 - 0.625), "min: got {:?}", acc.min());
        assert_eq!(acc.max(), Some(1e9 + 0.625), "max: got {:?}", acc.max());
    }

    #[test]
    fn one_to_ten() {
        let acc: Accumulator = (1..=10).map(f64::from).collect();
        // numpy: np.arange(1, 11.).var(ddof=1) = 9.166666666666666, .std(ddof=1) = 3.0276503540974917
        rel_close(acc.mean().unwrap(), 5.5, 1e-15, "mean");
        rel_close(acc.variance().unwrap(), 55.0 / 6.0, 1e-15, "variance");
        rel_close(acc.std_dev().unwrap(), 3.0276503540974917, 1e-15, "std_dev");
    }

    #[test]
    fn merge_equals_concatenation() {
        let x: Vec<f64> = noise(10_007, 7).iter().map(|d| 250.0 + 40.0 * d).collect();
        let seq: Accumulator = x.iter().collect();
        for split in [0, 1, 17, 5000, 10_006, 10_007] {
            let (a, b) = x.split_at(split);
            let mut acc_a: Accumulator = a.iter().collect();
            let acc_b: Accumulator = b.iter().collect();
            acc_a.merge(&acc_b);
            same_summary(&acc_a, &seq, &format!("split {split}"));
        }
        // Many uneven chunks merged left to right.
        let mut total = Accumulator::new();
        for chunk in x.chunks(333) {
            total.merge(&chunk.iter().collect());
        }
        same_summary(&total, &seq, "chunked");
        // Fixed order ⇒ bit-identical on repetition.
        let mut again = Accumulator::new();
        for chunk in x.chunks(333) {
            again.merge(&chunk.iter().collect());
        }
        assert_eq!(again, total, "same order must be bit-identical");
    }

    #[test]
    fn merge_large_offset_and_distinct_shifts() {
        // Chunks start at very different first values (shifts), data at 1e9 offset.
        let mut x: Vec<f64> = noise(30_000, 3).iter().map(|d| 1e9 + d).collect();
        x[10_000] = -5e8; // chunk 2 starts far from the rest
        let seq: Accumulator = x.iter().collect();
        let mut tree = Accumulator::new();
        for chunk in x.chunks(10_000).rev() {
            tree.merge(&chunk.iter().collect());
        }
        assert_eq!(tree.count(), seq.count(), "count");
        rel_close(tree.mean().unwrap(), seq.mean().unwrap(), 1e-12, "mean");
        rel_close(
            tree.variance().unwrap(),
            seq.variance().unwrap(),
            1e-12,
            "variance",
        );
        // Independent truth: exact shift x − 1e9 (Sterbenz) and a two-pass.
        let y: Vec<f64> = x.iter().map(|v| v - 1e9).collect();
        let n = y.len() as f64;
        let my = y.iter().sum::<f64>() / n;
        let var_ref = y.iter().map(|v| (v - my) * (v - my)).sum::<f64>() / (n - 1.0);
        rel_close(tree.mean().unwrap(), 1e9 + my, 1e-14, "mean vs two-pass");
        rel_close(
            tree.variance().unwrap(),
            var_ref,
            1e-12,
            "variance vs two-pass",
        );
    }

    #[test]
    fn empty_and_single() {
        let e = Accumulator::new();
        assert_eq!(e, Accumulator::default(), "new() vs default()");
        assert_eq!(
            (
                e.count(),
                e.mean(),
                e.variance(),
                e.std_dev(),
                e.min(),
                e.max()
            ),
            (0, None, None, None, None, None),
            "empty accumulator"
        );
        let mut one = Accumulator::new();
        one.push(-3.0);
        assert_eq!(
            (
                one.count(),
                one.mean(),
                one.variance(),
                one.std_dev(),
                one.min(),
                one.max()
            ),
            (1, Some(-3.0), Some(0.0), Some(0.0), Some(-3.0), Some(-3.0)),
            "single value"
        );
        let mut m = one;
        m.merge(&e);
        assert_eq!(m, one, "merge with empty");
        let mut m = e;
        m.merge(&one);
        assert_eq!(m, one, "empty merged with one");
    }

    #[test]
    fn try_push_rejects_non_finite() {
        let mut acc = Accumulator::new();
        acc.try_push(1.0).unwrap();
        acc.try_push(2.0).unwrap();
        let before = acc;
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let e = acc.try_push(bad).unwrap_err();
            assert!(
                matches!(e, StatsError::NonFinite { index: 2, .. }),
                "expected NonFinite at 2, got {e:?}"
            );
            assert_eq!(acc, before, "accumulator must be unchanged");
        }
    }
}
