//! Shared set-up of the DE421 validation tests: the committed reference table, the kernel's
//! path, and an ephemeris's worst differences from the table per body.
#![allow(dead_code)]

use marsnet_dynamics::ephemeris::{Body, Ephemeris};
use marsnet_dynamics::time::tdb_seconds_from_jd_tdb;
use marsnet_validation::{Check, Tolerance};
use nalgebra::Vector3;

/// One row of the committed DE421 reference table.
pub struct De421Row {
    /// TDB Julian date.
    pub jd_tdb: f64,
    /// Earth or Mars.
    pub body: Body,
    /// Heliocentric ICRF position, m.
    pub r_m: Vector3<f64>,
    /// Heliocentric ICRF velocity, m/s.
    pub v_m_s: Vector3<f64>,
}

/// `crates/dynamics/tests/data/de421_earth_mars.csv` (made by
/// `scripts/de421/make_reference.py`), in SI.
pub fn de421_reference() -> Vec<De421Row> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/de421_earth_mars.csv"
    );
    let text = std::fs::read_to_string(path).expect("read DE421 table");
    let mut rows = Vec::new();
    for line in text.lines() {
        if line.starts_with('#') || line.starts_with("jd_tdb") || line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f.len(), 8, "bad line {line}");
        let num = |i: usize| -> f64 { f[i].parse().expect("number") };
        let body = match f[1] {
            "earth" => Body::Earth,
            "mars" => Body::Mars,
            other => panic!("unknown body {other}"),
        };
        rows.push(De421Row {
            jd_tdb: num(0),
            body,
            r_m: Vector3::new(num(2), num(3), num(4)) * 1e3,
            v_m_s: Vector3::new(num(5), num(6), num(7)) * 1e3,
        });
    }
    rows
}

/// The environment variable naming JPL's `de421.bsp`.
pub const DE421_ENV: &str = "MARSNET_DE421_BSP";

/// The kernel's path from [`DE421_ENV`]; panics (the test fails) when it is not set.
pub fn de421_kernel() -> std::path::PathBuf {
    match std::env::var_os(DE421_ENV) {
        Some(p) if !p.is_empty() => std::path::PathBuf::from(p),
        _ => panic!(
            "{DE421_ENV} is not set: this test needs JPL's de421.bsp. Run \
             `{DE421_ENV}=$(python scripts/de421/bsp_path.py) cargo test --release -p \
             marsnet-dynamics -- --include-ignored` (pip install -r scripts/requirements-ci.txt)"
        ),
    }
}

/// Seconds per call of `eval(k)` over `k = 0..n` (wall clock), and the sum of its results (to
/// be checked finite, so that the calls are not optimised away).
pub fn seconds_per_call(n: u32, mut eval: impl FnMut(u32) -> f64) -> (f64, f64) {
    let start = std::time::Instant::now();
    let sum = (0..n).map(&mut eval).sum::<f64>();
    (start.elapsed().as_secs_f64() / f64::from(n), sum)
}

/// An ephemeris's state at a reference row's epoch and its distance from the reference.
pub struct RowError {
    /// The ephemeris's heliocentric ICRF position, m.
    pub r_m: Vector3<f64>,
    /// The ephemeris's heliocentric ICRF velocity, m/s.
    pub v_m_s: Vector3<f64>,
    /// `|r − r_reference|`, m.
    pub dr_m: f64,
    /// `|v − v_reference|`, m/s.
    pub dv_m_s: f64,
}

/// Evaluates `eph` at `row`'s epoch and body and compares with the row.
pub fn row_error(eph: &dyn Ephemeris, row: &De421Row) -> RowError {
    let s = eph
        .state_icrf(row.body, tdb_seconds_from_jd_tdb(row.jd_tdb))
        .unwrap_or_else(|e| panic!("{} at JD {}: {e}", row.body, row.jd_tdb));
    let r_m = Vector3::new(s[0], s[1], s[2]);
    let v_m_s = Vector3::new(s[3], s[4], s[5]);
    RowError {
        r_m,
        v_m_s,
        dr_m: (r_m - row.r_m).norm(),
        dv_m_s: (v_m_s - row.v_m_s).norm(),
    }
}

/// The bodies of the reference table, in the order of [`worst_by_body`]'s result.
pub const TABLE_BODIES: [Body; 2] = [Body::Earth, Body::Mars];

/// The largest difference of one vector quantity from the reference over a set of rows:
/// `|got − expected|`, and the row's epoch and the two vectors there.
#[derive(Default)]
pub struct Largest {
    /// `|got − expected|` (m or m/s).
    pub diff: f64,
    /// TDB Julian date of the row.
    pub jd: f64,
    /// The reference vector there.
    expected: Vector3<f64>,
    /// The ephemeris's vector there.
    got: Vector3<f64>,
}

impl Largest {
    /// Takes in `got` against `expected` at `jd` (ties: the later one is kept).
    pub fn add(&mut self, jd: f64, expected: Vector3<f64>, got: Vector3<f64>) {
        let diff = (got - expected).norm();
        if diff >= self.diff {
            *self = Self {
                diff,
                jd,
                expected,
                got,
            };
        }
    }

    /// The two vectors there, a line each (`  expected {name} = [x, y, z] {unit}`, then `got`),
    /// with `decimals` decimals.
    pub fn vectors(&self, name: &str, unit: &str, decimals: usize) -> String {
        let v = |x: &Vector3<f64>| {
            format!(
                "[{:.*}, {:.*}, {:.*}]",
                decimals, x.x, decimals, x.y, decimals, x.z
            )
        };
        format!(
            "  expected {name} = {} {unit}\n  got        {name} = {} {unit}",
            v(&self.expected),
            v(&self.got)
        )
    }
}

/// The worst position (m) and velocity (m/s) differences from the reference over a set of rows.
#[derive(Default)]
pub struct Worst {
    /// Position.
    pub r: Largest,
    /// Velocity.
    pub v: Largest,
}

impl Worst {
    /// Takes in the ephemeris's position `r_m` and velocity `v_m_s` at `row`.
    pub fn add(&mut self, row: &De421Row, r_m: Vector3<f64>, v_m_s: Vector3<f64>) {
        self.r.add(row.jd_tdb, row.r_m, r_m);
        self.v.add(row.jd_tdb, row.v_m_s, v_m_s);
    }
}

/// A comparison with the DE421 table as harness checks: the test making it, its truth and
/// tolerances, and the decimals of its rows.
pub struct De421Checks {
    /// The test function (its harness rows carry this name).
    pub test: &'static str,
    /// What marsnet's side is (`VSOP87`, `de421.bsp`) and the table.
    pub truth: &'static str,
    /// Position tolerance, m.
    pub position_tol_m: f64,
    /// Velocity tolerance, m/s.
    pub velocity_tol_m_s: f64,
    /// Decimals of the position (m) and velocity (m/s) rows.
    pub decimals: [usize; 2],
}

impl De421Checks {
    /// Per body of [`TABLE_BODIES`]: its worst position and velocity differences.
    pub fn of(&self, worst: &[Worst; 2]) -> Vec<Check> {
        let mut checks = Vec::new();
        for (body, w) in TABLE_BODIES.into_iter().zip(worst) {
            for (what, unit, l, tol, decimals) in [
                ("position", "m", &w.r, self.position_tol_m, self.decimals[0]),
                (
                    "velocity",
                    "m/s",
                    &w.v,
                    self.velocity_tol_m_s,
                    self.decimals[1],
                ),
            ] {
                checks.push(Check {
                    test: self.test,
                    case: format!("{body}: worst {what} difference (JD {:.3})", l.jd),
                    truth: self.truth,
                    unit,
                    expected: 0.0,
                    got: l.diff,
                    tolerance: Tolerance::Abs(tol),
                    decimals,
                });
            }
        }
        checks
    }
}

/// Compares `eph` with every row (printing `header`, then `line(row, error)` per row) and
/// returns the worst differences for each of [`TABLE_BODIES`].
pub fn worst_by_body(
    eph: &dyn Ephemeris,
    rows: &[De421Row],
    header: &str,
    line: impl Fn(&De421Row, &RowError) -> String,
) -> [Worst; 2] {
    println!("{header}");
    let mut worst = [Worst::default(), Worst::default()];
    for row in rows {
        let e = row_error(eph, row);
        println!("{}", line(row, &e));
        let k = TABLE_BODIES
            .iter()
            .position(|b| *b == row.body)
            .unwrap_or_else(|| panic!("{} is not a body of the table", row.body));
        worst[k].add(row, e.r_m, e.v_m_s);
    }
    worst
}
