//! Shared set-up for the validation tests.
#![allow(dead_code)]

use marsnet_dynamics::ephemeris::Body;
use marsnet_scenario::{Source, load};
use marsnet_probes::TargetScenario;
use nalgebra::Vector3;

/// The embedded default `target` scenario, loaded as the CLI loads it.
pub fn cerberus() -> TargetScenario {
    let src = Source::embedded("cerberus-network", "target").expect("embedded scenario");
    load::<TargetScenario>(&src, &[]).expect("loads").scenario
}

/// Relative difference |got − expected| / |expected|.
pub fn rel(got: f64, expected: f64) -> f64 {
    (got - expected).abs() / expected.abs()
}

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

/// `tests/data/de421_earth_mars.csv` (made by `scripts/de421/make_reference.py`), in SI.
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
