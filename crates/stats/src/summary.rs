//! One-shot descriptive summary of a sample.
//!
//! # Definitions
//!
//! For finite values `x_1, …, x_n`, `n ≥ 1` ([`Summary::from_values`]):
//!
//! * `count = n`
//! * `mean = m = (1/n) Σ x_i`
//! * `std_dev = s = √( Σ (x_i − m)² / (n − 1) )` — the *sample* standard
//!   deviation (Bessel-corrected, divisor `n − 1`); `s = 0` for `n = 1`
//! * `three_sigma = 3 · s`
//! * `min = min_i x_i`, `max = max_i x_i`
//! * `p50 = P(50)` (median), `p99 = P(99)`, with `P` the type-7 linear
//!   percentile of the [`percentile`](mod@crate::percentile) module:
//!   `h = (n−1)·p/100`, `P(p) = x[⌊h⌋] + (h−⌊h⌋)(x[⌊h⌋+1] − x[⌊h⌋])` on the
//!   data sorted ascending (0-based).
//!
//! # Numerics
//!
//! The mean and variance are computed by the corrected two-pass algorithm
//! (Björck; Chan, Golub & LeVeque 1983):
//! `m = Σ x_i / n`, `d_i = x_i − m`,
//! `s² = (Σ d_i² − (Σ d_i)² / n) / (n − 1)`, clamped at `≥ 0`.
//! The data are first scaled by an exact power of two `2^e` with
//! `2^e ≤ max|x_i| < 2^(e+1)`, so intermediate sums cannot overflow or
//! underflow for any finite input; for data of ordinary magnitude this scaling
//! changes no bits of the result. The mean is clamped to `[min, max]`.
//! `std_dev` (and `three_sigma`) are `+∞` only when the true value exceeds
//! `f64::MAX` (e.g. data spanning `±f64::MAX`).

use serde::{Deserialize, Serialize};

use crate::error::StatsError;
use crate::percentile::percentile_unchecked;

/// Descriptive summary of a Monte Carlo sample. See the
/// [module docs](self) for the exact definition of each field.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Number of values `n`.
    pub count: usize,
    /// Arithmetic mean `Σ x_i / n`.
    pub mean: f64,
    /// Sample standard deviation, divisor `n − 1` (`0` for `n = 1`).
    pub std_dev: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// `3 · std_dev`.
    pub three_sigma: f64,
    /// Median: type-7 linear percentile `P(50)`.
    pub p50: f64,
    /// 99th percentile: type-7 linear percentile `P(99)`.
    pub p99: f64,
}

impl Summary {
    /// Summarises `values` (any order). `std_dev` is the sample standard
    /// deviation (divisor `n − 1`; `0` for `n = 1`); `three_sigma = 3·std_dev`;
    /// `p50`/`p99` are type-7 linear percentiles (NumPy's default).
    ///
    /// Cost: one sorted copy of the data, `O(n log n)`.
    ///
    /// # Errors
    ///
    /// [`StatsError::Empty`] for an empty slice; [`StatsError::NonFinite`]
    /// naming the index of the first NaN or infinite value.
    pub fn from_values(values: &[f64]) -> Result<Summary, StatsError> {
        let sorted = crate::sample::sorted_copy(values)?;
        let (Some(&min), Some(&max)) = (sorted.first(), sorted.last()) else {
            return Err(StatsError::Empty);
        };
        let (mean, std_dev) = mean_std_dev(values, min, max);
        Ok(Summary {
            count: values.len(),
            mean,
            std_dev,
            min,
            max,
            three_sigma: 3.0 * std_dev,
            p50: percentile_unchecked(&sorted, 50.0),
            p99: percentile_unchecked(&sorted, 99.0),
        })
    }
}

/// `2^e` with `2^e ≤ |a| < 2^(e+1)` for normal `a > 0`; `2^-1022` for
/// subnormal `a`. Requires finite `a > 0`.
fn pow2_scale(a: f64) -> f64 {
    let biased = (a.to_bits() >> 52) & 0x7ff;
    // biased ∈ [0, 2046] for finite a; 0 (subnormal) → use 2^-1022 (biased 1).
    f64::from_bits(biased.max(1) << 52)
}

/// Mean and sample standard deviation (divisor n − 1, 0 for n = 1) of
/// non-empty finite `values` with known `min`/`max`, by the scaled corrected
/// two-pass method.
fn mean_std_dev(values: &[f64], min: f64, max: f64) -> (f64, f64) {
    let n = values.len();
    let amax = min.abs().max(max.abs());
    if n == 0 || amax == 0.0 {
        return (0.0, 0.0);
    }
    let s = pow2_scale(amax);
    let nf = n as f64;
    let mean_y = values.iter().map(|&x| x / s).sum::<f64>() / nf;
    let mean = (mean_y * s).max(min).min(max);
    if n == 1 {
        return (mean, 0.0);
    }
    let (sum_d, sum_d2) = values.iter().fold((0.0, 0.0), |(c, q), &x| {
        let d = x / s - mean_y;
        (c + d, q + d * d)
    });
    let var_y = ((sum_d2 - sum_d * sum_d / nf) / (nf - 1.0)).max(0.0);
    // Unscale the standard deviation, not the variance, so s² is never
    // formed; √(v·2^(2e)) = √v·2^e exactly, so no bits change.
    (mean, var_y.sqrt() * s)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn close(got: f64, expected: f64, rel: f64, what: &str) {
        assert!(
            (got - expected).abs() <= rel * expected.abs(),
            "{what}: expected {expected:?}, got {got:?} (rel err {:e})",
            ((got - expected) / expected).abs()
        );
    }

    #[test]
    fn one_to_ten() {
        let v: Vec<f64> = (1..=10).rev().map(f64::from).collect();
        let s = Summary::from_values(&v).unwrap();
        // numpy: a = np.arange(1, 11.); a.mean(), a.std(ddof=1),
        // np.percentile(a, 50, method="linear"), np.percentile(a, 99, method="linear")
        let expected = Summary {
            count: 10,
            mean: 5.5,
            std_dev: 3.0276503540974917,
            min: 1.0,
            max: 10.0,
            three_sigma: 9.082951062292475,
            p50: 5.5,
            p99: 9.91,
        };
        assert_eq!(
            s.count, expected.count,
            "count: expected {}, got {}",
            expected.count, s.count
        );
        close(s.mean, expected.mean, 1e-15, "mean");
        close(s.std_dev, expected.std_dev, 1e-15, "std_dev");
        close(s.three_sigma, expected.three_sigma, 1e-15, "three_sigma");
        close(s.min, expected.min, 0.0, "min");
        close(s.max, expected.max, 0.0, "max");
        close(s.p50, expected.p50, 1e-15, "p50");
        close(s.p99, expected.p99, 1e-15, "p99");
    }

    #[test]
    fn single_value() {
        let s = Summary::from_values(&[-2.5]).unwrap();
        let expected = Summary {
            count: 1,
            mean: -2.5,
            std_dev: 0.0,
            min: -2.5,
            max: -2.5,
            three_sigma: 0.0,
            p50: -2.5,
            p99: -2.5,
        };
        assert_eq!(s, expected, "expected {expected:?}, got {s:?}");
    }

    #[test]
    fn large_offset_two_pass() {
        // x = 1e9 + d with d cycling through (−5..=5)·0.125 (exact in binary),
        // n = 100_001 = 11·9091: mean = 1e9 exactly,
        // sample variance = 9091·Σ d² / (n−1) = 9091·1.71875/100000 = 0.1562515625.
        let n = 100_001usize;
        let v: Vec<f64> = (0..n)
            .map(|i| 1e9 + ((i % 11) as f64 - 5.0) * 0.125)
            .collect();
        let s = Summary::from_values(&v).unwrap();
        close(s.mean, 1e9, 1e-15, "mean");
        close(s.std_dev, 0.1562515625f64.sqrt(), 1e-12, "std_dev");
    }

    #[test]
    fn extreme_magnitudes_stay_finite() {
        // Huge: std of {a, −a, a, −a} with a = 1e300 is a·√(4/3).
        let a = 1e300;
        let s = Summary::from_values(&[a, -a, a, -a]).unwrap();
        close(s.std_dev, a * (4.0f64 / 3.0).sqrt(), 1e-15, "huge std_dev");
        assert_eq!(s.mean, 0.0, "huge mean: expected 0, got {:?}", s.mean);
        let s = Summary::from_values(&[f64::MAX, f64::MAX, f64::MAX]).unwrap();
        assert_eq!(s.mean, f64::MAX, "expected MAX, got {:?}", s.mean);
        assert_eq!(s.std_dev, 0.0, "expected 0, got {:?}", s.std_dev);
        // Tiny (subnormal-range squares): {0, b} has sample std b/√2.
        let b = 1e-200;
        let s = Summary::from_values(&[0.0, b]).unwrap();
        close(s.std_dev, b / 2f64.sqrt(), 1e-15, "tiny std_dev");
        let t = 5e-324; // smallest subnormal
        let s = Summary::from_values(&[t, t]).unwrap();
        assert_eq!((s.mean, s.std_dev), (t, 0.0), "got {s:?}");
        let s = Summary::from_values(&[0.0, 0.0]).unwrap();
        assert_eq!((s.mean, s.std_dev), (0.0, 0.0), "got {s:?}");
    }

    #[test]
    fn errors() {
        let e = Summary::from_values(&[]).unwrap_err();
        assert_eq!(e, StatsError::Empty, "expected Empty, got {e:?}");
        for (i, bad) in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY]
            .into_iter()
            .enumerate()
        {
            let mut v = vec![1.0; 5];
            v[i + 1] = bad;
            v[4] = f64::NAN; // only the first bad index is reported
            let e = Summary::from_values(&v).unwrap_err();
            assert!(
                matches!(e, StatsError::NonFinite { index, .. } if index == i + 1),
                "expected NonFinite at {}, got {e:?}",
                i + 1
            );
            assert!(
                e.to_string().contains(&format!("index {}", i + 1)),
                "got {e}"
            );
        }
    }
}
