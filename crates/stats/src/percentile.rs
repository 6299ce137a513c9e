//! Percentiles by linear interpolation between closest ranks.
//!
//! # Definition
//!
//! Hyndman & Fan (1996) type 7, identical to NumPy's default
//! `np.percentile(x, p, method="linear")`. For data sorted ascending as
//! `x[0] ≤ x[1] ≤ … ≤ x[n−1]` (0-based) and `p ∈ [0, 100]`:
//!
//! ```text
//! h    = (n − 1) · p / 100
//! j    = ⌊h⌋,   g = h − j
//! P(p) = x[j] + g · (x[j+1] − x[j])      if j + 1 < n
//! P(p) = x[n−1]                          if j = n − 1  (i.e. p = 100, or n = 1)
//! ```
//!
//! Consequences: `P(0) = x[0]` (min), `P(100) = x[n−1]` (max), `P(50)` is the
//! median (mean of the two middle values for even `n`), and `P` is
//! continuous and non-decreasing in `p`. The computed value is additionally
//! clamped to `[x[j], x[j+1]]` so rounding can never leave the bracketing
//! pair. If `x[j+1] − x[j]` overflows (only for magnitudes near `f64::MAX`)
//! the equivalent form `(1 − g)·x[j] + g·x[j+1]` is used instead.
//!
//! NumPy evaluates the same interpolation with a slightly different (but
//! mathematically equal) expression when `g ≥ 0.5`, so results agree with
//! NumPy to within an ulp or so, not always bit for bit.

use crate::error::StatsError;
use crate::sample::validate;

/// Percentile `p ∈ [0, 100]` of `sorted` (ascending), by linear interpolation
/// between closest ranks (Hyndman & Fan type 7, NumPy's default `"linear"`):
/// `h = (n−1)·p/100`, value `= x[⌊h⌋] + (h − ⌊h⌋)(x[⌊h⌋+1] − x[⌊h⌋])`.
/// See the [module docs](self) for the precise definition.
///
/// The input is validated in `O(n)`: it must be non-empty, all finite and
/// sorted ascending. To take several percentiles of unsorted data use
/// [`percentiles`], which sorts once.
///
/// # Errors
///
/// [`StatsError::Empty`], [`StatsError::NonFinite`], [`StatsError::NotSorted`]
/// or [`StatsError::PercentileOutOfRange`] (NaN or outside `[0, 100]`).
pub fn percentile(sorted: &[f64], p: f64) -> Result<f64, StatsError> {
    validate(sorted)?;
    if let Some(i) = (1..sorted.len()).find(|&i| sorted[i] < sorted[i - 1]) {
        return Err(StatsError::NotSorted { index: i });
    }
    check_p(p)?;
    Ok(percentile_unchecked(sorted, p))
}

/// Percentiles `ps` (each in `[0, 100]`) of unsorted `values`, in the order of
/// `ps`. Sorts one copy of `values` (total order) and applies the same
/// definition as [`percentile`]. An empty `ps` yields an empty vector
/// (the values are still validated).
///
/// # Errors
///
/// [`StatsError::Empty`], [`StatsError::NonFinite`] (index into `values`) or
/// [`StatsError::PercentileOutOfRange`] for the first bad entry of `ps`.
pub fn percentiles(values: &[f64], ps: &[f64]) -> Result<Vec<f64>, StatsError> {
    validate(values)?;
    for &p in ps {
        check_p(p)?;
    }
    let mut sorted = values.to_vec();
    sorted.sort_unstable_by(f64::total_cmp);
    Ok(ps
        .iter()
        .map(|&p| percentile_unchecked(&sorted, p))
        .collect())
}

/// Rejects NaN and values outside `[0, 100]`.
pub(crate) fn check_p(p: f64) -> Result<(), StatsError> {
    if (0.0..=100.0).contains(&p) {
        Ok(())
    } else {
        Err(StatsError::PercentileOutOfRange { p })
    }
}

/// Type-7 percentile of non-empty, finite, ascending `sorted`, `p ∈ [0, 100]`.
/// Returns NaN instead of panicking if called with an empty slice.
pub(crate) fn percentile_unchecked(sorted: &[f64], p: f64) -> f64 {
    let n = sorted.len();
    let Some(&last) = sorted.last() else {
        return f64::NAN;
    };
    let h = (n - 1) as f64 * p / 100.0;
    // `as` saturates; h ≥ 0 so this is ⌊h⌋, clamped to the last index.
    let j = (h.floor() as usize).min(n - 1);
    if j + 1 >= n {
        return last;
    }
    let (a, b) = (sorted[j], sorted[j + 1]);
    let g = h - j as f64;
    if g <= 0.0 {
        return a;
    }
    let diff = b - a;
    let v = if diff.is_finite() {
        a + g * diff
    } else {
        (1.0 - g) * a + g * b
    };
    // Never panics (unlike `clamp`), even if called with a > b.
    v.max(a).min(b)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    /// |got − expected| ≤ tol·max(1, |expected|), with an expected-vs-got message.
    fn close(got: f64, expected: f64, tol: f64, what: &str) {
        assert!(
            (got - expected).abs() <= tol * expected.abs().max(1.0),
            "{what}: expected {expected:?}, got {got:?} (diff {:e})",
            got - expected
        );
    }

    const PS: [f64; 8] = [0.0, 10.0, 25.0, 50.0, 75.0, 90.0, 99.0, 100.0];

    /// Checks `percentile` (on sorted data) and `percentiles` (on `data` as given)
    /// against NumPy literals.
    fn check_against_numpy(data: &[f64], ps: &[f64], expected: &[f64]) {
        let mut sorted = data.to_vec();
        sorted.sort_by(f64::total_cmp);
        let batch = percentiles(data, ps).unwrap();
        assert_eq!(
            batch.len(),
            ps.len(),
            "length: expected {}, got {}",
            ps.len(),
            batch.len()
        );
        for ((&p, &e), &b) in ps.iter().zip(expected).zip(&batch) {
            let single = percentile(&sorted, p).unwrap();
            close(single, e, 1e-14, &format!("percentile({data:?}, {p})"));
            close(b, e, 1e-14, &format!("percentiles({data:?})[p={p}]"));
        }
    }

    #[test]
    fn numpy_four_values() {
        // np.percentile([1,2,3,4], [0,10,25,50,75,90,99,100], method="linear")
        let expected = [1.0, 1.3, 1.75, 2.5, 3.25, 3.7, 3.9699999999999998, 4.0];
        check_against_numpy(&[1.0, 2.0, 3.0, 4.0], &PS, &expected);
    }

    #[test]
    fn numpy_five_values() {
        // np.percentile([15,20,35,40,50], [0,10,25,50,75,90,99,100], method="linear")
        let expected = [15.0, 17.0, 20.0, 35.0, 40.0, 46.0, 49.6, 50.0];
        check_against_numpy(&[15.0, 20.0, 35.0, 40.0, 50.0], &PS, &expected);
    }

    #[test]
    fn numpy_unsorted_mixed_sign() {
        let data = [3.5, -1.25, 7.0, 2.0, 10.5, 0.0, 4.75];
        // np.percentile([3.5,-1.25,7.0,2.0,10.5,0.0,4.75], [0,10,25,50,75,90,99,100], method="linear")
        let expected = [
            -1.25,
            -0.4999999999999999,
            1.0,
            3.5,
            5.875,
            8.400000000000002,
            10.29,
            10.5,
        ];
        check_against_numpy(&data, &PS, &expected);
        // np.percentile(same, [33.3, 66.7, 12.5], method="linear")
        check_against_numpy(
            &data,
            &[33.3, 66.7, 12.5],
            &[1.9959999999999996, 4.754500000000002, -0.3125],
        );
    }

    #[test]
    fn numpy_one_and_two_values() {
        // np.percentile([42.0], [...], method="linear") -> all 42.0
        check_against_numpy(&[42.0], &PS, &[42.0; 8]);
        // np.percentile([1.0, 3.0], [0,10,25,50,75,90,99,100], method="linear")
        let expected = [1.0, 1.2, 1.5, 2.0, 2.5, 2.8, 2.98, 3.0];
        check_against_numpy(&[3.0, 1.0], &PS, &expected);
    }

    #[test]
    fn uniform_grid_percentile_equals_p_over_100() {
        // x_i = i/(n−1), i = 0..n−1: the type-7 percentile is exactly p/100.
        let n = 100_001usize;
        let grid: Vec<f64> = (0..n).map(|i| i as f64 / (n - 1) as f64).collect();
        // Deterministic shuffle (i·k mod n with gcd(k, n) = 1) for `percentiles`.
        let k = 7919usize;
        let shuffled: Vec<f64> = (0..n).map(|i| grid[(i * k) % n]).collect();
        let ps: Vec<f64> = (0..=200)
            .map(|i| i as f64 * 0.5)
            .chain([0.1, 1.0 / 3.0, 12.345, 99.9, 99.99])
            .collect();
        let batch = percentiles(&shuffled, &ps).unwrap();
        for (&p, &b) in ps.iter().zip(&batch) {
            let single = percentile(&grid, p).unwrap();
            close(single, p / 100.0, 1e-14, &format!("grid percentile({p})"));
            close(b, p / 100.0, 1e-14, &format!("grid percentiles[{p}]"));
        }
    }

    #[test]
    fn extreme_magnitudes_do_not_overflow() {
        let data = [-f64::MAX, f64::MAX];
        let got = percentile(&data, 50.0).unwrap();
        assert!(
            got.abs() <= 1e300,
            "median of ±MAX: expected ~0, got {got:?}"
        );
        let got = percentile(&data, 75.0).unwrap();
        close(got / f64::MAX, 0.5, 1e-15, "p75 of ±MAX / MAX");
        let got = percentile(&data, 100.0).unwrap();
        assert_eq!(got, f64::MAX, "p100: expected MAX, got {got:?}");
    }

    #[test]
    fn result_stays_within_bracket() {
        let data = [0.1, 0.1 + f64::EPSILON, 0.7, 0.7, 1e16, 1e16 + 2.0];
        for i in 0..=1000 {
            let p = i as f64 / 10.0;
            let v = percentile(&data, p).unwrap();
            let h = 5.0 * p / 100.0;
            let j = (h.floor() as usize).min(5);
            let hi = data[(j + 1).min(5)];
            assert!(
                data[j] <= v && v <= hi,
                "p={p}: expected value in [{}, {hi}], got {v}",
                data[j]
            );
        }
    }

    #[test]
    fn errors() {
        let e = percentile(&[], 50.0).unwrap_err();
        assert_eq!(e, StatsError::Empty, "expected Empty, got {e:?}");
        let e = percentiles(&[], &[50.0]).unwrap_err();
        assert_eq!(e, StatsError::Empty, "expected Empty, got {e:?}");

        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let e = percentile(&[1.0, 2.0, bad], 50.0).unwrap_err();
            assert!(
                matches!(e, StatsError::NonFinite { index: 2, .. }),
                "expected NonFinite at 2, got {e:?}"
            );
            let e = percentiles(&[1.0, bad, 2.0], &[50.0]).unwrap_err();
            assert!(
                matches!(e, StatsError::NonFinite { index: 1, .. }),
                "expected NonFinite at 1, got {e:?}"
            );
        }

        let e = percentile(&[1.0, 3.0, 2.0], 50.0).unwrap_err();
        assert_eq!(
            e,
            StatsError::NotSorted { index: 2 },
            "expected NotSorted{{2}}, got {e:?}"
        );
        // Equal neighbours (incl. −0.0 vs 0.0) are sorted.
        let got = percentile(&[0.0, -0.0, 1.0], 0.0).unwrap();
        assert_eq!(got, 0.0, "expected 0.0, got {got:?}");

        for p in [
            -1e-12,
            100.000_000_1,
            f64::NAN,
            f64::INFINITY,
            -f64::INFINITY,
        ] {
            let e = percentile(&[1.0], p).unwrap_err();
            assert!(
                matches!(e, StatsError::PercentileOutOfRange { .. }),
                "p={p}: expected PercentileOutOfRange, got {e:?}"
            );
            let e = percentiles(&[1.0, 2.0], &[50.0, p]).unwrap_err();
            assert!(
                matches!(e, StatsError::PercentileOutOfRange { .. }),
                "p={p}: expected PercentileOutOfRange, got {e:?}"
            );
        }
        let got = percentiles(&[1.0], &[]).unwrap();
        assert!(got.is_empty(), "expected empty vec, got {got:?}");
        // Display never panics and names the problem.
        let msg = StatsError::NotSorted { index: 0 }.to_string();
        assert!(msg.contains("not sorted"), "got {msg}");
    }
}
