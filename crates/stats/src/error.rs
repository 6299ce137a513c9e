//! Error type shared by all statistics routines.

/// Errors reported by `marsnet-stats`. No routine in this crate panics; every
/// invalid input maps to one of these variants.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StatsError {
    /// The input contained no values, but at least one is required.
    #[error("empty input: at least one value is required")]
    Empty,
    /// A value was NaN or infinite.
    #[error("non-finite value {value} at index {index}")]
    NonFinite {
        /// 0-based index of the first non-finite value (for
        /// [`Accumulator::try_push`](crate::Accumulator::try_push): the number
        /// of values accumulated before it).
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// A requested percentile was NaN or outside `[0, 100]`.
    #[error("percentile {p} is outside [0, 100]")]
    PercentileOutOfRange {
        /// The requested percentile.
        p: f64,
    },
    /// [`percentile`](crate::percentile()) was given data that is not sorted
    /// ascending.
    #[error("input is not sorted ascending: element {index} is smaller than element {}", index.saturating_sub(1))]
    NotSorted {
        /// 0-based index `i ≥ 1` of the first element with `x[i] < x[i−1]`.
        index: usize,
    },
    /// Histogram bounds must be finite with `lo < hi` and a finite width
    /// `hi − lo`.
    #[error("invalid histogram range [{lo}, {hi}]: need finite lo < hi with finite hi - lo")]
    BadHistogramRange {
        /// Requested lower bound.
        lo: f64,
        /// Requested upper bound.
        hi: f64,
    },
    /// Histogram bin count must be in `1..=max_bins`
    /// (`Histogram::MAX_BINS`).
    #[error("invalid histogram bin count {bins}: need 1..={max_bins}")]
    BadHistogramBins {
        /// Requested number of bins.
        bins: usize,
        /// The largest bin count allowed.
        max_bins: usize,
    },
    /// Two histograms with different `lo`, `hi` or bin count cannot be merged.
    #[error("histogram layouts differ: cannot merge")]
    HistogramMismatch,
    /// Two inputs that must have the same length (or dimension) do not.
    #[error("length mismatch: {what} has length {got}, expected {expected}")]
    LengthMismatch {
        /// Which input is wrong (e.g. `"mean vector"`, `"f_ab"`).
        what: &'static str,
        /// Required length.
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// Too few values for the requested statistic.
    #[error("too few values: {got} given, at least {needed} required")]
    TooFewValues {
        /// Minimum number of values.
        needed: usize,
        /// Number of values given.
        got: usize,
    },
    /// A matrix that must be square is not.
    #[error("matrix is {rows}x{cols}, but a square matrix is required")]
    NotSquare {
        /// Number of rows.
        rows: usize,
        /// Number of columns.
        cols: usize,
    },
    /// A matrix entry was NaN or infinite.
    #[error("non-finite matrix entry {value} at ({row}, {col})")]
    NonFiniteEntry {
        /// 0-based row of the first non-finite entry (column-major scan).
        row: usize,
        /// 0-based column.
        col: usize,
        /// The offending value.
        value: f64,
    },
    /// A covariance matrix is not symmetric to within its tolerance.
    #[error(
        "matrix is not symmetric: entry ({row}, {col}) = {upper} but ({col}, {row}) = {lower} \
         (tolerance {tolerance:e})"
    )]
    NotSymmetric {
        /// 0-based row of the first offending pair (`row < col`).
        row: usize,
        /// 0-based column.
        col: usize,
        /// Entry `(row, col)`.
        upper: f64,
        /// Entry `(col, row)`.
        lower: f64,
        /// Largest accepted `|upper − lower|`.
        tolerance: f64,
    },
    /// A covariance matrix has an eigenvalue below `−tolerance`.
    #[error(
        "covariance matrix is not positive semi-definite: most negative eigenvalue \
         {min_eigenvalue:e} < -{tolerance:e}"
    )]
    NotPositiveSemiDefinite {
        /// The most negative eigenvalue.
        min_eigenvalue: f64,
        /// Eigenvalues `≥ −tolerance` are accepted (and clamped to 0);
        /// `tolerance = 1e-12 · trace`.
        tolerance: f64,
    },
    /// An estimator would divide by a zero (or non-positive) variance.
    #[error("{what} has zero variance")]
    ZeroVariance {
        /// Which sample (e.g. `"pooled f_a, f_b"`).
        what: &'static str,
    },
    /// A shard specification `K/N` was malformed or out of range.
    #[error("invalid shard {spec:?}: {reason}")]
    BadShard {
        /// The input as given.
        spec: String,
        /// What is wrong with it.
        reason: &'static str,
    },
}
