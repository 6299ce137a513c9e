//! `SpkEphemeris` (anise on JPL's `de421.bsp`) against the DE421 reference table.
//!
//! Truth: `crates/dynamics/tests/data/de421_earth_mars.csv`, heliocentric ICRF states of the Earth (planet) and
//! Mars (system barycentre, DE421 body 4) at 44 TDB epochs 2000–2030, written by
//! `scripts/de421/make_reference.py` with jplephem from the JPL export-format Chebyshev
//! coefficients of the PyPI package `de421` (Earth = EMB − Moon/(1 + EMRAT) built by hand).
//! The kernel under test is the SPK `de421.bsp`, given by the environment variable
//! `MARSNET_DE421_BSP` (`scripts/de421/bsp_path.py` prints its path inside the PyPI package
//! `skyfield-data`; the `de421` package has no `.bsp`). The SPK is a repackaging of the same
//! coefficients (and its 399-wrt-3 segment is the same EMB − Moon/(1 + EMRAT) construction;
//! its 499-wrt-4 segment is zero, so Mars 499 is body 4), so the two agree to round-off.
//!
//! The kernel tests are `#[ignore = "needs MARSNET_DE421_BSP"]` and fail when run without the
//! variable (they never pass without checking). Run them with
//!
//! ```sh
//! pip install -r scripts/requirements-ci.txt
//! MARSNET_DE421_BSP=$(python scripts/de421/bsp_path.py) \
//!     cargo test --release -p marsnet-dynamics -- --include-ignored
//! ```
//!
//! The error-path test needs no kernel and always runs.

mod common;

use common::{
    De421Checks, TABLE_BODIES, de421_kernel as kernel, de421_reference as load, seconds_per_call,
    worst_by_body,
};

use std::path::Path;

use marsnet_dynamics::ephemeris::spk::{NAIF_EARTH, NAIF_JUPITER_BARYCENTER, NAIF_MARS};
use marsnet_dynamics::ephemeris::{
    AU_M, Body, Ephemeris, EphemerisError, SpkEphemeris, TabulatedEphemeris,
};
use marsnet_validation::verify;
use nalgebra::Vector3;

/// Position tolerance, m (see `de421_bsp_matches_reference_table` for the measured worst case
/// and why).
const POSITION_TOL_M: f64 = 1e-3;

/// Velocity tolerance, m/s (see `de421_bsp_matches_reference_table`).
const VELOCITY_TOL_M_S: f64 = 1e-10;

fn open(path: &Path) -> SpkEphemeris {
    SpkEphemeris::open(path).unwrap_or_else(|e| panic!("cannot open {}: {e}", path.display()))
}

/// Measured (release build, x86-64, `de421.bsp` from skyfield-data 7.0.0) over the 44 epochs:
/// worst |dr| 0.076 mm for the Earth (JD 2462089.625) and 0.123 mm for Mars (JD 2458034.0);
/// worst |dv| 1.5e-11 m/s (Earth) and 1.2e-11 m/s (Mars).
///
/// Why the tolerances are what they are: both sides evaluate the same Chebyshev coefficients,
/// so what is left is floating-point arithmetic.
/// * Positions: an `f64` heliocentric coordinate of 1.4–2.7e11 m (Mars, and the Earth's
///   larger ones) has an ulp of 3.1e-5 m. Each side sums Clenshaw recurrences of 8–13 terms
///   per coordinate over two or three segments (jplephem in days on the export-format
///   intervals, anise in seconds on the SPK's), so a priori up to a few tens of ulp, ~1 mm;
///   measured: the worst is 4 ulp. 1 mm (≈ 8× the measured worst case) is the tightest tolerance that is
///   safe against that arithmetic, and is 1000× below the 1 m first asked for.
/// * Epochs: the table is at `f64` TDB Julian dates and the ephemeris takes TDB seconds
///   (JD − 2451545) × 86400. The subtraction is exact; so is the product for these epochs
///   (multiples of 270.375 days, and the two Phoenix epochs less than 4096 days after J2000,
///   whose 2⁻³¹-day grid times 86400 fits in 53 bits). For an arbitrary epoch the product
///   rounds to the `f64` grid of TDB seconds, by up to 1.5e-8 s in 2004–2008 and 6e-8 s in
///   2017–2034, i.e. up to 1.8 mm of Earth motion: a limit of `f64` TDB seconds as the trait's
///   time argument, not of the ephemeris, and not exercised here.
/// * The Earth: DE421's SPK 399-wrt-3 segment holds −Moon/(1 + EMRAT) precomputed by JPL, the
///   table forms it from the export-format Moon; a relative 1e-16 of 5e3 km, negligible.
/// * Velocities: an ulp of 30 km/s is 3.6e-12 m/s, the measured worst is 4 ulp; 1e-10 m/s is
///   ≈ 7× that, and 10⁷ times below a mm/s.
#[test]
#[ignore = "needs MARSNET_DE421_BSP"]
fn de421_bsp_matches_reference_table() {
    let path = kernel();
    let eph = open(&path);
    let rows = load();
    assert!(rows.len() >= 80, "{} rows", rows.len());
    let header = "      jd_tdb   body      |dr| mm     |dv| m/s";
    let worst = worst_by_body(&eph, &rows, header, |row, e| {
        format!(
            "{:>12.3} {:>6} {:>12.4} {:>12.3e}",
            row.jd_tdb,
            row.body.name(),
            e.dr_m * 1e3,
            e.dv_m_s
        )
    });
    for (body, w) in TABLE_BODIES.into_iter().zip(&worst) {
        println!(
            "{body}: worst |dr| = {:.4} mm at JD {:.3}\n{}",
            w.r.diff * 1e3,
            w.r.jd,
            w.r.vectors("r", "m", 6)
        );
        println!(
            "{body}: worst |dv| = {:.3e} m/s at JD {:.3}\n{}",
            w.v.diff,
            w.v.jd,
            w.v.vectors("v", "m/s", 12)
        );
    }
    println!("tolerances: {POSITION_TOL_M} m, {VELOCITY_TOL_M_S} m/s");
    verify(
        &De421Checks {
            test: "de421_bsp_matches_reference_table",
            truth: "the DE421 table (de421.bsp read by anise vs jplephem)",
            position_tol_m: POSITION_TOL_M,
            velocity_tol_m_s: VELOCITY_TOL_M_S,
            decimals: [7, 13],
        }
        .of(&worst),
    );
}

#[test]
#[ignore = "needs MARSNET_DE421_BSP"]
fn de421_bsp_ids_coverage_jupiter_and_cost() {
    let path = kernel();
    let start = std::time::Instant::now();
    let eph = open(&path);
    println!(
        "open {}: {:.1} ms",
        path.display(),
        start.elapsed().as_secs_f64() * 1e3
    );
    assert_eq!(eph.path(), path.as_path());
    assert_eq!(eph.naif_id(Body::Earth), Some(NAIF_EARTH));
    assert_eq!(eph.naif_id(Body::Mars), Some(NAIF_MARS));
    assert_eq!(eph.naif_id(Body::Jupiter), Some(NAIF_JUPITER_BARYCENTER));

    // DE421: 1899-07-29 to 2053-10-09 TDB (0h), the same for every segment.
    let span = eph.span_s(Body::Earth).expect("Earth span");
    println!("Earth span: {span:?} s TDB past J2000");
    assert_eq!(span, (-3_169_195_200.0, 1_696_852_800.0));
    assert_eq!(eph.span_s(Body::Mars), Some(span));
    assert_eq!(eph.span_s(Body::Jupiter), Some(span));
    let after = span.1 + 86_400.0;
    match eph.state_icrf(Body::Mars, after) {
        Err(EphemerisError::OutOfRange {
            body: Body::Mars,
            min_s,
            max_s,
            ..
        }) => assert_eq!((min_s, max_s), span),
        other => panic!("expected OutOfRange, got {other:?}"),
    }
    assert!(matches!(
        eph.state_icrf(Body::Earth, f64::NAN),
        Err(EphemerisError::NonFiniteEpoch { .. })
    ));
    assert_eq!(
        eph.state_icrf(Body::Sun, 0.0).expect("Sun"),
        nalgebra::Vector6::zeros()
    );

    // Jupiter barycentre at J2000: ≈ 4.97 AU from the Sun, ≈ 13 km/s (plausibility; the table
    // has no Jupiter rows).
    let j = eph.state_icrf(Body::Jupiter, 0.0).expect("Jupiter");
    let r_au = Vector3::new(j[0], j[1], j[2]).norm() / AU_M;
    let v = Vector3::new(j[3], j[4], j[5]).norm();
    println!("Jupiter at J2000: {r_au:.4} AU, {v:.1} m/s");
    assert!((4.9..5.1).contains(&r_au), "{r_au}");
    assert!((12_000.0..14_000.0).contains(&v), "{v}");

    // Cost of a state, and a tabulated copy at 0.5-day nodes against the direct evaluation.
    let n = 20_000;
    let mut acc = 0.0;
    for body in [Body::Earth, Body::Mars, Body::Jupiter] {
        let (per, sum) = seconds_per_call(n, |k| {
            eph.state_icrf(body, 2.4e8 + 37.0 * f64::from(k))
                .expect("state")[0]
        });
        acc += sum;
        println!("{body}: {:.2} µs per state_icrf", per * 1e6);
    }
    assert!(acc.is_finite());
    let (t0, t1) = (2.4e8, 2.4e8 + 300.0 * 86_400.0);
    let start = std::time::Instant::now();
    let table =
        TabulatedEphemeris::new(&eph, &[Body::Earth, Body::Mars], t0, t1, 43_200.0).expect("table");
    println!(
        "TabulatedEphemeris, 300 days at 0.5-day nodes, Earth + Mars: built in {:.2} ms",
        start.elapsed().as_secs_f64() * 1e3
    );
    let mut worst: f64 = 0.0;
    for k in 0..3000 {
        let t = t0 + 8640.0 * f64::from(k) + 1234.5;
        let a = table.position_icrf(Body::Earth, t).expect("table");
        let b = eph.position_icrf(Body::Earth, t).expect("direct");
        worst = worst.max((a - b).norm());
    }
    println!("table vs direct, Earth, worst |dr| = {worst:.3} m");
    assert!(worst < 20.0, "{worst}");
}

#[test]
#[ignore = "needs MARSNET_DE421_BSP"]
fn de421_bsp_shared_across_threads() {
    let path = kernel();
    let eph = std::sync::Arc::new(open(&path));
    let serial: Vec<_> = (0..4)
        .map(|k| {
            eph.state_icrf(Body::Earth, 1e8 * f64::from(k))
                .expect("state")
        })
        .collect();
    let parallel: Vec<_> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..4)
            .map(|k| {
                let eph = std::sync::Arc::clone(&eph);
                scope.spawn(move || eph.state_icrf(Body::Earth, 1e8 * f64::from(k)))
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("thread").expect("state"))
            .collect()
    });
    assert_eq!(serial, parallel);
}

#[test]
fn missing_and_non_spk_files_are_errors_naming_the_path() {
    let dir = tempfile::tempdir().expect("tempdir");
    let missing = dir.path().join("no-such-kernel.bsp");
    match SpkEphemeris::open(&missing) {
        Err(e @ EphemerisError::Spk { .. }) => {
            let msg = e.to_string();
            println!("missing file: {msg}");
            assert!(msg.contains(&missing.display().to_string()), "{msg}");
        }
        other => panic!("expected an Spk error, got {other:?}"),
    }

    let text = dir.path().join("notes.txt");
    std::fs::write(&text, "this is not an SPK kernel\n".repeat(100)).expect("write");
    let err = SpkEphemeris::open(&text).expect_err("a text file is no SPK");
    println!("text file: {err}");
    assert!(matches!(err, EphemerisError::Spk { .. }));
    assert!(
        err.to_string().contains(&text.display().to_string()),
        "{err}"
    );

    let tiny = dir.path().join("tiny.bsp");
    std::fs::write(&tiny, b"DAF/SPK").expect("write");
    let err = SpkEphemeris::open(&tiny).expect_err("a truncated file is no SPK");
    println!("truncated file: {err}");
    assert!(
        err.to_string().contains(&tiny.display().to_string()),
        "{err}"
    );
}
