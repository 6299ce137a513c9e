//! Fixed-width histograms with underflow / overflow counts.
//!
//! # Definition
//!
//! A histogram over `[lo, hi]` with `B` bins has edges
//!
//! ```text
//! e_i = lo + (hi − lo) · i / B      for i = 0, …, B − 1,     e_B = hi
//! ```
//!
//! (evaluated left to right in `f64`, each clamped to `≤ hi`; the sequence is
//! non-decreasing). Bin `i < B − 1` counts values with `e_i ≤ x < e_{i+1}`;
//! the last bin is closed, `e_{B−1} ≤ x ≤ hi`, so the maximum lands in it (as
//! in `numpy.histogram`). Values `x < lo` (including `−∞`) count in
//! [`below`](Histogram::below), values `x > hi` (including `+∞`) in
//! [`above`](Histogram::above), and NaN in [`nan`](Histogram::nan); no value
//! is ever dropped. Bin membership is decided against exactly the edges
//! returned by [`Histogram::bin_edges`], so the two are always consistent.

use serde::{Deserialize, Serialize};

use crate::error::StatsError;

/// Fixed-width histogram with `counts.len()` bins over `[lo, hi]`. See the
/// [module docs](self) for the binning rule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Histogram {
    /// Lower bound (left edge of the first bin).
    pub lo: f64,
    /// Upper bound (right edge of the last bin, inclusive).
    pub hi: f64,
    /// Per-bin counts.
    pub counts: Vec<u64>,
    /// Number of values `< lo` (including `−∞`).
    pub below: u64,
    /// Number of values `> hi` (including `+∞`).
    pub above: u64,
    /// Number of NaN values added.
    pub nan: u64,
}

impl Histogram {
    /// Largest accepted bin count, `2^24`.
    pub const MAX_BINS: usize = 1 << 24;

    /// An empty histogram with `bins` equal-width bins over `[lo, hi]`.
    ///
    /// # Errors
    ///
    /// [`StatsError::BadHistogramRange`] unless `lo`, `hi` and `hi − lo` are
    /// finite with `lo < hi`; [`StatsError::BadHistogramBins`] unless
    /// `1 ≤ bins ≤ MAX_BINS` (also if the allocation fails).
    pub fn new(lo: f64, hi: f64, bins: usize) -> Result<Histogram, StatsError> {
        if !(lo.is_finite() && hi.is_finite() && lo < hi && (hi - lo).is_finite()) {
            return Err(StatsError::BadHistogramRange { lo, hi });
        }
        if bins == 0 || bins > Self::MAX_BINS {
            return Err(StatsError::BadHistogramBins {
                bins,
                max_bins: Self::MAX_BINS,
            });
        }
        let mut counts = Vec::new();
        counts
            .try_reserve_exact(bins)
            .map_err(|_| StatsError::BadHistogramBins {
                bins,
                max_bins: Self::MAX_BINS,
            })?;
        counts.resize(bins, 0);
        Ok(Histogram {
            lo,
            hi,
            counts,
            below: 0,
            above: 0,
            nan: 0,
        })
    }

    /// Histogram of `values` over their own range `[min, max]` with `bins`
    /// bins; the maximum lands in the last bin, so `below = above = 0`.
    /// If all values are equal to `v`, the range is widened to
    /// `[v − d, v + d]` with `d = max(0.5, |v|/2)` (NumPy uses `d = 0.5`).
    ///
    /// # Errors
    ///
    /// [`StatsError::Empty`], [`StatsError::NonFinite`] (first bad index),
    /// [`StatsError::BadHistogramBins`], or [`StatsError::BadHistogramRange`]
    /// if `max − min` (or the widened range) overflows.
    pub fn from_values(values: &[f64], bins: usize) -> Result<Histogram, StatsError> {
        crate::sample::validate(values)?;
        let (mut lo, mut hi) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
                (lo.min(x), hi.max(x))
            });
        if lo == hi {
            let d = (0.5f64).max(lo.abs() * 0.5);
            (lo, hi) = (lo - d, hi + d);
        }
        let mut h = Histogram::new(lo, hi, bins)?;
        for &x in values {
            h.add(x);
        }
        Ok(h)
    }

    /// Number of bins.
    pub fn bins(&self) -> usize {
        self.counts.len()
    }

    /// Total number of values added (bins + below + above + nan), saturating.
    pub fn total(&self) -> u64 {
        self.counts
            .iter()
            .fold(0u64, |a, &c| a.saturating_add(c))
            .saturating_add(self.below)
            .saturating_add(self.above)
            .saturating_add(self.nan)
    }

    /// Edge `e_i`, `0 ≤ i ≤ bins` (see module docs).
    fn edge(&self, i: usize) -> f64 {
        let b = self.counts.len();
        if i >= b {
            self.hi
        } else {
            (self.lo + (self.hi - self.lo) * i as f64 / b as f64).min(self.hi)
        }
    }

    /// The `bins + 1` bin edges `e_0 = lo, …, e_B = hi`.
    pub fn bin_edges(&self) -> Vec<f64> {
        (0..=self.counts.len()).map(|i| self.edge(i)).collect()
    }

    /// Index of the bin that `x` falls in, or `None` if `x` is NaN or outside
    /// `[lo, hi]`.
    pub fn bin_index(&self, x: f64) -> Option<usize> {
        let b = self.counts.len();
        if b == 0 || x.is_nan() || x < self.lo || x > self.hi {
            return None;
        }
        let t = (x - self.lo) / (self.hi - self.lo);
        // Saturating float→int cast, then correct against the exact edges.
        let mut i = ((t * b as f64) as usize).min(b - 1);
        while i > 0 && x < self.edge(i) {
            i -= 1;
        }
        while i + 1 < b && x >= self.edge(i + 1) {
            i += 1;
        }
        Some(i)
    }

    /// Counts one value (NaN into [`nan`](Self::nan), out-of-range values into
    /// [`below`](Self::below) / [`above`](Self::above)). Counts saturate.
    pub fn add(&mut self, x: f64) {
        let slot = if x.is_nan() {
            &mut self.nan
        } else if x < self.lo {
            &mut self.below
        } else if x > self.hi {
            &mut self.above
        } else {
            match self.bin_index(x).and_then(|i| self.counts.get_mut(i)) {
                Some(c) => c,
                None => &mut self.nan,
            }
        };
        *slot = slot.saturating_add(1);
    }

    /// Adds every value of `values`.
    pub fn add_all(&mut self, values: &[f64]) {
        for &x in values {
            self.add(x);
        }
    }

    /// Adds the counts of `other` into `self` (e.g. per-thread histograms).
    ///
    /// # Errors
    ///
    /// [`StatsError::HistogramMismatch`] unless `lo`, `hi` and the bin count
    /// are identical; `self` is then unchanged.
    pub fn merge(&mut self, other: &Histogram) -> Result<(), StatsError> {
        if self.lo != other.lo || self.hi != other.hi || self.counts.len() != other.counts.len() {
            return Err(StatsError::HistogramMismatch);
        }
        for (a, &b) in self.counts.iter_mut().zip(&other.counts) {
            *a = a.saturating_add(b);
        }
        self.below = self.below.saturating_add(other.below);
        self.above = self.above.saturating_add(other.above);
        self.nan = self.nan.saturating_add(other.nan);
        Ok(())
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn fixed_range_counts_and_edges() {
        let mut h = Histogram::new(0.0, 10.0, 5).unwrap();
        let data = [-1.0, 0.0, 1.999, 2.0, 3.5, 9.99, 10.0, 10.0001];
        h.add_all(&data);
        h.add(f64::NAN);
        h.add(f64::INFINITY);
        h.add(f64::NEG_INFINITY);
        // np.histogram([-1,0,1.999,2,3.5,9.99,10,10.0001], bins=5, range=(0,10))
        //   -> counts [2, 2, 0, 0, 2], edges [0, 2, 4, 6, 8, 10]
        let expected_edges = [0.0, 2.0, 4.0, 6.0, 8.0, 10.0];
        assert_eq!(
            h.bin_edges(),
            expected_edges,
            "edges: expected {expected_edges:?}, got {:?}",
            h.bin_edges()
        );
        assert_eq!(
            h.counts,
            [2, 2, 0, 0, 2],
            "counts: expected [2, 2, 0, 0, 2], got {:?}",
            h.counts
        );
        assert_eq!(
            (h.below, h.above, h.nan),
            (2, 2, 1),
            "below/above/nan: got {:?}",
            (h.below, h.above, h.nan)
        );
        assert_eq!(h.total(), 11, "total: expected 11, got {}", h.total());
        assert_eq!(h.bins(), 5, "bins");
        assert_eq!(h.bin_index(2.0), Some(1), "2.0 is the left edge of bin 1");
        assert_eq!(h.bin_index(10.0), Some(4), "hi is in the last bin");
        assert_eq!(h.bin_index(-0.1), None, "below lo");
    }

    #[test]
    fn from_values_matches_numpy() {
        let v = [0.5, 1.25, 1.5, 2.0, 3.75, 4.0, 4.0, 6.5];
        let h = Histogram::from_values(&v, 4).unwrap();
        // np.histogram([0.5,1.25,1.5,2.0,3.75,4.0,4.0,6.5], bins=4)
        //   -> counts [3, 1, 3, 1], edges [0.5, 2.0, 3.5, 5.0, 6.5]
        assert_eq!(
            h.counts,
            [3, 1, 3, 1],
            "counts: expected [3, 1, 3, 1], got {:?}",
            h.counts
        );
        assert_eq!(
            h.bin_edges(),
            [0.5, 2.0, 3.5, 5.0, 6.5],
            "edges: got {:?}",
            h.bin_edges()
        );
        assert_eq!((h.below, h.above, h.nan), (0, 0, 0), "no outliers");

        let v: Vec<f64> = (1..=10).map(|i| f64::from(i) / 10.0).collect();
        let h = Histogram::from_values(&v, 3).unwrap();
        // np.histogram([0.1,0.2,...,1.0], bins=3) -> counts [3, 3, 4], edges [0.1, 0.4, 0.7, 1.0]
        assert_eq!(
            h.counts,
            [3, 3, 4],
            "counts: expected [3, 3, 4], got {:?}",
            h.counts
        );
        assert_eq!(
            h.bin_edges(),
            [0.1, 0.4, 0.7, 1.0],
            "edges: got {:?}",
            h.bin_edges()
        );
    }

    #[test]
    fn from_values_constant_data() {
        let h = Histogram::from_values(&[3.0, 3.0, 3.0], 2).unwrap();
        assert_eq!(
            (h.lo, h.hi),
            (1.5, 4.5),
            "widened range: got {:?}",
            (h.lo, h.hi)
        );
        assert_eq!(
            h.counts,
            [0, 3],
            "3.0 is the middle edge → bin 1, got {:?}",
            h.counts
        );
        let h = Histogram::from_values(&[0.0], 1).unwrap();
        assert_eq!(
            (h.lo, h.hi, h.counts.clone()),
            (-0.5, 0.5, vec![1]),
            "got {h:?}"
        );
    }

    #[test]
    fn bins_consistent_with_edges() {
        // Awkward decimal range: bin membership must agree with bin_edges() exactly.
        let mut h = Histogram::new(0.1, 0.7, 7).unwrap();
        let edges = h.bin_edges();
        assert!(
            edges.windows(2).all(|w| w[0] <= w[1]),
            "edges not monotone: {edges:?}"
        );
        assert_eq!((edges[0], edges[7]), (0.1, 0.7), "end edges: got {edges:?}");
        let mut xs: Vec<f64> = (0..=6000)
            .map(|i| 0.1 + 0.6 * f64::from(i) / 6000.0)
            .collect();
        // Each edge and its neighbouring floats.
        for &e in &edges {
            xs.extend([
                e,
                f64::from_bits(e.to_bits() - 1),
                f64::from_bits(e.to_bits() + 1),
            ]);
        }
        for &x in &xs {
            match h.bin_index(x) {
                Some(i) => {
                    let last = i == 6;
                    assert!(
                        edges[i] <= x && (x < edges[i + 1] || (last && x <= edges[7])),
                        "x={x:?}: got bin {i} with edges [{:?}, {:?})",
                        edges[i],
                        edges[i + 1]
                    );
                }
                None => assert!(!(0.1..=0.7).contains(&x), "x={x:?} in range but no bin"),
            }
            h.add(x);
        }
        assert_eq!(
            h.total(),
            xs.len() as u64,
            "total: expected {}, got {}",
            xs.len(),
            h.total()
        );
    }

    #[test]
    fn merge() {
        let mut a = Histogram::new(0.0, 1.0, 4).unwrap();
        let mut b = a.clone();
        a.add_all(&[0.1, 0.6, -1.0]);
        b.add_all(&[0.1, 0.9, 2.0, f64::NAN]);
        a.merge(&b).unwrap();
        assert_eq!(a.counts, [2, 0, 1, 1], "merged counts: got {:?}", a.counts);
        assert_eq!((a.below, a.above, a.nan), (1, 1, 1), "merged outliers");
        let other = Histogram::new(0.0, 1.0, 5).unwrap();
        let before = a.clone();
        let e = a.merge(&other).unwrap_err();
        assert_eq!(
            e,
            StatsError::HistogramMismatch,
            "expected HistogramMismatch, got {e:?}"
        );
        assert_eq!(a, before, "unchanged after failed merge");
        let e = a.merge(&Histogram::new(0.0, 2.0, 4).unwrap()).unwrap_err();
        assert_eq!(
            e,
            StatsError::HistogramMismatch,
            "expected HistogramMismatch, got {e:?}"
        );
    }

    #[test]
    fn errors() {
        for (lo, hi) in [
            (1.0, 1.0),
            (2.0, 1.0),
            (f64::NAN, 1.0),
            (0.0, f64::NAN),
            (0.0, f64::INFINITY),
            (f64::NEG_INFINITY, 0.0),
            (-f64::MAX, f64::MAX), // width overflows
        ] {
            let e = Histogram::new(lo, hi, 3).unwrap_err();
            assert!(
                matches!(e, StatsError::BadHistogramRange { .. }),
                "({lo}, {hi}): expected BadHistogramRange, got {e:?}"
            );
        }
        for bins in [0, Histogram::MAX_BINS + 1, usize::MAX] {
            let e = Histogram::new(0.0, 1.0, bins).unwrap_err();
            assert_eq!(
                e,
                StatsError::BadHistogramBins {
                    bins,
                    max_bins: Histogram::MAX_BINS
                },
                "bins={bins}: got {e:?}"
            );
        }
        let e = Histogram::from_values(&[], 3).unwrap_err();
        assert_eq!(e, StatsError::Empty, "expected Empty, got {e:?}");
        let e = Histogram::from_values(&[1.0, f64::INFINITY], 3).unwrap_err();
        assert!(
            matches!(e, StatsError::NonFinite { index: 1, .. }),
            "expected NonFinite at 1, got {e:?}"
        );
        let e = Histogram::from_values(&[1.0, 2.0], 0).unwrap_err();
        let max_bins = Histogram::MAX_BINS;
        assert_eq!(
            e,
            StatsError::BadHistogramBins { bins: 0, max_bins },
            "got {e:?}"
        );
        let e = Histogram::from_values(&[-f64::MAX, f64::MAX], 2).unwrap_err();
        assert!(
            matches!(e, StatsError::BadHistogramRange { .. }),
            "got {e:?}"
        );
        let e = Histogram::from_values(&[f64::MAX], 2).unwrap_err();
        assert!(
            matches!(e, StatsError::BadHistogramRange { .. }),
            "widened overflow: got {e:?}"
        );
    }
}
