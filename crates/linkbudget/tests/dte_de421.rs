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
use marsnet_linkbudget::assets::station::{
    EarthStation, LookAngles, MarsLook, MarsSite, SubPoint, sub_mars_point,
};
use marsnet_scenario::table::{Columns, TableLayout, TextTable};
use marsnet_validation::{Check, Tolerance, verify};

/// The acceptance tolerance on every angle, degrees.
const ANGLE_TOL_DEG: f64 = 0.05;

/// Light-time tolerance, s (VSOP87's ≤ 43 km is 0.14 ms).
const LIGHT_TIME_TOL_S: f64 = 1e-3;

const ENV: &str = "MARSNET_DE421_BSP";

/// The reference table: the `utc` column as text, every other column as numbers.
struct Reference {
    utc: Vec<String>,
    names: Vec<String>,
    values: Vec<Vec<f64>>,
}

impl Reference {
    /// The value of `column` at row `row`.
    fn at(&self, column: &str, row: usize) -> f64 {
        let k = self.names.iter().position(|n| n == column);
        self.values[k.unwrap_or_else(|| panic!("no column `{column}`"))][row]
    }
}

fn reference() -> Reference {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/dte_reference.csv");
    let text = std::fs::read_to_string(path).expect("read tests/data/dte_reference.csv");
    let layout = TableLayout::csv("CSV", "`utc,tdb_jd,gb_mars_el_deg,…`");
    let table = TextTable::parse(&text, path, layout).unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<String> = table.columns().iter().map(|n| (*n).to_owned()).collect();
    assert_eq!(names.len(), 14, "{names:?}");
    assert_eq!(names[..3], ["utc", "tdb_jd", "gb_mars_el_deg"], "{names:?}");
    let numeric: Vec<&str> = names[1..].iter().map(String::as_str).collect();
    let Columns { lines, values } = table.numbers(&numeric).unwrap_or_else(|e| panic!("{e}"));
    let all: Vec<&str> = text.lines().collect();
    let utc = lines
        .iter()
        .map(|&l| {
            all[l - 1]
                .split(',')
                .next()
                .unwrap_or_default()
                .trim()
                .to_owned()
        })
        .collect::<Vec<_>>();
    assert_eq!(utc.len(), 66);
    Reference {
        utc,
        names: names[1..].to_vec(),
        values,
    }
}

/// Signed difference of two angles in degrees, wrapped to (−180, 180].
fn dangle(got: f64, expected: f64) -> f64 {
    let d = (got - expected).rem_euclid(360.0);
    if d > 180.0 { d - 360.0 } else { d }
}

/// The geometry under test at one epoch.
struct Got {
    green_bank: LookAngles,
    effelsberg: LookAngles,
    sub_mars: SubPoint,
    insight: MarsLook,
}

/// How a quantity is compared with its reference.
enum Compare {
    /// `got − expected`.
    Difference,
    /// The angle difference wrapped to (−180°, 180°], times the cosine of the reference
    /// column named (an on-sky angle).
    OnSky(&'static str),
}

/// One compared quantity.
struct Quantity {
    name: &'static str,
    unit: &'static str,
    tol: f64,
    /// The reference column.
    column: &'static str,
    compare: Compare,
    got: fn(&Got) -> f64,
}

const fn angle(
    name: &'static str,
    column: &'static str,
    compare: Compare,
    got: fn(&Got) -> f64,
) -> Quantity {
    Quantity {
        name,
        unit: "deg",
        tol: ANGLE_TOL_DEG,
        column,
        compare,
        got,
    }
}

const fn light_time(name: &'static str, column: &'static str, got: fn(&Got) -> f64) -> Quantity {
    Quantity {
        name,
        unit: "s",
        tol: LIGHT_TIME_TOL_S,
        column,
        compare: Compare::Difference,
        got,
    }
}

/// A direction's two angles: the elevation-like one compared as a difference, the
/// azimuth-like one as an on-sky angle (times the cosine of the first one's reference).
const fn direction(
    names: [&'static str; 2],
    columns: [&'static str; 2],
    got: [fn(&Got) -> f64; 2],
) -> [Quantity; 2] {
    [
        angle(names[0], columns[0], Compare::Difference, got[0]),
        angle(names[1], columns[1], Compare::OnSky(columns[0]), got[1]),
    ]
}

const QUANTITIES: [Quantity; 12] = {
    let [gb_el, gb_az] = direction(
        [
            "Green Bank Mars elevation",
            "Green Bank Mars azimuth x cos el",
        ],
        ["gb_mars_el_deg", "gb_mars_az_deg"],
        [|g| g.green_bank.elevation_deg, |g| g.green_bank.azimuth_deg],
    );
    let [ef_el, ef_az] = direction(
        [
            "Effelsberg Mars elevation",
            "Effelsberg Mars azimuth x cos el",
        ],
        ["ef_mars_el_deg", "ef_mars_az_deg"],
        [|g| g.effelsberg.elevation_deg, |g| g.effelsberg.azimuth_deg],
    );
    let [sub_lat, sub_lon] = direction(
        ["sub-Mars geodetic latitude", "sub-Mars longitude x cos lat"],
        ["submars_lat_deg", "submars_lon_deg"],
        [|g| g.sub_mars.lat_deg, |g| g.sub_mars.lon_deg],
    );
    let [insight_el, insight_az] = direction(
        [
            "InSight Earth elevation (normal)",
            "InSight Earth azimuth x cos el",
        ],
        ["insight_earth_el_deg", "insight_earth_az_deg"],
        [|g| g.insight.elevation_deg, |g| g.insight.azimuth_deg],
    );
    [
        gb_el,
        gb_az,
        ef_el,
        ef_az,
        sub_lat,
        sub_lon,
        insight_el,
        angle(
            "InSight Earth elevation (radial)",
            "insight_earth_el_radial_deg",
            Compare::Difference,
            |g| g.insight.elevation_radial_deg,
        ),
        insight_az,
        light_time("light time Mars -> Green Bank", "gb_light_time_s", |g| {
            g.green_bank.light_time_s
        }),
        light_time("light time Mars -> geocentre", "geo_light_time_s", |g| {
            g.sub_mars.light_time_s
        }),
        light_time("light time Earth -> InSight", "insight_light_time_s", |g| {
            g.insight.light_time_s
        }),
    ]
};

/// Worst difference of one quantity, with where it happened.
struct Worst {
    quantity: &'static Quantity,
    diff: f64,
    expected: f64,
    got: f64,
    utc: String,
}

impl Worst {
    fn new(quantity: &'static Quantity) -> Self {
        Self {
            quantity,
            diff: 0.0,
            expected: f64::NAN,
            got: f64::NAN,
            utc: String::new(),
        }
    }

    /// Records `diff` (already scaled, e.g. azimuth × cos el) for `expected` vs `got`.
    fn add(&mut self, diff: f64, expected: f64, got: f64, utc: &str) {
        assert!(
            diff.is_finite(),
            "{}: non-finite at {utc}",
            self.quantity.name
        );
        if diff.abs() >= self.diff.abs() {
            self.diff = diff;
            self.expected = expected;
            self.got = got;
            self.utc = utc.to_owned();
        }
    }
}

/// One comparison with the reference table: the test making it and the ephemeris it uses.
struct Run<'e> {
    /// The test function (its harness rows carry this name).
    test: &'static str,
    label: &'static str,
    eph: &'e dyn Ephemeris,
}

/// Compares `run`'s geometry with the reference table at every epoch and checks the worst
/// difference of each quantity (and of TDB) against its tolerance.
fn check(run: Run<'_>) {
    let Run { test, label, eph } = run;
    let r = reference();
    let gb = EarthStation::green_bank();
    let ef = EarthStation::effelsberg();
    let insight = MarsSite::insight();
    let mut worst = QUANTITIES.each_ref().map(Worst::new);
    let mut worst_tdb_s = 0.0_f64;
    for (i, utc) in r.utc.iter().enumerate() {
        let t = tdb_seconds_j2000(parse_utc(utc).expect("utc"));
        let dt = (jd_tdb_from_tdb_seconds(t) - r.at("tdb_jd", i)) * 86_400.0;
        worst_tdb_s = worst_tdb_s.max(dt.abs());
        let got = Got {
            green_bank: gb.mars_look(eph, t).expect("Green Bank geometry"),
            effelsberg: ef.mars_look(eph, t).expect("Effelsberg geometry"),
            sub_mars: sub_mars_point(eph, t).expect("sub-Mars point"),
            insight: insight.earth_look(eph, t).expect("InSight geometry"),
        };
        for w in &mut worst {
            let q = w.quantity;
            let (expected, value) = (r.at(q.column, i), (q.got)(&got));
            let diff = match q.compare {
                Compare::Difference => value - expected,
                Compare::OnSky(cos_of) => {
                    dangle(value, expected) * r.at(cos_of, i).to_radians().cos()
                }
            };
            w.add(diff, expected, value, utc);
        }
    }
    println!(
        "[{label}] {} epochs; TDB (hifitime) vs skyfield TDB: worst {:.1e} s",
        r.utc.len(),
        worst_tdb_s
    );
    for x in &worst {
        let q = x.quantity;
        println!(
            "[{label}] {:<34} worst {:+.6} {} (tol {}) at {}: expected {:.6}, got {:.6}",
            q.name, x.diff, q.unit, q.tol, x.utc, x.expected, x.got
        );
    }
    let truth = "skyfield + DE421 (scripts/dte/, 66 epochs)";
    let mut checks = vec![Check {
        test,
        case: "TDB from UTC (hifitime vs skyfield): worst difference".into(),
        truth,
        unit: "s",
        expected: 0.0,
        got: worst_tdb_s,
        tolerance: Tolerance::Abs(1e-3),
        decimals: 9,
    }];
    checks.extend(worst.iter().map(|x| Check {
        test,
        case: format!("{}: worst difference ({})", x.quantity.name, x.utc),
        truth,
        unit: x.quantity.unit,
        expected: 0.0,
        got: x.diff,
        tolerance: Tolerance::Abs(x.quantity.tol),
        decimals: 6,
    }));
    verify(&checks);
}

#[test]
fn dte_geometry_vsop87_matches_de421_reference() {
    check(Run {
        test: "dte_geometry_vsop87_matches_de421_reference",
        label: "VSOP87",
        eph: &Vsop87Ephemeris::new(),
    });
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
    check(Run {
        test: "dte_geometry_spk_de421_matches_de421_reference",
        label: "SPK de421.bsp",
        eph: &eph,
    });
}
