//! Semantic validation of a deserialised scenario: [`Validate`] and its [`Invalid`] problems,
//! written as one-line declarative checks on a [`Checks`] collector.
//!
//! ```
//! use marsnet_scenario::{Checks, Invalid, Rule};
//!
//! /// Grid steps of this scenario.
//! const STEP_S: Rule = Rule::left_open(0.0, 60.0, "in (0, 60] s");
//!
//! let mut out: Vec<Invalid> = Vec::new();
//! let mut checks = Checks::new(&mut out);
//! let mut s = checks.section("station[0]");
//! s.check("lat_deg", 91.0, Rule::closed(-90.0, 90.0, "a latitude in [-90, 90] deg"));
//! s.check("lon_deg", 12.5, Rule::FINITE);
//! s.check("step_s", 0.0, STEP_S);
//! s.require("points", 1_usize, false, "in 2..=1000");
//! assert_eq!(out[0].key, "station[0].lat_deg");
//! assert_eq!(out[0].message, "must be a latitude in [-90, 90] deg (got 91)");
//! assert_eq!(out[1].message, "must be in (0, 60] s (got 0)");
//! assert_eq!(out[2].message, "must be in 2..=1000 (got 1)");
//! ```

use std::fmt::Display;
use std::ops::{Bound, RangeBounds};
use std::path::Path;

/// A value-range problem found after deserialisation.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Invalid {
    /// Dotted key path, e.g. `probe.beta_kg_m2`.
    pub key: String,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl Invalid {
    /// A problem at `key`.
    pub fn new(key: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            key: key.into(),
            message: message.into(),
        }
    }
}

/// Semantic validation of a deserialised scenario.
pub trait Validate {
    /// Every problem found (empty when valid).
    fn validate(&self) -> Vec<Invalid>;

    /// Make relative file paths in the scenario absolute against `base` (the scenario file's
    /// directory), so the resolved `config.toml` works from anywhere. Default: no paths.
    fn resolve_paths(&mut self, base: &std::path::Path) {
        let _ = base;
    }
}

/// Make an optional file path absolute against `base` (see [`Validate::resolve_paths`]):
/// `None` and absolute paths are left as they are.
pub fn resolve_path(path: &mut Option<String>, base: &Path) {
    if let Some(p) = path.as_deref()
        && Path::new(p).is_relative()
    {
        *path = Some(base.join(p).display().to_string());
    }
}

/// A scalar a check reads: a float must also be finite, an integer always is.
pub trait CheckedValue: Copy + Display {
    /// Whether the value is a finite number.
    fn is_finite_value(self) -> bool;
}

impl CheckedValue for f64 {
    fn is_finite_value(self) -> bool {
        self.is_finite()
    }
}

impl CheckedValue for usize {
    fn is_finite_value(self) -> bool {
        true
    }
}

impl CheckedValue for u64 {
    fn is_finite_value(self) -> bool {
        true
    }
}

/// What a scalar scenario value must be: finite and inside an interval, with the text that
/// says so (`allowed`, as in `must be {allowed} (got {value})`). Constant rules name the
/// ranges a scenario shares; a rule whose bound is another value is built where it is used.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rule<'a> {
    lo: Bound<f64>,
    hi: Bound<f64>,
    allowed: &'a str,
}

impl<'a> Rule<'a> {
    /// Any finite value.
    pub const FINITE: Rule<'static> = Rule::new(Bound::Unbounded, Bound::Unbounded, "finite");

    /// Finite and between the bounds `lo` and `hi`.
    pub const fn new(lo: Bound<f64>, hi: Bound<f64>, allowed: &'a str) -> Self {
        Self { lo, hi, allowed }
    }

    /// Finite and > 0.
    pub const fn positive(allowed: &'a str) -> Self {
        Self::above(0.0, allowed)
    }

    /// Finite and >= 0.
    pub const fn non_negative(allowed: &'a str) -> Self {
        Self::at_least(0.0, allowed)
    }

    /// Finite and > `lo`.
    pub const fn above(lo: f64, allowed: &'a str) -> Self {
        Self::new(Bound::Excluded(lo), Bound::Unbounded, allowed)
    }

    /// Finite and >= `lo`.
    pub const fn at_least(lo: f64, allowed: &'a str) -> Self {
        Self::new(Bound::Included(lo), Bound::Unbounded, allowed)
    }

    /// Finite and <= `hi`.
    pub const fn at_most(hi: f64, allowed: &'a str) -> Self {
        Self::new(Bound::Unbounded, Bound::Included(hi), allowed)
    }

    /// In the open interval (`lo`, `hi`).
    pub const fn open(lo: f64, hi: f64, allowed: &'a str) -> Self {
        Self::new(Bound::Excluded(lo), Bound::Excluded(hi), allowed)
    }

    /// In (`lo`, `hi`].
    pub const fn left_open(lo: f64, hi: f64, allowed: &'a str) -> Self {
        Self::new(Bound::Excluded(lo), Bound::Included(hi), allowed)
    }

    /// In [`lo`, `hi`).
    pub const fn right_open(lo: f64, hi: f64, allowed: &'a str) -> Self {
        Self::new(Bound::Included(lo), Bound::Excluded(hi), allowed)
    }

    /// In the closed interval [`lo`, `hi`].
    pub const fn closed(lo: f64, hi: f64, allowed: &'a str) -> Self {
        Self::new(Bound::Included(lo), Bound::Included(hi), allowed)
    }

    /// Whether `value` is finite and inside the interval.
    pub fn holds(&self, value: f64) -> bool {
        value.is_finite() && (self.lo, self.hi).contains(&value)
    }
}

/// Checks of one scenario section: each pushes an [`Invalid`] at `{prefix}.{name}` (just
/// `{name}` when the prefix is empty) onto the problem list it borrows, with the message
/// `must be {allowed} (got {value})` for the value checks.
#[derive(Debug)]
pub struct Checks<'a> {
    out: &'a mut Vec<Invalid>,
    prefix: String,
}

impl<'a> Checks<'a> {
    /// Checks with full keys (no prefix) pushing onto `out`.
    pub fn new(out: &'a mut Vec<Invalid>) -> Self {
        Self::at(out, "")
    }

    /// Run `checks` on a fresh problem list (full keys) and return it: the body of a
    /// [`Validate::validate`].
    pub fn collect(checks: impl FnOnce(&mut Checks)) -> Vec<Invalid> {
        let mut out = Vec::new();
        checks(&mut Checks::new(&mut out));
        out
    }

    /// Checks whose keys start with `prefix` (empty: no prefix) pushing onto `out`.
    pub fn at(out: &'a mut Vec<Invalid>, prefix: impl Into<String>) -> Self {
        Self {
            out,
            prefix: prefix.into(),
        }
    }

    /// The checks of the sub-section `name` (keys `{prefix}.{name}.…`).
    pub fn section(&mut self, name: impl Display) -> Checks<'_> {
        let prefix = self.key(name);
        Checks {
            out: self.out,
            prefix,
        }
    }

    /// The full key of `name` in this section (an empty `name`: the section's own key).
    pub fn key(&self, name: impl Display) -> String {
        let name = name.to_string();
        if self.prefix.is_empty() {
            name
        } else if name.is_empty() {
            self.prefix.clone()
        } else {
            format!("{}.{name}", self.prefix)
        }
    }

    /// The problem list, for validators that push with full keys themselves.
    pub fn problems(&mut self) -> &mut Vec<Invalid> {
        self.out
    }

    /// Push the problem `message` at `name`.
    pub fn push(&mut self, name: impl Display, message: impl Into<String>) {
        let key = self.key(name);
        self.out.push(Invalid::new(key, message));
    }

    /// `value` must be finite and satisfy `ok`; else `must be {allowed} (got {value})`.
    pub fn require(
        &mut self,
        name: impl Display,
        value: impl CheckedValue,
        ok: bool,
        allowed: &str,
    ) {
        if !value.is_finite_value() || !ok {
            self.push(name, format!("must be {allowed} (got {value})"));
        }
    }

    /// `value` must satisfy `rule`.
    pub fn check(&mut self, name: impl Display, value: f64, rule: Rule) {
        self.require(name, value, rule.holds(value), rule.allowed);
    }
}

/// Check a section field under its own name: `check_field!(c, s.name, RULE)` is
/// `c.check("name", s.name, RULE)` (scenario keys are the serde field names).
///
/// ```
/// use marsnet_scenario::{Checks, Rule, check_field};
///
/// struct Timeline {
///     step_s: f64,
/// }
/// let t = Timeline { step_s: -1.0 };
/// let mut out = Vec::new();
/// check_field!(Checks::at(&mut out, "timeline"), t.step_s, Rule::positive("> 0"));
/// assert_eq!(out[0].key, "timeline.step_s");
/// ```
#[macro_export]
macro_rules! check_field {
    ($checks:expr, $section:ident . $field:ident, $rule:expr) => {
        $checks.check(stringify!($field), $section.$field, $rule)
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Keys join with dots (none for an empty prefix); messages name what is allowed.
    #[test]
    fn sections_prefix_keys_and_messages_name_the_value() {
        let mut out = Vec::new();
        let mut root = Checks::new(&mut out);
        root.check("a", -1.0, Rule::positive("finite and > 0"));
        let mut s = root.section("s[1]");
        s.check("b", f64::NAN, Rule::FINITE);
        s.section("r").check("c", -0.5, Rule::non_negative(">= 0"));
        s.require("n", 7_usize, false, "in 2..=4");
        s.check("d", 90.0, Rule::open(-90.0, 90.0, "in (-90, 90) deg"));
        s.check("e", 60.0, Rule::left_open(0.0, 60.0, "in (0, 60] s"));
        s.check("f", f64::INFINITY, Rule::at_most(0.0, "<= 0"));
        s.section("h").push("", "the section itself");
        Checks::at(&mut out, "").push("g", "bad");
        out.extend(Checks::collect(|c| c.section("i").push("j", "collected")));
        let got: Vec<(&str, &str)> = out
            .iter()
            .map(|i| (i.key.as_str(), i.message.as_str()))
            .collect();
        assert_eq!(
            got,
            [
                ("a", "must be finite and > 0 (got -1)"),
                ("s[1].b", "must be finite (got NaN)"),
                ("s[1].r.c", "must be >= 0 (got -0.5)"),
                ("s[1].n", "must be in 2..=4 (got 7)"),
                ("s[1].d", "must be in (-90, 90) deg (got 90)"),
                ("s[1].f", "must be <= 0 (got inf)"),
                ("s[1].h", "the section itself"),
                ("g", "bad"),
                ("i.j", "collected"),
            ]
        );
    }

    /// Interval ends are open or closed as named.
    #[test]
    fn rules_hold_on_their_intervals() {
        let ends = |r: Rule| (r.holds(0.0), r.holds(1.0));
        assert_eq!(ends(Rule::open(0.0, 1.0, "")), (false, false));
        assert_eq!(ends(Rule::left_open(0.0, 1.0, "")), (false, true));
        assert_eq!(ends(Rule::right_open(0.0, 1.0, "")), (true, false));
        assert_eq!(ends(Rule::closed(0.0, 1.0, "")), (true, true));
        assert_eq!(ends(Rule::positive("")), (false, true));
        assert_eq!(ends(Rule::non_negative("")), (true, true));
        assert_eq!(ends(Rule::at_least(1.0, "")), (false, true));
        assert_eq!(ends(Rule::above(0.5, "")), (false, true));
        assert!(!Rule::FINITE.holds(f64::NEG_INFINITY) && !Rule::at_most(1.0, "").holds(2.0));
    }

    /// Relative paths join the base; absolute paths and `None` stay.
    #[test]
    fn resolve_path_joins_relative_paths_only() {
        let base = Path::new("/data/scenarios");
        let mut p = Some("tables/a.csv".to_string());
        resolve_path(&mut p, base);
        assert_eq!(p.as_deref(), Some("/data/scenarios/tables/a.csv"));
        let mut p = Some("/abs/b.csv".to_string());
        resolve_path(&mut p, base);
        assert_eq!(p.as_deref(), Some("/abs/b.csv"));
        let mut p = None;
        resolve_path(&mut p, base);
        assert_eq!(p, None);
    }
}
