//! The validation harness: every check of marsnet against an independent truth (a paper's
//! table, an analytic solution, finite differences, a reference ephemeris) is a [`Check`] —
//! test, case, truth source, expected, got, tolerance — and the README's harness table is
//! made of exactly these rows.
//!
//! [`verify`] prints every check as `expected vs got`, fails on a check outside its tolerance,
//! and then fails when README.md's table (between `<!-- validation:begin -->` and
//! `<!-- validation:end -->`) does not hold the check's row to the letter, printing the row to
//! paste. So the table cannot drift from the tests: change a model, and the test that checks
//! it names the README row that is now stale.
//!
//! [`readme_rows`] and [`row_id`] let a test check the other direction (no row in the README
//! whose test does not exist).

use std::fmt;
use std::path::{Path, PathBuf};

/// Marker lines around the harness table in README.md.
pub const BEGIN: &str = "<!-- validation:begin -->";
/// See [`BEGIN`].
pub const END: &str = "<!-- validation:end -->";

/// How far `got` may be from `expected`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tolerance {
    /// |got − expected| ≤ value, in the check's unit.
    Abs(f64),
    /// |got − expected| ≤ value · |expected|.
    Rel(f64),
    /// got < expected: `expected` is a strict upper bound (a claim "below X").
    Below,
    /// got > expected: `expected` is a strict lower bound (a claim "above X").
    Above,
}

impl fmt::Display for Tolerance {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Tolerance::Abs(v) => write!(f, "±{}", significant(*v, 6)),
            Tolerance::Rel(v) => {
                let pct = (v * 100.0 * 1e9).round() / 1e9;
                write!(f, "±{pct} %")
            }
            Tolerance::Below => write!(f, "< expected"),
            Tolerance::Above => write!(f, "> expected"),
        }
    }
}

/// `v` to `digits` significant digits, without trailing zeros (`0.0738938`, `50000`,
/// `0.000000000001`): a computed tolerance shows as a readable number.
fn significant(v: f64, digits: i32) -> String {
    if v == 0.0 || !v.is_finite() {
        return v.to_string();
    }
    let magnitude = v.abs().log10().floor() as i32;
    let decimals = (digits - 1 - magnitude).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// One check against an independent truth.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// The test function that makes the check, named by its truth source (`paper_table1_…`).
    pub test: &'static str,
    /// What is compared, unique within the test (`min distance, 10 cm/s`).
    pub case: String,
    /// The truth source (paper and table, analytic solution, reference data).
    pub truth: &'static str,
    /// Unit of `expected`, `got` and an absolute tolerance (`km`, `deg`, `` for none).
    pub unit: &'static str,
    /// The truth's value.
    pub expected: f64,
    /// marsnet's value.
    pub got: f64,
    /// Allowed difference.
    pub tolerance: Tolerance,
    /// Decimals shown in the README row.
    pub decimals: usize,
}

impl Check {
    /// got − expected.
    pub fn error(&self) -> f64 {
        self.got - self.expected
    }

    /// Whether `got` is within the tolerance of `expected` (false for a non-finite `got`).
    pub fn passes(&self) -> bool {
        let within = match self.tolerance {
            Tolerance::Abs(v) => self.error().abs() <= v,
            Tolerance::Rel(v) => self.error().abs() <= v * self.expected.abs(),
            Tolerance::Below => self.got < self.expected,
            Tolerance::Above => self.got > self.expected,
        };
        self.got.is_finite() && within
    }

    fn value(&self, v: f64) -> String {
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        format!("{v:.prec$}{unit}", prec = self.decimals)
    }

    /// The README row: `` | `test` | case | truth | expected | marsnet | tolerance | ``.
    pub fn row(&self) -> String {
        let tol = match self.tolerance {
            Tolerance::Abs(_) if !self.unit.is_empty() => {
                format!("{} {}", self.tolerance, self.unit)
            }
            _ => self.tolerance.to_string(),
        };
        format!(
            "| `{}` | {} | {} | {} | {} | {} |",
            self.test,
            self.case,
            self.truth,
            self.value(self.expected),
            self.value(self.got),
            tol
        )
    }
}

impl fmt::Display for Check {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} [{}] {}: expected {} got {:.12e} (error {:.3e}, tolerance {})",
            self.test,
            self.truth,
            self.case,
            self.expected,
            self.got,
            self.error(),
            self.tolerance
        )
    }
}

/// The workspace root: the nearest folder above `start` holding a `Cargo.lock`.
pub fn workspace_root(start: &Path) -> Option<PathBuf> {
    start
        .ancestors()
        .find(|d| d.join("Cargo.lock").is_file())
        .map(Path::to_path_buf)
}

/// The rows of README.md's harness table (the lines between [`BEGIN`] and [`END`] that start
/// with `` | ` ``).
pub fn readme_rows(readme: &str) -> Vec<String> {
    let mut inside = false;
    let mut rows = Vec::new();
    for line in readme.lines() {
        match line.trim() {
            BEGIN => inside = true,
            END => inside = false,
            l if inside && l.starts_with("| `") => rows.push(l.to_string()),
            _ => {}
        }
    }
    rows
}

/// The test named by a harness row (`` | `test` | … ``).
pub fn row_id(row: &str) -> Option<&str> {
    row.strip_prefix("| `")?.split('`').next()
}

fn readme() -> Result<String, String> {
    let start = std::env::var_os("CARGO_MANIFEST_DIR")
        .map(PathBuf::from)
        .or_else(|| std::env::current_dir().ok())
        .ok_or("no CARGO_MANIFEST_DIR and no working directory")?;
    let root =
        workspace_root(&start).ok_or_else(|| format!("no Cargo.lock above {}", start.display()))?;
    std::fs::read_to_string(root.join("README.md")).map_err(|e| format!("README.md: {e}"))
}

/// Print every check, then panic if one fails or if README.md's harness table does not hold
/// its row exactly.
///
/// # Panics
/// On a failed check or a stale README row; the message lists them with the rows to paste.
pub fn verify(checks: &[Check]) {
    for c in checks {
        println!("{} {c}", if c.passes() { "ok  " } else { "FAIL" });
    }
    let failed: Vec<String> = checks
        .iter()
        .filter(|c| !c.passes())
        .map(|c| c.to_string())
        .collect();
    assert!(
        failed.is_empty(),
        "checks outside tolerance:\n{}",
        failed.join("\n")
    );
    let text = readme().unwrap_or_else(|e| panic!("cannot read the README table: {e}"));
    let rows = readme_rows(&text);
    let stale: Vec<String> = checks
        .iter()
        .map(Check::row)
        .filter(|r| !rows.contains(r))
        .collect();
    assert!(
        stale.is_empty(),
        "README.md's validation table is stale; put these rows between `{BEGIN}` and `{END}` \
         (replacing the rows of the same test and case):\n{}",
        stale.join("\n")
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(got: f64, tolerance: Tolerance) -> Check {
        Check {
            test: "unit_case",
            case: "x".into(),
            truth: "hand",
            unit: "km",
            expected: 10.0,
            got,
            tolerance,
            decimals: 3,
        }
    }

    #[test]
    fn tolerance_edges_and_nan() {
        assert!(c(10.5, Tolerance::Abs(0.5)).passes());
        assert!(!c(10.6, Tolerance::Abs(0.5)).passes());
        assert!(c(10.1, Tolerance::Rel(0.01)).passes());
        assert!(!c(10.2, Tolerance::Rel(0.01)).passes());
        assert!(!c(f64::NAN, Tolerance::Abs(1e9)).passes());
    }

    #[test]
    fn absolute_tolerance_shows_six_significant_digits() {
        assert_eq!(Tolerance::Abs(1.0079445119942165).to_string(), "±1.00794");
        assert_eq!(Tolerance::Abs(0.0738938249194085).to_string(), "±0.0738938");
        assert_eq!(Tolerance::Abs(50000.0).to_string(), "±50000");
        assert_eq!(Tolerance::Abs(1e-12).to_string(), "±0.000000000001");
        assert_eq!(Tolerance::Abs(0.12).to_string(), "±0.12");
        assert_eq!(Tolerance::Abs(0.0).to_string(), "±0");
    }

    #[test]
    fn one_sided_bounds_are_strict() {
        assert!(c(9.99, Tolerance::Below).passes());
        assert!(!c(10.0, Tolerance::Below).passes());
        assert!(c(-1e9, Tolerance::Below).passes());
        assert!(!c(f64::NAN, Tolerance::Below).passes());
        assert!(c(10.01, Tolerance::Above).passes());
        assert!(!c(10.0, Tolerance::Above).passes());
        assert!(!c(f64::INFINITY, Tolerance::Above).passes());
        assert_eq!(
            c(3.85, Tolerance::Below).row(),
            "| `unit_case` | x | hand | 10.000 km | 3.850 km | < expected |"
        );
        assert_eq!(
            c(12.0, Tolerance::Above).row(),
            "| `unit_case` | x | hand | 10.000 km | 12.000 km | > expected |"
        );
    }

    #[test]
    fn row_format_and_parse() {
        let r = c(10.0071, Tolerance::Rel(0.01)).row();
        assert_eq!(
            r,
            "| `unit_case` | x | hand | 10.000 km | 10.007 km | ±1 % |"
        );
        assert_eq!(row_id(&r), Some("unit_case"));
        let md = format!("a\n{BEGIN}\n| id | h |\n|---|\n{r}\n{END}\n| `x` | outside |\n");
        assert_eq!(readme_rows(&md), vec![r]);
    }
}
