//! VSOP87 (embedded ephemeris) against JPL DE421.
//!
//! Truth: `crates/dynamics/tests/data/de421_earth_mars.csv`, heliocentric ICRF states of the Earth (planet) and
//! Mars (system barycentre) at 44 TDB epochs 2000–2030, written by
//! `scripts/de421/make_reference.py` (jplephem + de421 from PyPI).
//!
//! Acceptance (spec 20-tcm, "Geometry and dynamics"): positions within 150 km at every epoch.
//! Velocities: see `VELOCITY_TOL_M_S` for the measured worst case and why the tolerance is what
//! it is.

mod common;

use common::{
    De421Checks, De421Row as Row, Largest, TABLE_BODIES, Worst, de421_reference as load,
    seconds_per_call, worst_by_body,
};

use marsnet_dynamics::ephemeris::frames::{
    ecliptic_to_icrf, ecliptic_to_icrf_iau2006, icrf_to_ecliptic, icrf_to_ecliptic_iau2006,
};
use marsnet_dynamics::ephemeris::{Body, Ephemeris, Vsop87Ephemeris};
use marsnet_dynamics::time::tdb_seconds_from_jd_tdb;
use marsnet_validation::verify;
use nalgebra::Vector3;

/// Spec acceptance: VSOP87 position within 150 km of DE421.
const POSITION_TOL_M: f64 = 150e3;

/// Velocity tolerance, m/s. Measured worst case over the table: 5.8 mm/s (Earth; Mars 4.8 mm/s).
/// That is the theory's own error, not the differentiation: the central difference in
/// `Vsop87Ephemeris` is good to 1e-4 m/s. VSOP87's position error (here up to 43 km) varies
/// with orbital periods, ω ≈ 1–2e-7 rad/s, so it implies velocity errors of ω·δr ≈ 4–9 mm/s,
/// as seen. The tolerance, 2 cm/s, is the velocity error that a 100–150 km position error at
/// orbital frequency would imply, i.e. the velocity counterpart of the 150 km acceptance, and
/// sits ≈ 3.5× above the measured worst case. A planet-velocity error of this size is
/// absorbed by the differential correction that retargets the injection to the Mars aimpoint,
/// and is small beside TCM sizes (tens of cm/s and more).
const VELOCITY_TOL_M_S: f64 = 0.02;

fn compare(rows: &[Row], body: Body, rotate: impl Fn(&Vector3<f64>) -> Vector3<f64>) -> Worst {
    let eph = Vsop87Ephemeris::new();
    let mut w = Worst::default();
    for row in rows.iter().filter(|r| r.body == body) {
        let s = eph
            .state_ecliptic(body, tdb_seconds_from_jd_tdb(row.jd_tdb))
            .expect("VSOP87 state");
        let r = rotate(&Vector3::new(s[0], s[1], s[2]));
        let v = rotate(&Vector3::new(s[3], s[4], s[5]));
        w.add(row, r, v);
    }
    w
}

#[test]
fn table_is_complete() {
    let rows = load();
    let earth = rows.iter().filter(|r| r.body == Body::Earth).count();
    let mars = rows.iter().filter(|r| r.body == Body::Mars).count();
    assert!(earth >= 40 && mars >= 40, "{earth} Earth, {mars} Mars rows");
    let (lo, hi) = rows
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), r| {
            (lo.min(r.jd_tdb), hi.max(r.jd_tdb))
        });
    // 2000-01-01 .. 2030-12-31
    assert!(lo >= 2_451_544.5 && hi <= 2_462_867.5, "span {lo}..{hi}");
    assert!(hi - lo > 25.0 * 365.25);
}

#[test]
fn vsop87_positions_and_velocities_match_de421() {
    let rows = load();
    let header = "      jd_tdb   body      |dr| km   |dv| m/s";
    let worst = worst_by_body(&Vsop87Ephemeris::new(), &rows, header, |row, e| {
        format!(
            "{:>12.3} {:>6} {:>12.3} {:>10.5}   expected r = {:.6e} km  got {:.6e} km",
            row.jd_tdb,
            row.body.name(),
            e.dr_m / 1e3,
            e.dv_m_s,
            row.r_m.norm() / 1e3,
            e.r_m.norm() / 1e3
        )
    });
    // The worst of either body, of position or of velocity.
    let over_bodies = |of: fn(&Worst) -> &Largest| {
        TABLE_BODIES
            .into_iter()
            .zip(worst.iter().map(of))
            .max_by(|a, b| a.1.diff.total_cmp(&b.1.diff))
            .expect("two bodies")
    };
    let (dr_body, dr) = over_bodies(|w| &w.r);
    let (dv_body, dv) = over_bodies(|w| &w.v);
    println!(
        "worst |dr| = {:.3} km ({dr_body} at JD {:.3}), tolerance {} km",
        dr.diff / 1e3,
        dr.jd,
        POSITION_TOL_M / 1e3
    );
    println!(
        "worst |dv| = {:.5} m/s ({dv_body} at JD {:.3}), tolerance {} m/s",
        dv.diff, dv.jd, VELOCITY_TOL_M_S
    );
    verify(
        &De421Checks {
            test: "vsop87_positions_and_velocities_match_de421",
            truth: "JPL DE421 (44 epochs 2000–2030, scripts/de421/)",
            position_tol_m: POSITION_TOL_M,
            velocity_tol_m_s: VELOCITY_TOL_M_S,
            decimals: [0, 5],
        }
        .of(&worst),
    );
}

#[test]
fn published_vsop87_rotation_beats_plain_obliquity() {
    // The ephemeris uses the VSOP87 → FK5 matrix (ε = 84381.4091″, ψ = −0.0990″); the plain
    // IAU 2006 obliquity rotation is the alternative named in the spec. Report both.
    let rows = load();
    for body in [Body::Earth, Body::Mars] {
        let a = compare(&rows, body, ecliptic_to_icrf);
        let b = compare(&rows, body, ecliptic_to_icrf_iau2006);
        println!(
            "{body}: VSOP87→FK5 worst |dr| {:.3} km (JD {:.3}), |dv| {:.5} m/s (JD {:.3}); \
             IAU 2006 Rx(ε) worst |dr| {:.3} km (JD {:.3}), |dv| {:.5} m/s (JD {:.3})",
            a.r.diff / 1e3,
            a.r.jd,
            a.v.diff,
            a.v.jd,
            b.r.diff / 1e3,
            b.r.jd,
            b.v.diff,
            b.v.jd
        );
        assert!(
            a.r.diff <= b.r.diff,
            "{body}: the published rotation should be at least as good"
        );
    }
}

#[test]
fn ecliptic_icrf_round_trip() {
    let rows = load();
    for row in &rows {
        let back = icrf_to_ecliptic(&ecliptic_to_icrf(&row.r_m));
        let fwd = ecliptic_to_icrf(&icrf_to_ecliptic(&row.r_m));
        assert!(
            (back - row.r_m).norm() < 1e-4,
            "{}",
            (back - row.r_m).norm()
        );
        assert!((fwd - row.r_m).norm() < 1e-4);
        let back06 = icrf_to_ecliptic_iau2006(&ecliptic_to_icrf_iau2006(&row.v_m_s));
        assert!((back06 - row.v_m_s).norm() < 1e-9);
        // DE421 states on the ecliptic: |z| of the Earth stays within a few thousand km.
        if row.body == Body::Earth {
            let z = icrf_to_ecliptic(&row.r_m).z;
            assert!(
                z.abs() < 1.0e7,
                "Earth ecliptic z = {z} m at JD {}",
                row.jd_tdb
            );
        }
    }
}

#[test]
fn vsop87_state_cost() {
    let eph = Vsop87Ephemeris::new();
    let n = 300;
    let mut acc = 0.0;
    for body in [Body::Earth, Body::Mars, Body::Jupiter] {
        let t = |k: u32| 2.4e8 + 3600.0 * f64::from(k);
        let (per_state, sum) =
            seconds_per_call(n, |k| eph.state_icrf(body, t(k)).expect("state")[0]);
        acc += sum;
        let (per_pos, sum) =
            seconds_per_call(n, |k| eph.position_icrf(body, t(k)).expect("position")[0]);
        acc += sum;
        println!(
            "{body}: {:.1} µs per state_icrf, {:.1} µs per position_icrf",
            per_state * 1e6,
            per_pos * 1e6
        );
    }
    assert!(acc.is_finite());
}
