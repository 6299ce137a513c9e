//! Direct-to-Earth geometry against a DE421/skyfield reference (issue 8 acceptance: "Earth
//! elevation from a Mars site and the sub-Mars point on Earth agree with a DE421-based
//! reference to 0.05°").
//!
//! Truth: `crates/linkbudget/tests/data/dte_reference.csv`, written by `scripts/dte/make_reference.py` (skyfield
//! with its own IAU 2000A/2006 Earth orientation and IERS UT1, JPL `de421.bsp`; the IAU 2015
//! Mars rotation implemented in the script from the pck00011 arrays) at 66 UTC epochs: every
//! minute of 2018-11-26 19:30–20:00 (InSight EDL) and 19:40 on each day 2018-05-05..06-08.
//! Quantities: astrometric Mars (light time, no aberration, no refraction) elevation/azimuth
//! at Green Bank and Effelsberg above the WGS84 geodetic horizon; the geodetic sub-Mars point;
//! the Earth's elevation (ellipsoid-normal and radial verticals) and azimuth at the InSight site;
//! light times.
//!
//! Under test: `marsnet_linkbudget::earth` (IAU 2006 precession + ERA, no nutation, no polar
//! motion, UT1 = UTC) and `marsnet_linkbudget::assets::station` on the VSOP87 ephemeris (19–43
//! km from DE421 for the Earth and Mars: ≤ 3e-7 rad at 1 AU), and on `SpkEphemeris` with JPL's
//! `de421.bsp`. Azimuth differences are compared as on-sky angles (× cos elevation).
//!
//! The VSOP87 test uses only the committed table and always runs. The SPK test is
//! `#[ignore = "needs MARSNET_DE421_BSP"]` and fails when run without the variable; run it with
//!
//! ```sh
//! pip install -r scripts/requirements-ci.txt
//! MARSNET_DE421_BSP=$(python scripts/de421/bsp_path.py) \
//!     cargo test --release -p marsnet-linkbudget -- --include-ignored
//! ```

use std::path::PathBuf;

use marsnet_dynamics::ephemeris::{Ephemeris, SpkEphemeris, Vsop87Ephemeris};
use marsnet_dynamics::time::{jd_tdb_from_tdb_seconds, parse_utc, tdb_seconds_j2000};
use marsnet_linkbudget::assets::station::{EarthStation, MarsSite, sub_mars_point};

/// The acceptance tolerance on every angle, degrees.
const ANGLE_TOL_DEG: f64 = 0.05;

/// Light-time tolerance, s (VSOP87's ≤ 43 km is 0.14 ms).
const LIGHT_TIME_TOL_S: f64 = 1e-3;

const ENV: &str = "MARSNET_DE421_BSP";

struct Row {
    utc: String,
    tdb_jd: f64,
    v: Vec<f64>,
}

/// Column indices after `utc` (the values of `Row::v`).
const TDB_JD: usize = 0;
const GB_EL: usize = 1;
const GB_AZ: usize = 2;
const GB_TAU: usize = 3;
const EF_EL: usize = 4;
const EF_AZ: usize = 5;
const SUB_LAT: usize = 6;
const SUB_LON: usize = 7;
const GEO_TAU: usize = 8;
const IN_EL: usize = 9;
const IN_EL_RADIAL: usize = 10;
const IN_AZ: usize = 11;
const IN_TAU: usize = 12;

fn reference() -> Vec<Row> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/dte_reference.csv");
    let text = std::fs::read_to_string(path).expect("read tests/data/dte_reference.csv");
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().expect("header line");
    assert!(header.starts_with("utc,tdb_jd,gb_mars_el_deg"), "{header}");
    let rows: Vec<Row> = lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let mut f = l.split(',');
            let utc = f.next().expect("utc").to_owned();
            let v: Vec<f64> = f.map(|x| x.parse().expect("number")).collect();
            assert_eq!(v.len(), 13, "{l}");
            Row {
                utc,
                tdb_jd: v[TDB_JD],
                v,
            }
        })
        .collect();
    assert_eq!(rows.len(), 66);
    rows
}

/// Signed difference of two angles in degrees, wrapped to (−180, 180].
fn dangle(got: f64, expected: f64) -> f64 {
    let d = (got - expected).rem_euclid(360.0);
    if d > 180.0 { d - 360.0 } else { d }
}

/// Worst difference of one quantity, with where it happened.
struct Worst {
    name: &'static str,
    unit: &'static str,
    tol: f64,
    diff: f64,
    expected: f64,
    got: f64,
    utc: String,
}

impl Worst {
    fn new(name: &'static str, unit: &'static str, tol: f64) -> Self {
        Self {
            name,
            unit,
            tol,
            diff: 0.0,
            expected: f64::NAN,
            got: f64::NAN,
            utc: String::new(),
        }
    }

    /// Records `diff` (already scaled, e.g. azimuth × cos el) for `expected` vs `got`.
    fn add(&mut self, diff: f64, expected: f64, got: f64, utc: &str) {
        assert!(diff.is_finite(), "{}: non-finite at {utc}", self.name);
        if diff.abs() >= self.diff.abs() {
            self.diff = diff;
            self.expected = expected;
            self.got = got;
            self.utc = utc.to_owned();
        }
    }
}

fn check(eph: &dyn Ephemeris, label: &str) {
    let rows = reference();
    let gb = EarthStation::green_bank();
    let ef = EarthStation::effelsberg();
    let insight = MarsSite::insight();
    let a = ANGLE_TOL_DEG;
    let mut w = [
        Worst::new("Green Bank Mars elevation", "deg", a),
        Worst::new("Green Bank Mars azimuth x cos el", "deg", a),
        Worst::new("Effelsberg Mars elevation", "deg", a),
        Worst::new("Effelsberg Mars azimuth x cos el", "deg", a),
        Worst::new("sub-Mars geodetic latitude", "deg", a),
        Worst::new("sub-Mars longitude x cos lat", "deg", a),
        Worst::new("InSight Earth elevation (normal)", "deg", a),
        Worst::new("InSight Earth elevation (radial)", "deg", a),
        Worst::new("InSight Earth azimuth x cos el", "deg", a),
        Worst::new("light time Mars -> Green Bank", "s", LIGHT_TIME_TOL_S),
        Worst::new("light time Mars -> geocentre", "s", LIGHT_TIME_TOL_S),
        Worst::new("light time Earth -> InSight", "s", LIGHT_TIME_TOL_S),
    ];
    let mut worst_tdb_s = 0.0_f64;
    for r in &rows {
        let t = tdb_seconds_j2000(parse_utc(&r.utc).expect("utc"));
        let dt = (jd_tdb_from_tdb_seconds(t) - r.tdb_jd) * 86_400.0;
        worst_tdb_s = worst_tdb_s.max(dt.abs());
        let v = &r.v;
        let u = r.utc.as_str();

        let g = gb.mars_look(eph, t).expect("Green Bank geometry");
        w[0].add(g.elevation_deg - v[GB_EL], v[GB_EL], g.elevation_deg, u);
        let cos_el = v[GB_EL].to_radians().cos();
        let daz = dangle(g.azimuth_deg, v[GB_AZ]) * cos_el;
        w[1].add(daz, v[GB_AZ], g.azimuth_deg, u);
        w[9].add(g.light_time_s - v[GB_TAU], v[GB_TAU], g.light_time_s, u);

        let e = ef.mars_look(eph, t).expect("Effelsberg geometry");
        w[2].add(e.elevation_deg - v[EF_EL], v[EF_EL], e.elevation_deg, u);
        let cos_el = v[EF_EL].to_radians().cos();
        let daz = dangle(e.azimuth_deg, v[EF_AZ]) * cos_el;
        w[3].add(daz, v[EF_AZ], e.azimuth_deg, u);

        let s = sub_mars_point(eph, t).expect("sub-Mars point");
        w[4].add(s.lat_deg - v[SUB_LAT], v[SUB_LAT], s.lat_deg, u);
        let dlon = dangle(s.lon_deg, v[SUB_LON]) * v[SUB_LAT].to_radians().cos();
        w[5].add(dlon, v[SUB_LON], s.lon_deg, u);
        w[10].add(s.light_time_s - v[GEO_TAU], v[GEO_TAU], s.light_time_s, u);

        let m = insight.earth_look(eph, t).expect("InSight geometry");
        w[6].add(m.elevation_deg - v[IN_EL], v[IN_EL], m.elevation_deg, u);
        let d = m.elevation_radial_deg - v[IN_EL_RADIAL];
        w[7].add(d, v[IN_EL_RADIAL], m.elevation_radial_deg, u);
        let cos_el = v[IN_EL].to_radians().cos();
        let daz = dangle(m.azimuth_deg, v[IN_AZ]) * cos_el;
        w[8].add(daz, v[IN_AZ], m.azimuth_deg, u);
        w[11].add(m.light_time_s - v[IN_TAU], v[IN_TAU], m.light_time_s, u);
    }
    println!(
        "[{label}] {} epochs; TDB (hifitime) vs skyfield TDB: worst {:.1e} s",
        rows.len(),
        worst_tdb_s
    );
    for x in &w {
        println!(
            "[{label}] {:<34} worst {:+.6} {} (tol {}) at {}: expected {:.6}, got {:.6}",
            x.name, x.diff, x.unit, x.tol, x.utc, x.expected, x.got
        );
    }
    assert!(worst_tdb_s < 1e-3, "TDB disagrees by {worst_tdb_s} s");
    for x in &w {
        assert!(
            x.diff.abs() <= x.tol,
            "[{label}] {}: {:+.6} {} exceeds {} at {} (expected {}, got {})",
            x.name,
            x.diff,
            x.unit,
            x.tol,
            x.utc,
            x.expected,
            x.got
        );
    }
}

#[test]
fn dte_geometry_vsop87_matches_de421_reference() {
    check(&Vsop87Ephemeris::new(), "VSOP87");
}

#[test]
#[ignore = "needs MARSNET_DE421_BSP"]
fn dte_geometry_spk_de421_matches_de421_reference() {
    let path = match std::env::var_os(ENV) {
        Some(p) if !p.is_empty() => PathBuf::from(p),
        _ => panic!(
            "{ENV} is not set: this test needs JPL's de421.bsp. Run \
             `{ENV}=$(python scripts/de421/bsp_path.py) cargo test --release -p \
             marsnet-linkbudget -- --include-ignored` (pip install -r scripts/requirements-ci.txt)"
        ),
    };
    let eph = SpkEphemeris::open(&path).expect("open de421.bsp");
    check(&eph, "SPK de421.bsp");
}
