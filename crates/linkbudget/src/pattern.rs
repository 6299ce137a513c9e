//! Antenna gain patterns `G(cone, clock)` in dBic, tabulated on a regular grid and interpolated
//! bilinearly.
//!
//! # Model
//!
//! An antenna's gain toward a direction is given in the antenna's own frame by two angles:
//!
//! * the **cone** angle `θ ∈ [0°, 180°]` from the antenna boresight (`θ = 0`) — for the InSight
//!   backshell wrap-around patch antenna (WPA) boresight is the backshell apex, i.e. the
//!   parachute-can direction, and `θ = 180°` points through the heat shield;
//! * the **clock** angle `φ ∈ [0°, 360°)` about boresight, measured from an antenna-frame
//!   reference axis.
//!
//! The gain is tabulated at the nodes of a regular grid `θ_0 = 0 < θ_1 < … < θ_{n−1} = 180`,
//! `0 ≤ φ_0 < φ_1 < … < φ_{m−1} < 360` (row-major: `gains[i·m + j] = G(θ_i, φ_j)`), in dBic
//! (dB relative to an isotropic circularly polarized antenna — for a linearly polarized pattern,
//! dBi; the polarization mismatch belongs to
//! [`LinkParams::polarization_loss_db`](crate::budget::LinkParams::polarization_loss_db)).
//! Between nodes the gain *in dB* is interpolated bilinearly: with
//! `θ_i ≤ θ ≤ θ_{i+1}`, `φ_j ≤ φ ≤ φ_{j+1}`, `t = (θ − θ_i)/(θ_{i+1} − θ_i)` and
//! `u = (φ − φ_j)/(φ_{j+1} − φ_j)`,
//!
//! ```text
//! G(θ, φ) = (1−t)(1−u)·G_{i,j} + (1−t)u·G_{i,j+1} + t(1−u)·G_{i+1,j} + t·u·G_{i+1,j+1}
//! ```
//!
//! The clock axis is periodic: the query clock angle is reduced modulo 360° first, and between
//! the last column `φ_{m−1}` and `φ_0 + 360°` (the "seam") the interpolation runs between
//! column `m−1` and column `0`. The cone angle is clamped to `[0°, 180°]`. An **axisymmetric**
//! pattern is the special case of a single clock column: the gain is independent of clock.
//!
//! Interpolating in dB (rather than in linear power) is the usual practice for measured or
//! simulated pattern cuts (e.g. the pattern files used in JPL telecom link analyses such as
//! Wallace et al., "Orbiters, CubeSats, and Radio Telescopes, Oh My; EDL Communications for the
//! 2018 InSight Mars Lander"); it keeps deep nulls from being filled in by their neighbours.
//!
//! # Files
//!
//! [`GainPattern::from_csv`] reads two formats, told apart by the header line (the first line
//! that is neither blank nor a `#` comment; whitespace around fields is allowed):
//!
//! * `cone_deg,gain_dbic` — **axisymmetric**: one row per cone angle, in strictly increasing
//!   order, from 0 to 180.
//! * `cone_deg,clock_deg,gain_dbic` — **long format**: one row per grid point, every
//!   (cone, clock) pair of the grid exactly once, in any row order. The grid axes are the
//!   distinct cone and clock values found.
//!
//! Lines whose first non-blank character is `#` are comments; blank lines are ignored. The text
//! is split and its numbers parsed by the shared located-error reader
//! [`marsnet_scenario::table`] (header, field counts, numbers); the pattern's own checks (angle
//! ranges, order, grid completeness) follow. Every error names the source, the 1-based line
//! number where there is one, and the problem (see [`PatternError`]). The stand-in patterns
//! shipped in `configs/antennas/` use these formats.

use std::path::Path;

use marsnet_scenario::table::{Columns, TableError, TableLayout, TextTable, read_text};

/// Header of the axisymmetric CSV format.
pub const CSV_HEADER_AXISYMMETRIC: &str = "cone_deg,gain_dbic";

/// Header of the long (cone, clock, gain) CSV format.
pub const CSV_HEADER_LONG: &str = "cone_deg,clock_deg,gain_dbic";

/// Description of the accepted headers, used in error messages.
const CSV_HEADER_EXPECTED: &str =
    "`cone_deg,gain_dbic` (axisymmetric) or `cone_deg,clock_deg,gain_dbic` (long format)";

/// The layout of a pattern file for the shared table reader.
const LAYOUT: TableLayout = TableLayout::csv("CSV", CSV_HEADER_EXPECTED);

/// Columns of the axisymmetric format (as [`CSV_HEADER_AXISYMMETRIC`]).
const AXISYMMETRIC_COLUMNS: [&str; 2] = ["cone_deg", "gain_dbic"];

/// Columns of the long format (as [`CSV_HEADER_LONG`]).
const LONG_COLUMNS: [&str; 3] = ["cone_deg", "clock_deg", "gain_dbic"];

/// Origin used in errors from [`GainPattern::new`] and [`GainPattern::axisymmetric`].
const IN_MEMORY: &str = "in-memory pattern";

/// Which angle axis of a pattern grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// Cone angle from boresight, deg.
    Cone,
    /// Clock angle about boresight, deg.
    Clock,
}

impl std::fmt::Display for Axis {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Cone => "cone",
            Self::Clock => "clock",
        })
    }
}

/// Everything that can go wrong while building or reading a [`GainPattern`].
///
/// Every variant renders as one sentence naming the origin (file path, the `source` passed to
/// [`GainPattern::from_csv`], or `in-memory pattern`), the location (`line N` in files,
/// `index N` / `gains[i][j]` in memory) and the offending value; [`PatternError::Table`] names
/// the origin and leaves the line and the problem to its [`TableError`] source.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PatternError {
    /// An axis has fewer values than needed (cone: 2, i.e. 0 and 180; clock: 1).
    #[error("{origin}: the {axis} axis needs at least {needed} value(s), found {found}")]
    AxisTooShort {
        /// Where the pattern came from.
        origin: String,
        /// Which axis.
        axis: Axis,
        /// Minimum number of values.
        needed: usize,
        /// Number found.
        found: usize,
    },

    /// An axis value is NaN or infinite.
    #[error("{origin}, {location}: {axis} angle {value_deg} is not a finite number")]
    AxisNonFinite {
        /// Where the pattern came from.
        origin: String,
        /// `line N` or `index N`.
        location: String,
        /// Which axis.
        axis: Axis,
        /// The offending value.
        value_deg: f64,
    },

    /// An axis is not strictly increasing (unsorted or duplicate value).
    #[error(
        "{origin}, {location}: {axis} angle {value_deg} deg is not greater than the previous \
         {previous_deg} deg ({axis} angles must be strictly increasing, without duplicates)"
    )]
    AxisNotIncreasing {
        /// Where the pattern came from.
        origin: String,
        /// `line N` or `index N`.
        location: String,
        /// Which axis.
        axis: Axis,
        /// The previous value, deg.
        previous_deg: f64,
        /// This value, deg.
        value_deg: f64,
    },

    /// The cone axis does not start at 0 and end at 180.
    #[error(
        "{origin}: cone angles run from {first_deg} to {last_deg} deg; they must cover 0..=180 \
         (first cone 0, last cone 180)"
    )]
    ConeCoverage {
        /// Where the pattern came from.
        origin: String,
        /// First cone angle, deg.
        first_deg: f64,
        /// Last cone angle, deg.
        last_deg: f64,
    },

    /// A cone angle (in a file row) lies outside `[0, 180]`.
    #[error("{origin}, {location}: cone angle {value_deg} deg is outside [0, 180]")]
    ConeOutOfRange {
        /// Where the pattern came from.
        origin: String,
        /// `line N`.
        location: String,
        /// The offending value, deg.
        value_deg: f64,
    },

    /// A clock angle lies outside `[0, 360)`.
    #[error(
        "{origin}, {location}: clock angle {value_deg} deg is outside [0, 360) (the pattern \
         wraps around in clock: give 360 as 0, only once)"
    )]
    ClockOutOfRange {
        /// Where the pattern came from.
        origin: String,
        /// `line N` or `index N`.
        location: String,
        /// The offending value, deg.
        value_deg: f64,
    },

    /// The number of gains is not `cones × clocks`.
    #[error(
        "{origin}: {cones} cone x {clocks} clock angles need {expected} gains (row-major \
         [cone][clock]), found {found}"
    )]
    GainCount {
        /// Where the pattern came from.
        origin: String,
        /// Number of cone angles.
        cones: usize,
        /// Number of clock angles.
        clocks: usize,
        /// `cones · clocks`.
        expected: usize,
        /// Number of gains given.
        found: usize,
    },

    /// A gain is NaN or infinite.
    #[error(
        "{origin}, {location}: gain {value_dbic} dBic at (cone {cone_deg}, clock {clock_deg}) \
         is not a finite number"
    )]
    GainNonFinite {
        /// Where the pattern came from.
        origin: String,
        /// `line N` or `gains[i][j]`.
        location: String,
        /// Cone angle of the point, deg.
        cone_deg: f64,
        /// Clock angle of the point, deg.
        clock_deg: f64,
        /// The offending value.
        value_dbic: f64,
    },

    /// There are no data rows after the header.
    #[error("{origin}: no data rows after the header (line {header_line})")]
    NoData {
        /// Where the pattern came from.
        origin: String,
        /// 1-based line number of the header.
        header_line: usize,
    },

    /// A (cone, clock) pair appears twice in a long-format file.
    #[error(
        "{origin}, line {line}: duplicate grid point (cone {cone_deg}, clock {clock_deg}), \
         first given on line {first_line}"
    )]
    DuplicatePoint {
        /// Where the pattern came from.
        origin: String,
        /// 1-based line number of the repetition.
        line: usize,
        /// Cone angle, deg.
        cone_deg: f64,
        /// Clock angle, deg.
        clock_deg: f64,
        /// 1-based line number of the first occurrence.
        first_line: usize,
    },

    /// A (cone, clock) pair of the grid is absent from a long-format file.
    #[error(
        "{origin}: missing grid point (cone {cone_deg}, clock {clock_deg}); the long format \
         needs every (cone, clock) pair of the grid exactly once ({missing} of {total} pairs \
         missing)"
    )]
    MissingPoint {
        /// Where the pattern came from.
        origin: String,
        /// Cone angle of the first missing pair, deg.
        cone_deg: f64,
        /// Clock angle of the first missing pair, deg.
        clock_deg: f64,
        /// Number of missing pairs.
        missing: usize,
        /// Number of grid pairs (distinct cones × distinct clocks).
        total: usize,
    },

    /// The file could not be read, or its text does not have the CSV layout (header, field
    /// counts, numbers). The cause is the located reader error, which names the file, the line,
    /// the column and what is allowed.
    #[error("cannot load antenna pattern `{}`", .0.origin())]
    Table(#[from] TableError),
}

/// Antenna gain `G(cone, clock)` in dBic on a regular (cone × clock) grid, interpolated
/// bilinearly with wrap-around in clock (see the [module docs](self)).
///
/// Invariants (checked by every constructor): cone angles finite, strictly increasing, first 0,
/// last 180 (so at least 2); clock angles finite, strictly increasing, in `[0, 360)`, at least
/// 1; `cones × clocks` finite gains, row-major `[cone][clock]`.
#[derive(Debug, Clone, PartialEq)]
pub struct GainPattern {
    cone_deg: Vec<f64>,
    clock_deg: Vec<f64>,
    gains_dbic: Vec<f64>,
}

impl GainPattern {
    /// A pattern from its grid: `cone_deg` (strictly increasing, 0 to 180), `clock_deg`
    /// (strictly increasing, within `[0, 360)`, at least one) and `gains_dbic` row-major
    /// `[cone][clock]` (`gains_dbic[i * clock_deg.len() + j] = G(cone_deg[i], clock_deg[j])`),
    /// all finite.
    pub fn new(
        cone_deg: Vec<f64>,
        clock_deg: Vec<f64>,
        gains_dbic: Vec<f64>,
    ) -> Result<Self, PatternError> {
        Self::validated(IN_MEMORY, cone_deg, clock_deg, gains_dbic)
    }

    /// An axisymmetric pattern (gain independent of clock): one gain per cone angle. Stored as
    /// a single clock column at 0°.
    pub fn axisymmetric(cone_deg: Vec<f64>, gains_dbic: Vec<f64>) -> Result<Self, PatternError> {
        Self::validated(IN_MEMORY, cone_deg, vec![0.0], gains_dbic)
    }

    /// Checks the invariants; locations are `index N` / `gains[i][j]`.
    fn validated(
        origin: &str,
        cone_deg: Vec<f64>,
        clock_deg: Vec<f64>,
        gains_dbic: Vec<f64>,
    ) -> Result<Self, PatternError> {
        check_axis(origin, Axis::Cone, &cone_deg, 2)?;
        check_axis(origin, Axis::Clock, &clock_deg, 1)?;
        let first = cone_deg.first().copied().unwrap_or(f64::NAN);
        let last = cone_deg.last().copied().unwrap_or(f64::NAN);
        if first != 0.0 || last != 180.0 {
            return Err(PatternError::ConeCoverage {
                origin: origin.to_owned(),
                first_deg: first,
                last_deg: last,
            });
        }
        for (j, &k) in clock_deg.iter().enumerate() {
            if !(0.0..360.0).contains(&k) {
                return Err(PatternError::ClockOutOfRange {
                    origin: origin.to_owned(),
                    location: format!("index {j}"),
                    value_deg: k,
                });
            }
        }
        let m = clock_deg.len();
        let expected = cone_deg.len() * m;
        if gains_dbic.len() != expected {
            return Err(PatternError::GainCount {
                origin: origin.to_owned(),
                cones: cone_deg.len(),
                clocks: m,
                expected,
                found: gains_dbic.len(),
            });
        }
        for (idx, &g) in gains_dbic.iter().enumerate() {
            if !g.is_finite() {
                let (i, j) = (idx / m, idx % m);
                return Err(PatternError::GainNonFinite {
                    origin: origin.to_owned(),
                    location: format!("gains[{i}][{j}]"),
                    cone_deg: cone_deg[i],
                    clock_deg: clock_deg[j],
                    value_dbic: g,
                });
            }
        }
        // Store +0.0 rather than -0.0 so that equal patterns compare and print alike.
        let plus_zero = |v: Vec<f64>| v.into_iter().map(|x| x + 0.0).collect::<Vec<_>>();
        Ok(Self {
            cone_deg: plus_zero(cone_deg),
            clock_deg: plus_zero(clock_deg),
            gains_dbic,
        })
    }

    /// Parses a pattern CSV (either format, see the [module docs](self)); `source` names the
    /// text in errors (usually the file path).
    pub fn from_csv(text: &str, source: &str) -> Result<Self, PatternError> {
        let table = TextTable::parse(text, source, LAYOUT)?;
        let long = table.expect_one_of(&[&AXISYMMETRIC_COLUMNS, &LONG_COLUMNS])? == 1;
        if table.row_count() == 0 {
            return Err(PatternError::NoData {
                origin: source.to_owned(),
                header_line: table.header_line(),
            });
        }
        let rows = checked_rows(table.all_numbers()?, source, long)?;
        if long {
            from_long_rows(&rows, source)
        } else {
            from_axisymmetric_rows(&rows, source)
        }
    }

    /// Reads a pattern CSV file (see [`GainPattern::from_csv`]); errors name the path.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, PatternError> {
        let path = path.as_ref();
        let text = read_text(path)?;
        Self::from_csv(&text, &path.display().to_string())
    }

    /// The pattern as CSV text that [`GainPattern::from_csv`] reads back to an equal pattern:
    /// the axisymmetric format when the pattern is one clock column at 0° (as built by
    /// [`GainPattern::axisymmetric`]), else the long format, cone-major. Numbers are written in
    /// Rust's shortest round-trip form.
    pub fn to_csv(&self) -> String {
        use std::fmt::Write as _;
        let mut out = String::new();
        let m = self.clock_deg.len();
        if self.clock_deg == [0.0] {
            out.push_str(CSV_HEADER_AXISYMMETRIC);
            out.push('\n');
            for (c, g) in self.cone_deg.iter().zip(&self.gains_dbic) {
                let _ = writeln!(out, "{c},{g}");
            }
        } else {
            out.push_str(CSV_HEADER_LONG);
            out.push('\n');
            for (c, row) in self.cone_deg.iter().zip(self.gains_dbic.chunks_exact(m)) {
                for (k, g) in self.clock_deg.iter().zip(row) {
                    let _ = writeln!(out, "{c},{k},{g}");
                }
            }
        }
        out
    }

    /// Cone angles of the grid, deg (strictly increasing, 0 to 180).
    pub fn cone_deg(&self) -> &[f64] {
        &self.cone_deg
    }

    /// Clock angles of the grid, deg (strictly increasing, within `[0, 360)`).
    pub fn clock_deg(&self) -> &[f64] {
        &self.clock_deg
    }

    /// Gains at the grid nodes, dBic, row-major `[cone][clock]`.
    pub fn gains_dbic(&self) -> &[f64] {
        &self.gains_dbic
    }

    /// Whether the gain is independent of clock (a single clock column).
    pub fn is_axisymmetric(&self) -> bool {
        self.clock_deg.len() == 1
    }

    /// Largest node gain, dBic (the interpolated gain never exceeds it).
    pub fn max_gain_dbic(&self) -> f64 {
        self.gains_dbic
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// Gain toward (`cone_deg`, `clock_deg`), dBic: bilinear interpolation on the grid (see the
    /// [module docs](self)).
    ///
    /// The clock angle is reduced modulo 360° and interpolated across the 360°/0° seam; the cone
    /// angle is clamped to `[0, 180]` (so ±∞ cone gives the 0° or 180° row). Never allocates and
    /// never panics. Every finite input gives a finite gain within the node gains' range. A NaN
    /// cone gives NaN; a NaN or infinite clock gives NaN unless the pattern is axisymmetric
    /// (clock ignored).
    pub fn gain_dbic(&self, cone_deg: f64, clock_deg: f64) -> f64 {
        let cones = &self.cone_deg;
        let n = cones.len();
        // NaN stays NaN through clamp (and gives i = 0, t = NaN below).
        let c = cone_deg.clamp(0.0, 180.0);
        // Cell [i, i+1] with cones[i] <= c <= cones[i+1]; n >= 2 so 1 <= n - 1.
        let i = cones.partition_point(|&x| x <= c).max(1).min(n - 1) - 1;
        let t = (c - cones[i]) / (cones[i + 1] - cones[i]);

        let clocks = &self.clock_deg;
        let m = clocks.len();
        let g = |row: usize, col: usize| self.gains_dbic[row * m + col];
        if m == 1 {
            return lerp(g(i, 0), g(i + 1, 0), t);
        }
        let k = wrap_360(clock_deg);
        let j = clocks.partition_point(|&x| x <= k);
        let (j0, j1, k0, k1) = if j == 0 {
            // Before the first column: the seam cell, last column shifted by -360.
            (m - 1, 0, clocks[m - 1] - 360.0, clocks[0])
        } else if j == m {
            // After the last column: the seam cell, first column shifted by +360.
            (m - 1, 0, clocks[m - 1], clocks[0] + 360.0)
        } else {
            (j - 1, j, clocks[j - 1], clocks[j])
        };
        let u = (k - k0) / (k1 - k0);
        lerp(
            lerp(g(i, j0), g(i, j1), u),
            lerp(g(i + 1, j0), g(i + 1, j1), u),
            t,
        )
    }
}

/// `(1 − t)·a + t·b`: exactly `a` at `t = 0` and exactly `b` at `t = 1`.
fn lerp(a: f64, b: f64, t: f64) -> f64 {
    (1.0 - t) * a + t * b
}

/// `x` modulo 360 in `[0, 360)` (NaN for non-finite `x`).
fn wrap_360(x: f64) -> f64 {
    let k = x.rem_euclid(360.0);
    // rem_euclid rounds to exactly 360 for tiny negative x.
    if k >= 360.0 { k - 360.0 } else { k }
}

/// Checks one axis: at least `needed` values, finite, strictly increasing.
fn check_axis(origin: &str, axis: Axis, v: &[f64], needed: usize) -> Result<(), PatternError> {
    if v.len() < needed {
        return Err(PatternError::AxisTooShort {
            origin: origin.to_owned(),
            axis,
            needed,
            found: v.len(),
        });
    }
    for (i, &x) in v.iter().enumerate() {
        if !x.is_finite() {
            return Err(PatternError::AxisNonFinite {
                origin: origin.to_owned(),
                location: format!("index {i}"),
                axis,
                value_deg: x,
            });
        }
        if i > 0 && x <= v[i - 1] {
            return Err(PatternError::AxisNotIncreasing {
                origin: origin.to_owned(),
                location: format!("index {i}"),
                axis,
                previous_deg: v[i - 1],
                value_deg: x,
            });
        }
    }
    Ok(())
}

/// One parsed data row (`clock_deg` is 0 in the axisymmetric format).
struct Row {
    line: usize,
    cone_deg: f64,
    clock_deg: f64,
    gain_dbic: f64,
}

/// Range-checks the data rows read by the table reader (`columns` in the header order of the
/// format): finite values, cone within `[0, 180]`, clock within `[0, 360)`.
fn checked_rows(
    Columns { lines, values }: Columns,
    origin: &str,
    long: bool,
) -> Result<Vec<Row>, PatternError> {
    let mut rows = Vec::with_capacity(lines.len());
    for (i, line) in lines.into_iter().enumerate() {
        // + 0.0 turns -0 into +0.
        let value = |k: usize| values[k][i] + 0.0;
        let (cone, clock, gain) = if long {
            (value(0), value(1), value(2))
        } else {
            (value(0), 0.0, value(1))
        };
        let location = || format!("line {line}");
        for (axis, v) in [(Axis::Cone, cone), (Axis::Clock, clock)] {
            if !v.is_finite() {
                return Err(PatternError::AxisNonFinite {
                    origin: origin.to_owned(),
                    location: location(),
                    axis,
                    value_deg: v,
                });
            }
        }
        if !(0.0..=180.0).contains(&cone) {
            return Err(PatternError::ConeOutOfRange {
                origin: origin.to_owned(),
                location: location(),
                value_deg: cone,
            });
        }
        if !(0.0..360.0).contains(&clock) {
            return Err(PatternError::ClockOutOfRange {
                origin: origin.to_owned(),
                location: location(),
                value_deg: clock,
            });
        }
        if !gain.is_finite() {
            return Err(PatternError::GainNonFinite {
                origin: origin.to_owned(),
                location: location(),
                cone_deg: cone,
                clock_deg: clock,
                value_dbic: gain,
            });
        }
        rows.push(Row {
            line,
            cone_deg: cone,
            clock_deg: clock,
            gain_dbic: gain,
        });
    }
    Ok(rows)
}

/// Axisymmetric rows: cone strictly increasing in file order, then the grid checks.
fn from_axisymmetric_rows(rows: &[Row], origin: &str) -> Result<GainPattern, PatternError> {
    for w in rows.windows(2) {
        if w[1].cone_deg <= w[0].cone_deg {
            return Err(PatternError::AxisNotIncreasing {
                origin: origin.to_owned(),
                location: format!("line {}", w[1].line),
                axis: Axis::Cone,
                previous_deg: w[0].cone_deg,
                value_deg: w[1].cone_deg,
            });
        }
    }
    GainPattern::validated(
        origin,
        rows.iter().map(|r| r.cone_deg).collect(),
        vec![0.0],
        rows.iter().map(|r| r.gain_dbic).collect(),
    )
}

/// Long-format rows: the grid is (distinct cones) × (distinct clocks); every pair exactly once.
fn from_long_rows(rows: &[Row], origin: &str) -> Result<GainPattern, PatternError> {
    let distinct = |f: fn(&Row) -> f64| {
        let mut v: Vec<f64> = rows.iter().map(f).collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    };
    let cones = distinct(|r| r.cone_deg);
    let clocks = distinct(|r| r.clock_deg);
    let m = clocks.len();
    // Index into `rows` of the row giving each grid point.
    let mut grid: Vec<Option<usize>> = vec![None; cones.len() * m];
    for (r, row) in rows.iter().enumerate() {
        // Both values are present in the (sorted, finite) axes, so these find them.
        let i = cones.partition_point(|&x| x < row.cone_deg);
        let j = clocks.partition_point(|&x| x < row.clock_deg);
        let Some(slot) = grid.get_mut(i * m + j) else {
            continue;
        };
        if let Some(first) = *slot {
            return Err(PatternError::DuplicatePoint {
                origin: origin.to_owned(),
                line: row.line,
                cone_deg: row.cone_deg,
                clock_deg: row.clock_deg,
                first_line: rows[first].line,
            });
        }
        *slot = Some(r);
    }
    let missing = grid.iter().filter(|s| s.is_none()).count();
    if let Some(idx) = grid.iter().position(Option::is_none) {
        return Err(PatternError::MissingPoint {
            origin: origin.to_owned(),
            cone_deg: cones[idx / m],
            clock_deg: clocks[idx % m],
            missing,
            total: grid.len(),
        });
    }
    let gains = grid
        .iter()
        .map(|s| s.map_or(f64::NAN, |r| rows[r].gain_dbic))
        .collect();
    GainPattern::validated(origin, cones, clocks, gains)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// cone [0, 30, 180] × clock [0, 90, 350].
    fn grid3() -> GainPattern {
        GainPattern::new(
            vec![0.0, 30.0, 180.0],
            vec![0.0, 90.0, 350.0],
            vec![
                1.0, 2.0, 3.0, //   cone 0
                4.0, 8.0, 10.0, //  cone 30
                -20.0, -20.0, -20.0, // cone 180
            ],
        )
        .expect("valid grid")
    }

    fn assert_close(what: &str, expected: f64, got: f64, tol: f64) {
        println!("{what}: expected {expected:.12}, got {got:.12}");
        assert!(
            (got - expected).abs() <= tol,
            "{what}: expected {expected}, got {got} (tolerance {tol})"
        );
    }

    /// The error and its causes, `: `-joined, as the binary prints them.
    fn err_text(r: Result<GainPattern, PatternError>) -> String {
        match r {
            Ok(p) => panic!("expected an error, got a pattern {p:?}"),
            Err(e) => {
                let mut msg = e.to_string();
                let mut cause = std::error::Error::source(&e);
                while let Some(c) = cause {
                    msg = format!("{msg}: {c}");
                    cause = c.source();
                }
                println!("error: {msg}");
                msg
            }
        }
    }

    fn assert_mentions(msg: &str, parts: &[&str]) {
        for p in parts {
            assert!(msg.contains(p), "message `{msg}` should mention `{p}`");
        }
    }

    #[test]
    fn bilinear_inside_a_cell_matches_the_hand_computed_weighted_corners() {
        // cone 10 in [0, 30]: t = 1/3; clock 30 in [0, 90]: u = 1/3.
        // Corner weights (1-t)(1-u) = 4/9, (1-t)u = 2/9, t(1-u) = 2/9, tu = 1/9 on the gains
        // 1, 2, 4, 8: 4/9 + 4/9 + 8/9 + 8/9 = 24/9 = 8/3.
        let p = grid3();
        assert_close("G(10, 30)", 8.0 / 3.0, p.gain_dbic(10.0, 30.0), 1e-12);
        // cone 105 in [30, 180]: t = 0.5; clock 45: u = 0.5 -> (4 + 8)/2 = 6 and -20 -> -7.
        assert_close("G(105, 45)", -7.0, p.gain_dbic(105.0, 45.0), 1e-12);
        // clock 220 in [90, 350]: u = 0.5; cone 0 -> (2 + 3)/2 = 2.5.
        assert_close("G(0, 220)", 2.5, p.gain_dbic(0.0, 220.0), 1e-12);
    }

    #[test]
    fn grid_nodes_are_reproduced_exactly_also_one_turn_around() {
        let p = grid3();
        let m = p.clock_deg().len();
        for (i, &c) in p.cone_deg().iter().enumerate() {
            for (j, &k) in p.clock_deg().iter().enumerate() {
                let want = p.gains_dbic()[i * m + j];
                for kk in [k, k + 360.0, k - 360.0, k + 720.0] {
                    let got = p.gain_dbic(c, kk);
                    println!("node (cone {c}, clock {kk}): expected {want}, got {got}");
                    assert_eq!(got, want, "node (cone {c}, clock {kk})");
                }
            }
        }
    }

    #[test]
    fn clock_355_interpolates_across_the_seam_between_350_and_0() {
        let p = grid3();
        // cone 30: clock 350 -> 10, clock 360 (= 0) -> 4; 355 is half way: 7.
        assert_close("G(30, 355)", 7.0, p.gain_dbic(30.0, 355.0), 1e-12);
        assert_close("G(30, -5)", 7.0, p.gain_dbic(30.0, -5.0), 1e-12);
        assert_close("G(30, 715)", 7.0, p.gain_dbic(30.0, 715.0), 1e-12);
        // cone 0: 3 at 350, 1 at 360: 352 -> 3 - 0.2*2 = 2.6.
        assert_close("G(0, 352)", 2.6, p.gain_dbic(0.0, 352.0), 1e-12);
        // Seam before the first column: clock [20, 200] at every cone, gains 0 and 18.
        let q = GainPattern::new(
            vec![0.0, 180.0],
            vec![20.0, 200.0],
            vec![0.0, 18.0, 0.0, 18.0],
        )
        .expect("valid");
        // Clock 10 lies between 200 - 360 = -160 (gain 18) and 20 (gain 0): u = 170/180,
        // G = 18 (1 - 170/180) = 1.
        assert_close("G(90, 10)", 1.0, q.gain_dbic(90.0, 10.0), 1e-12);
        // Clock 290 lies between 200 (18) and 380 (0): half way, 9.
        assert_close("G(90, 290)", 9.0, q.gain_dbic(90.0, 290.0), 1e-12);
        // A tiny negative clock is the 0-degree direction (rem_euclid rounds it to 360).
        assert_close("G(90, -1e-300)", 2.0, q.gain_dbic(90.0, -1e-300), 1e-9);
    }

    #[test]
    fn axisymmetric_pattern_ignores_clock() {
        let p = GainPattern::axisymmetric(vec![0.0, 90.0, 180.0], vec![7.0, -5.0, -20.0])
            .expect("valid");
        assert!(p.is_axisymmetric());
        for clock in [0.0, 77.0, 359.9, -1000.0, 1e6, f64::NAN, f64::INFINITY] {
            assert_close(
                &format!("G(45, {clock})"),
                1.0,
                p.gain_dbic(45.0, clock),
                1e-12,
            );
        }
        assert_close("G(135, 10)", -12.5, p.gain_dbic(135.0, 10.0), 1e-12);
    }

    #[test]
    fn cone_is_clamped_to_0_180() {
        let p = grid3();
        assert_close("G(-10, 90)", 2.0, p.gain_dbic(-10.0, 90.0), 0.0);
        assert_close("G(200, 90)", -20.0, p.gain_dbic(200.0, 90.0), 0.0);
        assert_close("G(+inf, 0)", -20.0, p.gain_dbic(f64::INFINITY, 0.0), 0.0);
        assert_close("G(-inf, 0)", 1.0, p.gain_dbic(f64::NEG_INFINITY, 0.0), 0.0);
    }

    #[test]
    fn finite_inputs_give_finite_gains_within_the_node_range_and_nan_gives_nan() {
        let p = grid3();
        let (lo, hi) = (-20.0, p.max_gain_dbic());
        let odd = [
            0.0,
            -0.0,
            1e-300,
            -1e-300,
            f64::MIN_POSITIVE / 4.0,
            179.999_999_999,
            359.999_999_999_9,
            360.0,
            -360.0,
            1e17,
            -1e17,
            f64::MAX,
            f64::MIN,
        ];
        for &c in &odd {
            for &k in &odd {
                let g = p.gain_dbic(c, k);
                assert!(
                    g.is_finite() && g >= lo - 1e-12 && g <= hi + 1e-12,
                    "G({c}, {k}) = {g} outside [{lo}, {hi}]"
                );
            }
        }
        assert!(p.gain_dbic(f64::NAN, 10.0).is_nan(), "NaN cone -> NaN");
        assert!(p.gain_dbic(10.0, f64::NAN).is_nan(), "NaN clock -> NaN");
        assert!(
            p.gain_dbic(10.0, f64::INFINITY).is_nan(),
            "inf clock -> NaN"
        );
        println!("finite sweep: all within [{lo}, {hi}]; NaN in -> NaN out");
    }

    #[test]
    fn csv_round_trip_reproduces_both_formats() {
        let p = grid3();
        let text = p.to_csv();
        println!("{text}");
        let back = GainPattern::from_csv(&text, "round-trip").expect("parse back");
        assert_eq!(back, p);
        let a = GainPattern::axisymmetric(vec![0.0, 12.5, 180.0], vec![7.1, 0.1 + 0.2, -20.0])
            .expect("valid");
        let text = a.to_csv();
        assert!(text.starts_with("cone_deg,gain_dbic\n"), "{text}");
        assert_eq!(
            GainPattern::from_csv(&text, "round-trip").expect("parse"),
            a
        );
    }

    #[test]
    fn long_csv_accepts_any_row_order_comments_and_whitespace() {
        let text = "\u{feff}# a comment\n\n cone_deg , clock_deg , gain_dbic \n\
                    180,180,-6\n0,180,2\n  # another\n0,0,1\n180,0,-5\n";
        let p = GainPattern::from_csv(text, "t.csv").expect("valid");
        assert_eq!(p.cone_deg(), [0.0, 180.0]);
        assert_eq!(p.clock_deg(), [0.0, 180.0]);
        assert_eq!(p.gains_dbic(), [1.0, 2.0, -5.0, -6.0]);
        assert_close("G(90, 90)", -2.0, p.gain_dbic(90.0, 90.0), 1e-12);
    }

    #[test]
    fn csv_errors_name_the_source_line_and_problem() {
        let long = |body: &str| format!("# c\ncone_deg,clock_deg,gain_dbic\n{body}");
        let cases: Vec<(String, Vec<&str>)> = vec![
            ("# only comments\n".into(), vec!["f.csv", "no header"]),
            (
                "# c\ncone,gain\n0,1\n".into(),
                vec!["f.csv", "line 2", "header", "`cone,gain`"],
            ),
            (
                "cone_deg,gain_dbic\n# nothing\n".into(),
                vec!["f.csv", "no data rows"],
            ),
            (
                long("0,0,1\n0,0\n"),
                vec!["f.csv", "line 4", "expected 3 fields", "found 2"],
            ),
            (
                long("0,0,1\n180,0,abc\n"),
                vec!["f.csv", "line 4", "`gain_dbic`", "`abc`"],
            ),
            (
                long("0,0,1\n180,0,NaN\n"),
                vec!["f.csv", "line 4", "gain NaN", "not a finite number"],
            ),
            (
                long("0,inf,1\n"),
                vec!["f.csv", "line 3", "clock angle inf", "not a finite"],
            ),
            (
                long("0,0,1\n190,0,1\n"),
                vec!["f.csv", "line 4", "cone angle 190", "outside [0, 180]"],
            ),
            (
                long("0,0,1\n0,360,1\n"),
                vec!["f.csv", "line 4", "clock angle 360", "outside [0, 360)"],
            ),
            (
                long("0,0,1\n0,90,1\n30,0,2\n180,0,3\n180,90,3\n"),
                vec!["f.csv", "missing grid point (cone 30, clock 90)", "1 of 6"],
            ),
            (
                long("0,0,1\n180,0,2\n0,0,3\n"),
                vec![
                    "f.csv",
                    "line 5",
                    "duplicate grid point (cone 0, clock 0)",
                    "first given on line 3",
                ],
            ),
            (
                long("0,0,1\n170,0,2\n"),
                vec!["f.csv", "cone angles run from 0 to 170", "0..=180"],
            ),
            (
                "cone_deg,gain_dbic\n0,1\n90,2\n60,3\n180,4\n".into(),
                vec![
                    "f.csv",
                    "line 4",
                    "cone angle 60",
                    "not greater than the previous 90",
                ],
            ),
            (
                "cone_deg,gain_dbic\n0,1\n90,2\n90,3\n180,4\n".into(),
                vec!["f.csv", "line 4", "cone angle 90", "strictly increasing"],
            ),
            (
                "cone_deg,gain_dbic\n5,1\n180,4\n".into(),
                vec!["f.csv", "cone angles run from 5 to 180"],
            ),
        ];
        for (text, parts) in cases {
            let msg = err_text(GainPattern::from_csv(&text, "f.csv"));
            assert_mentions(&msg, &parts);
        }
    }

    #[test]
    fn constructor_errors_name_the_axis_index_and_value() {
        let cases: Vec<(Result<GainPattern, PatternError>, Vec<&str>)> = vec![
            (
                GainPattern::new(vec![0.0, 180.0], vec![], vec![]),
                vec!["clock axis", "at least 1", "found 0"],
            ),
            (
                GainPattern::axisymmetric(vec![0.0], vec![1.0]),
                vec!["cone axis", "at least 2", "found 1"],
            ),
            (
                GainPattern::new(vec![0.0, 180.0], vec![0.0, 90.0, 90.0], vec![0.0; 6]),
                vec!["index 2", "clock angle 90", "strictly increasing"],
            ),
            (
                GainPattern::new(vec![0.0, f64::NAN, 180.0], vec![0.0], vec![0.0; 3]),
                vec!["index 1", "cone angle NaN"],
            ),
            (
                GainPattern::new(vec![0.0, 180.0], vec![-10.0, 0.0], vec![0.0; 4]),
                vec!["index 0", "clock angle -10", "[0, 360)"],
            ),
            (
                GainPattern::new(vec![0.0, 180.0], vec![0.0, 90.0], vec![0.0; 3]),
                vec!["2 cone x 2 clock", "need 4 gains", "found 3"],
            ),
            (
                GainPattern::new(
                    vec![0.0, 180.0],
                    vec![0.0, 90.0],
                    vec![0.0, 0.0, 0.0, f64::INFINITY],
                ),
                vec!["gains[1][1]", "gain inf", "(cone 180, clock 90)"],
            ),
            (
                GainPattern::axisymmetric(vec![0.0, 90.0, 179.0], vec![0.0; 3]),
                vec!["in-memory pattern", "from 0 to 179"],
            ),
        ];
        for (r, parts) in cases {
            let msg = err_text(r);
            assert_mentions(&msg, &parts);
        }
    }

    #[test]
    fn from_file_names_the_missing_path() {
        let path = "/nonexistent/marsnet/antenna.csv";
        let msg = err_text(GainPattern::from_file(path));
        assert_mentions(
            &msg,
            &[
                &format!("cannot load antenna pattern `{path}`"),
                &format!("cannot read `{path}`"),
            ],
        );
    }

    // ---- The stand-in patterns shipped in configs/antennas/ ----

    fn shipped(name: &str) -> GainPattern {
        let path = format!(
            "{}/../../configs/antennas/{name}",
            env!("CARGO_MANIFEST_DIR")
        );
        GainPattern::from_file(&path).expect("shipped stand-in pattern loads")
    }

    fn show(what: &str, bound: &str, got: f64) {
        println!("{what}: expected {bound}, got {got:.3} dBic");
    }

    /// The features listed for `wpa_insight_standin.csv` in configs/antennas/README.md. The
    /// field of view follows Wallace et al.: the WPA "has much higher gains up to a field of view
    /// of 135 degrees relative to the point of the backshell" and "can see everywhere except
    /// 'through' the heatshield".
    #[test]
    fn shipped_wpa_standin_has_the_documented_features() {
        let p = shipped("wpa_insight_standin.csv");
        assert!(!p.is_axisymmetric());
        assert_eq!(p.cone_deg().len(), 37, "cone 0..180 every 5 deg");
        assert_eq!(p.clock_deg().len(), 36, "clock 0..350 every 10 deg");
        // Every 5 deg in clock: nodes and the midpoints between them.
        let clocks = || (0..72).map(|k| 5.0 * f64::from(k));
        let min_over_clock = |c: f64| {
            clocks()
                .map(|k| p.gain_dbic(c, k))
                .fold(f64::INFINITY, f64::min)
        };
        let max_over_clock = |c: f64| {
            clocks()
                .map(|k| p.gain_dbic(c, k))
                .fold(f64::NEG_INFINITY, f64::max)
        };
        // Node peak +3.26 dBic at 60 deg cone.
        let peak = p.max_gain_dbic();
        show("peak", "in [3.0, 3.5]", peak);
        assert!((3.0..=3.5).contains(&peak));
        let at_60 = max_over_clock(60.0);
        show(
            "max G(60, any clock)",
            &format!("the peak {peak:.3}"),
            at_60,
        );
        assert!((at_60 - peak).abs() <= 1e-9);
        // Clock-averaged peak at 70 deg cone.
        let mean = |c: f64| {
            (0..36)
                .map(|k| p.gain_dbic(c, 10.0 * f64::from(k)))
                .sum::<f64>()
                / 36.0
        };
        let best = (0..=36)
            .map(|i| 5.0 * f64::from(i))
            .max_by(|a, b| mean(*a).total_cmp(&mean(*b)))
            .unwrap_or(f64::NAN);
        println!("clock-averaged peak cone: expected in [55, 75] (documented 70), got {best}");
        assert!((55.0..=75.0).contains(&best));
        // Chute-can null: G(0) = -15.0 dBic at every clock, back to about -3.8 dBic by 10 deg.
        for clock in clocks() {
            let g = p.gain_dbic(0.0, clock);
            assert!(
                (g + 15.0).abs() <= 0.05,
                "chute-can null G(0, {clock}) = {g:.3}"
            );
        }
        show(
            "chute-can null G(0, any clock)",
            "-15.0",
            min_over_clock(0.0),
        );
        let (lo, hi) = (min_over_clock(10.0), max_over_clock(10.0));
        println!("G(10, any clock): expected in [-4.3, -3.3], got {lo:.3} .. {hi:.3} dBic");
        assert!(lo >= -4.3 && hi <= -3.3);
        // Field of view (the paper's 135 deg): from 70 to 130 deg cone G >= -4.5 dBic at every
        // clock, within 8 dB of the peak; G(135) >= -7.5 dBic at every clock.
        let fov_worst = (14..=26)
            .map(|i| min_over_clock(5.0 * f64::from(i)))
            .fold(f64::INFINITY, f64::min);
        show("min G(70..130, any clock)", ">= -4.5", fov_worst);
        assert!(fov_worst >= -4.5);
        println!(
            "peak - min G(70..130): expected <= 8 dB, got {:.3} dB",
            peak - fov_worst
        );
        assert!(peak - fov_worst <= 8.0);
        for cone in [130.0, 135.0] {
            let bound = if cone == 130.0 { -4.5 } else { -7.5 };
            let g = min_over_clock(cone);
            show(
                &format!("min G({cone}, any clock)"),
                &format!(">= {bound}"),
                g,
            );
            assert!(g >= bound);
        }
        // Heat-shield null beyond the field of view: G(140) about -15.5 dBic, <= -22.8 dBic
        // everywhere at cone >= 145 and <= -24.6 dBic at cone >= 150 (-25 dBic floor).
        let (lo, hi) = (min_over_clock(140.0), max_over_clock(140.0));
        println!("G(140, any clock): expected in [-16.0, -15.0], got {lo:.3} .. {hi:.3} dBic");
        assert!(lo >= -16.0 && hi <= -15.0);
        let worst_from = |first: i32| {
            (first..=36)
                .map(|i| max_over_clock(5.0 * f64::from(i)))
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let worst = worst_from(29);
        show("max G(cone >= 145, any clock)", "<= -22.8", worst);
        assert!(worst <= -22.8);
        let worst = worst_from(30);
        show("max G(cone >= 150, any clock)", "<= -24.6", worst);
        assert!(worst <= -24.6);
        let floor = p.gain_dbic(180.0, 0.0);
        show("floor G(180)", "-25", floor);
        assert!((floor + 25.0).abs() <= 1e-9);
        // Panel-edge lows at 45 deg cone, relative to clock 180 (+2.90 dBic): 4.0 dB at clock
        // 0, 5.3 dB at clock 120 and the mismatch null at clock 240, -12.4 dBic (15.3 dB below).
        let reference = p.gain_dbic(45.0, 180.0);
        show("G(45, 180)", "in [2.8, 3.0]", reference);
        assert!((2.8..=3.0).contains(&reference));
        let mismatch = p.gain_dbic(45.0, 240.0);
        show("mismatch null G(45, 240)", "in [-12.5, -12.3]", mismatch);
        assert!((-12.5..=-12.3).contains(&mismatch));
        let depth = reference - mismatch;
        println!("mismatch null depth: expected in [15.2, 15.4] dB, got {depth:.3} dB");
        assert!((15.2..=15.4).contains(&depth));
        for (edge, want) in [(0.0, 4.0), (120.0, 5.3)] {
            let dip = reference - p.gain_dbic(45.0, edge);
            println!("panel-edge dip at clock {edge}: expected {want} +- 0.1 dB, got {dip:.3} dB");
            assert!((dip - want).abs() <= 0.1);
        }
        // The lows are narrow in clock (~15 deg FWHM): 20 deg away the gain is back within
        // 1 dB of the reference.
        for away in [20.0, 100.0, 140.0, 220.0, 260.0, 340.0] {
            let g = p.gain_dbic(45.0, away);
            show(
                &format!("G(45, {away})"),
                &format!("within 1 dB of {reference:.3}"),
                g,
            );
            assert!((g - reference).abs() <= 1.0);
        }
    }

    #[test]
    fn shipped_axisymmetric_standins_have_the_documented_shapes() {
        // (cone, lower bound, upper bound), deg and dBic.
        type Bounds = (f64, f64, f64);
        let cases: [(&str, &[Bounds]); 3] = [
            (
                "lander_helix_standin.csv",
                &[
                    (0.0, 6.5, 7.5),
                    (90.0, -5.5, -4.5),
                    (120.0, -40.0, -15.0),
                    (150.0, -40.0, -15.0),
                ],
            ),
            (
                "mro_helix_standin.csv",
                &[(0.0, 4.5, 5.5), (60.0, -0.5, 0.5), (90.0, -10.5, -9.5)],
            ),
            (
                "marco_uhf_standin.csv",
                &[
                    (0.0, 1.5, 2.5),
                    (80.0, -3.5, -2.5),
                    (120.0, -10.5, -9.5),
                    (150.0, -40.0, -9.5),
                ],
            ),
        ];
        for (file, points) in cases {
            let p = shipped(file);
            assert!(p.is_axisymmetric(), "{file} is axisymmetric");
            for &(cone, lo, hi) in points {
                let g = p.gain_dbic(cone, 0.0);
                show(&format!("{file} G({cone})"), &format!("in [{lo}, {hi}]"), g);
                assert!((lo..=hi).contains(&g), "{file} at cone {cone}");
            }
        }
    }

    #[test]
    fn shipped_100m_dish_standin_has_the_aperture_gain_and_beamwidth() {
        let p = shipped("dish_100m_standin.csv");
        assert!(p.is_axisymmetric());
        // Independent check: lambda = c/f, G = 10 log10(0.6 (pi D / lambda)^2).
        let lambda = 299_792_458.0 / 401.6e6;
        let peak = 10.0 * (0.6 * (std::f64::consts::PI * 100.0 / lambda).powi(2)).log10();
        // By hand: lambda = 0.7465 m, pi D / lambda = 420.85, squared 1.7711e5, x 0.6 =
        // 1.0627e5 -> 50.26 dBi.
        assert_close("dish peak (dBi)", peak, p.gain_dbic(0.0, 0.0), 0.01);
        assert_close(
            "dish peak by hand (dBi)",
            50.26,
            p.gain_dbic(0.0, 0.0),
            0.01,
        );
        // Half-power beamwidth 70 lambda / D deg = 0.5226 deg: 3 dB down at half of it.
        let hpbw = 70.0 * lambda / 100.0;
        assert_close(
            "dish gain at HPBW/2 (dBi)",
            peak - 3.0,
            p.gain_dbic(hpbw / 2.0, 0.0),
            0.1,
        );
        let far = p.gain_dbic(10.0, 0.0);
        show("dish far sidelobe floor G(10)", "-10", far);
        assert_eq!(far, -10.0);
    }
}
