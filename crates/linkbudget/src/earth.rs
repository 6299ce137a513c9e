//! Earth orientation for ground stations: WGS84 geodetic ↔ terrestrial Cartesian, the
//! terrestrial → celestial (ICRF) rotation, topocentric azimuth/elevation and sub-points.
//!
//! # Model
//!
//! * **Stations.** Geodetic latitude φ, east longitude λ and height h above the WGS84
//!   ellipsoid (a = 6 378 137 m, f = 1/298.257 223 563, e² = f(2 − f)) map to terrestrial
//!   (ITRF ≈ WGS84) Cartesian coordinates by
//!   r = ((N + h) cos φ cos λ, (N + h) cos φ sin λ, (N (1 − e²) + h) sin φ),
//!   N = a / √(1 − e² sin² φ) ([`geodetic_to_itrf`]); the inverse is the usual fixed-point
//!   iteration on φ ([`itrf_to_geodetic`], converged to 1e-15 rad, valid from the geocentre's
//!   neighbourhood out to interplanetary distances).
//! * **Terrestrial → celestial.** The IAU 2006/2000 CIO-based chain of the IERS Conventions
//!   (2010) ch. 5, r_GCRS = Q(t) R(t) W(t) r_ITRS, cut down to what 0.05° needs:
//!   * W (polar motion) = identity: the pole offset is ≤ 0.5″ (1.4e-4°), neglected;
//!   * R = R3(−ERA), the Earth Rotation Angle
//!     ERA = 2π (0.779 057 273 264 0 + 1.002 737 811 911 354 48 D_U), D_U = JD(UT1) − 2451545.0,
//!     with UT1 ≈ UTC (|UT1 − UTC| < 0.9 s by the definition of UTC, ≤ 0.004° of rotation;
//!     UTC from the TDB epoch through hifitime's leap-second table, see
//!     [`marsnet_dynamics::time`]);
//!   * Q = the CIP/CIO matrix built from the X, Y coordinates of the *mean* pole of date, i.e.
//!     the third row of the IAU 2006 bias–precession matrix from the Fukushima–Williams angles
//!     (γ̄, φ̄, ψ̄, ε_A of Hilton et al. 2006 / IERS 2010 eq. 5.40, SOFA `iauPfw06`,
//!     PB = R1(−ε_A) R3(−ψ̄) R1(φ̄) R3(γ̄)), and the CIO locator s = −XY/2 + its polynomial
//!     part (94 + 3808.65 t − 122.68 t² − 72574.11 t³ µas); nutation is neglected: its
//!     amplitude, 17.2″ in longitude and 9.2″ in obliquity, moves the pole by ≤ 7″ in X and
//!     9″ in Y (≤ 0.003°), and the periodic part of s is below 1 mas. The frame bias (≈ 23 mas)
//!     is inside the FW angles. Precession time t = Julian centuries of TDB (≈ TT, within
//!     1.7 ms) from J2000.
//!
//!   So ITRF → ICRF is M = C(X, Y, s)ᵀ R3(ERA)ᵀ with C = R3(−(E + s)) R2(d) R3(E),
//!   X = sin d cos E, Y = sin d sin E (SOFA `iauC2ixys`, frame rotations
//!   R3(θ) = [[c, s, 0], [−s, c, 0], [0, 0, 1]]). GCRS and ICRF axes are the same; the origin
//!   difference is carried by the caller (heliocentric Earth + geocentric station).
//!   Total neglected: ≲ 0.008° (worst-case sum of nutation, UT1 − UTC and polar motion), well
//!   inside the 0.05° the DTE geometry needs; measured against skyfield (full IAU 2000A/2006
//!   and IERS UT1) in `tests/dte_de421.rs`: ≤ 0.0014° on Mars's elevation/azimuth at Green
//!   Bank and Effelsberg and on the sub-Mars point in 2018.
//! * **Topocentric azimuth/elevation** ([`topocentric_az_el`]): the station → target vector in
//!   terrestrial axes, projected on the geodetic east/north/up at the station; elevation above
//!   the *geodetic* horizon (the plane normal to the ellipsoid normal), azimuth from north
//!   through east in [0, 2π). Geometric directions: no refraction, no aberration (annual
//!   aberration ≤ 20.5″ ≈ 0.006°, diurnal ≤ 0.3″).
//! * **Sub-points.** [`sub_point_of_position`]: geodetic latitude/longitude of the point on the
//!   ellipsoid whose normal passes through a geocentric position, i.e. where the target is at
//!   the geodetic zenith (the same as the latitude/longitude of [`itrf_to_geodetic`] of the
//!   position). [`sub_point_of_direction`]: where a direction (a target at infinity) is at the
//!   geodetic zenith, i.e. the ellipsoid normal is parallel to the direction: φ = asin(û_z),
//!   λ = atan2(û_y, û_x) in terrestrial axes. For Mars (≥ 0.37 AU) the two differ by at most
//!   a / ρ ≤ 1.2e-4 rad (0.007°), 0.0025° at InSight's EDL.
//!
//! Epochs are TDB seconds past J2000 (the dynamics' working variable); positions are m and
//! angles rad inside, with units in the names at the boundaries.

use std::f64::consts::TAU;

use marsnet_dynamics::frames::local_une;
use marsnet_dynamics::time::{J2000_JD, epoch_from_tdb_seconds};
use nalgebra::{Matrix3, Vector3};
use thiserror::Error;

/// WGS84 semi-major axis, m.
pub const WGS84_A_M: f64 = 6_378_137.0;

/// WGS84 flattening.
pub const WGS84_F: f64 = 1.0 / 298.257_223_563;

/// WGS84 first eccentricity squared e² = f (2 − f).
pub const WGS84_E2: f64 = WGS84_F * (2.0 - WGS84_F);

/// Arc seconds to radians.
const ARCSEC_RAD: f64 = std::f64::consts::PI / (180.0 * 3600.0);

/// Seconds per Julian century.
const S_PER_CENTURY: f64 = 36_525.0 * 86_400.0;

/// Errors from Earth-orientation queries.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum EarthError {
    /// The epoch is not a finite number.
    #[error("epoch {tdb_s} s TDB past J2000 is not finite")]
    NonFiniteEpoch {
        /// The epoch given, TDB seconds past J2000.
        tdb_s: f64,
    },
    /// A position or direction is not usable (zero or not finite).
    #[error("degenerate vector for {what}: {vector:?} (zero or not finite)")]
    DegenerateVector {
        /// Which input.
        what: &'static str,
        /// Its components (m for positions; as given for directions).
        vector: [f64; 3],
    },
}

/// A point given by WGS84 geodetic coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geodetic {
    /// Geodetic latitude, rad (north positive).
    pub lat_rad: f64,
    /// East longitude, rad, in (−π, π].
    pub lon_rad: f64,
    /// Height above the WGS84 ellipsoid, m.
    pub height_m: f64,
}

impl Geodetic {
    /// Geodetic latitude, degrees.
    #[must_use]
    pub fn lat_deg(&self) -> f64 {
        self.lat_rad.to_degrees()
    }

    /// East longitude, degrees, in (−180, 180].
    #[must_use]
    pub fn lon_deg(&self) -> f64 {
        self.lon_rad.to_degrees()
    }
}

/// Terrestrial (ITRF ≈ WGS84) Cartesian position, m, of a point at geodetic latitude
/// `lat_rad`, east longitude `lon_rad` and height `height_m` above the WGS84 ellipsoid.
#[must_use]
pub fn geodetic_to_itrf(lat_rad: f64, lon_rad: f64, height_m: f64) -> Vector3<f64> {
    let (sp, cp) = lat_rad.sin_cos();
    let (sl, cl) = lon_rad.sin_cos();
    let n = WGS84_A_M / (1.0 - WGS84_E2 * sp * sp).sqrt();
    Vector3::new(
        (n + height_m) * cp * cl,
        (n + height_m) * cp * sl,
        (n * (1.0 - WGS84_E2) + height_m) * sp,
    )
}

/// WGS84 geodetic coordinates of a terrestrial Cartesian position (m).
///
/// # Errors
/// [`EarthError::DegenerateVector`] for a non-finite position or the geocentre itself.
pub fn itrf_to_geodetic(r_itrf_m: &Vector3<f64>) -> Result<Geodetic, EarthError> {
    if !r_itrf_m.iter().all(|c| c.is_finite()) || r_itrf_m.norm() == 0.0 {
        return Err(EarthError::DegenerateVector {
            what: "terrestrial position",
            vector: (*r_itrf_m).into(),
        });
    }
    let (x, y, z) = (r_itrf_m.x, r_itrf_m.y, r_itrf_m.z);
    let p = x.hypot(y);
    let mut lat = z.atan2(p * (1.0 - WGS84_E2));
    let mut n = WGS84_A_M;
    for _ in 0..30 {
        let s = lat.sin();
        n = WGS84_A_M / (1.0 - WGS84_E2 * s * s).sqrt();
        let next = (z + WGS84_E2 * n * s).atan2(p);
        let done = (next - lat).abs() < 1e-15;
        lat = next;
        if done {
            break;
        }
    }
    let (s, c) = lat.sin_cos();
    // Height along the normal, well conditioned at every latitude.
    let height_m = p * c + z * s - n * (1.0 - WGS84_E2 * s * s);
    Ok(Geodetic {
        lat_rad: lat,
        lon_rad: y.atan2(x),
        height_m,
    })
}

/// Frame (passive) rotation about x.
fn r1(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, s, 0.0, -s, c)
}

/// Frame (passive) rotation about y.
fn r2(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c)
}

/// Frame (passive) rotation about z.
fn r3(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
}

fn poly(t: f64, c: &[f64]) -> f64 {
    c.iter().rev().fold(0.0, |acc, &k| acc * t + k)
}

fn check_epoch(tdb_s: f64) -> Result<(), EarthError> {
    if tdb_s.is_finite() {
        Ok(())
    } else {
        Err(EarthError::NonFiniteEpoch { tdb_s })
    }
}

/// IAU 2006 bias–precession matrix PB (GCRS → mean equator and equinox of date) from the
/// Fukushima–Williams angles, at `tdb_s` TDB seconds past J2000 (TDB ≈ TT).
///
/// # Errors
/// [`EarthError::NonFiniteEpoch`].
pub fn bias_precession_matrix(tdb_s: f64) -> Result<Matrix3<f64>, EarthError> {
    check_epoch(tdb_s)?;
    let t = tdb_s / S_PER_CENTURY;
    let gamb = poly(
        t,
        &[
            -0.052928,
            10.556378,
            0.4932044,
            -0.00031238,
            -0.000002788,
            0.0000000260,
        ],
    ) * ARCSEC_RAD;
    let phib = poly(
        t,
        &[
            84381.412819,
            -46.811016,
            0.0511268,
            0.00053289,
            -0.000000440,
            -0.0000000176,
        ],
    ) * ARCSEC_RAD;
    let psib = poly(
        t,
        &[
            -0.041775,
            5038.481484,
            1.5584175,
            -0.00018522,
            -0.000026452,
            -0.0000000148,
        ],
    ) * ARCSEC_RAD;
    let epsa = poly(
        t,
        &[
            84381.406,
            -46.836769,
            -0.0001831,
            0.00200340,
            -0.000000576,
            -0.0000000434,
        ],
    ) * ARCSEC_RAD;
    Ok(r1(-epsa) * r3(-psib) * r1(phib) * r3(gamb))
}

/// Days from hifitime's reference epoch 1900-01-01T00:00:00 (JD 2415020.5, the origin of
/// `Epoch::to_utc_seconds`) to J2000 (JD 2451545.0).
const HIFITIME_REF_TO_J2000_DAYS: f64 = J2000_JD - 2_415_020.5;

/// UT1 days from J2000 (JD 2451545.0), with UT1 ≈ UTC (see the module docs): the UTC calendar
/// reading, leap seconds not counted. Seconds past 1900 as an `f64` resolve 0.5 µs.
fn ut1_days_j2000(tdb_s: f64) -> f64 {
    epoch_from_tdb_seconds(tdb_s).to_utc_seconds() / 86_400.0 - HIFITIME_REF_TO_J2000_DAYS
}

/// Earth Rotation Angle (IERS 2010 eq. 5.15), rad in [0, 2π), at `tdb_s` TDB seconds past
/// J2000, taking UT1 = UTC.
///
/// # Errors
/// [`EarthError::NonFiniteEpoch`].
pub fn earth_rotation_angle_rad(tdb_s: f64) -> Result<f64, EarthError> {
    check_epoch(tdb_s)?;
    let d = ut1_days_j2000(tdb_s);
    // Split off whole days first: 1.0027… D is ~7e3 turns near 2020.
    let turns = d.rem_euclid(1.0) + 0.779_057_273_264_0 + 0.002_737_811_911_354_48 * d;
    Ok(turns.rem_euclid(1.0) * TAU)
}

/// Rotation matrix from terrestrial (ITRF) to celestial (ICRF/GCRS) axes at `tdb_s` TDB
/// seconds past J2000: r_icrf = M r_itrf (model in the module docs: IAU 2006 precession, ERA,
/// no nutation, no polar motion, UT1 = UTC).
///
/// # Errors
/// [`EarthError::NonFiniteEpoch`].
pub fn itrf_to_icrf(tdb_s: f64) -> Result<Matrix3<f64>, EarthError> {
    let pb = bias_precession_matrix(tdb_s)?;
    let (x, y) = (pb[(2, 0)], pb[(2, 1)]);
    let t = tdb_s / S_PER_CENTURY;
    let s = -0.5 * x * y + poly(t, &[94.0, 3808.65, -122.68, -72574.11]) * 1e-6 * ARCSEC_RAD;
    let r2_ = x * x + y * y;
    let e = if r2_ > 0.0 { y.atan2(x) } else { 0.0 };
    let d = (r2_ / (1.0 - r2_)).sqrt().atan();
    let c2i = r3(-(e + s)) * r2(d) * r3(e);
    let era = earth_rotation_angle_rad(tdb_s)?;
    let c2t = r3(era) * c2i;
    Ok(c2t.transpose())
}

/// Geocentric ICRF position (m) at `tdb_s` of a station at WGS84 geodetic coordinates.
///
/// # Errors
/// [`EarthError::NonFiniteEpoch`].
pub fn station_icrf(station: &Geodetic, tdb_s: f64) -> Result<Vector3<f64>, EarthError> {
    let r = geodetic_to_itrf(station.lat_rad, station.lon_rad, station.height_m);
    Ok(itrf_to_icrf(tdb_s)? * r)
}

/// Azimuth (rad, from north through east, in [0, 2π)) and elevation (rad, above the geodetic
/// horizon) of a target at geocentric ICRF position `target_geocentric_icrf_m` (m) seen from
/// `station` at `tdb_s`. Purely geometric: the caller applies light time by where it places
/// the target (see [`crate::assets::station`]).
///
/// # Errors
/// [`EarthError::NonFiniteEpoch`]; [`EarthError::DegenerateVector`] if the target is at the
/// station or not finite.
pub fn topocentric_az_el(
    station: &Geodetic,
    target_geocentric_icrf_m: &Vector3<f64>,
    tdb_s: f64,
) -> Result<(f64, f64), EarthError> {
    let m = itrf_to_icrf(tdb_s)?;
    let site = geodetic_to_itrf(station.lat_rad, station.lon_rad, station.height_m);
    let rel = m.transpose() * target_geocentric_icrf_m - site;
    let range = rel.norm();
    if !range.is_finite() || range == 0.0 {
        return Err(EarthError::DegenerateVector {
            what: "station-to-target vector",
            vector: rel.into(),
        });
    }
    let u = rel / range;
    let (up, north, east) = local_une(station.lat_rad, station.lon_rad);
    let el = u.dot(&up).clamp(-1.0, 1.0).asin();
    let az = u.dot(&east).atan2(u.dot(&north)).rem_euclid(TAU);
    Ok((az, el))
}

/// Geodetic latitude/longitude (rad; `height_m` = 0) of the point of the WGS84 ellipsoid whose
/// normal passes through the geocentric ICRF position `target_geocentric_icrf_m` (m): where the
/// target is at the geodetic zenith at `tdb_s`.
///
/// # Errors
/// [`EarthError::NonFiniteEpoch`]; [`EarthError::DegenerateVector`] for a non-finite or zero
/// position.
pub fn sub_point_of_position(
    target_geocentric_icrf_m: &Vector3<f64>,
    tdb_s: f64,
) -> Result<Geodetic, EarthError> {
    let r_itrf = itrf_to_icrf(tdb_s)?.transpose() * target_geocentric_icrf_m;
    let g = itrf_to_geodetic(&r_itrf)?;
    Ok(Geodetic { height_m: 0.0, ..g })
}

/// Geodetic latitude/longitude (rad; `height_m` = 0) where the ICRF direction `direction_icrf`
/// is at the geodetic zenith at `tdb_s` (ellipsoid normal parallel to it).
///
/// # Errors
/// [`EarthError::NonFiniteEpoch`]; [`EarthError::DegenerateVector`] for a non-finite or zero
/// direction.
pub fn sub_point_of_direction(
    direction_icrf: &Vector3<f64>,
    tdb_s: f64,
) -> Result<Geodetic, EarthError> {
    let norm = direction_icrf.norm();
    if !norm.is_finite() || norm == 0.0 {
        return Err(EarthError::DegenerateVector {
            what: "direction",
            vector: (*direction_icrf).into(),
        });
    }
    let u = itrf_to_icrf(tdb_s)?.transpose() * (direction_icrf / norm);
    Ok(Geodetic {
        lat_rad: u.z.clamp(-1.0, 1.0).asin(),
        lon_rad: u.y.atan2(u.x),
        height_m: 0.0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn geodetic_round_trip_and_known_points() {
        // Equator/prime meridian and the pole.
        let r = geodetic_to_itrf(0.0, 0.0, 0.0);
        assert!(close(r.x, WGS84_A_M, 1e-9) && r.y == 0.0 && r.z == 0.0);
        let pole = geodetic_to_itrf(std::f64::consts::FRAC_PI_2, 0.0, 0.0);
        let b = WGS84_A_M * (1.0 - WGS84_F);
        assert!(close(pole.z, b, 1e-6), "polar radius {} vs {b}", pole.z);
        for (lat, lon, h) in [
            (38.4331_f64, -79.8398_f64, 824.0),
            (50.5248, 6.8836, 417.0),
            (-89.9, 170.0, -50.0),
            (10.0, 20.0, 2.0e11),
        ] {
            let r = geodetic_to_itrf(lat.to_radians(), lon.to_radians(), h);
            let g = itrf_to_geodetic(&r).expect("finite");
            println!(
                "({lat}, {lon}, {h}) -> ({:.12}, {:.12}, {:.6})",
                g.lat_deg(),
                g.lon_deg(),
                g.height_m
            );
            assert!(close(g.lat_deg(), lat, 1e-10));
            assert!(close(g.lon_deg(), lon, 1e-10));
            assert!(close(g.height_m, h, 1e-6 * h.abs().max(1.0)));
        }
        assert!(itrf_to_geodetic(&Vector3::zeros()).is_err());
    }

    #[test]
    fn era_at_j2000_and_rate() {
        // 2000-01-01T12:00:00 UTC is JD(UTC) 2451545.0: ERA = 0.7790572732640 turns.
        let t = marsnet_dynamics::time::tdb_seconds_j2000(
            marsnet_dynamics::time::parse_utc("2000-01-01T12:00:00 UTC").expect("date"),
        );
        let era = earth_rotation_angle_rad(t).expect("finite");
        println!("ERA(J2000 UTC) = {:.9} deg", era.to_degrees());
        assert!(close(era / TAU, 0.779_057_273_264, 1e-9));
        let later = earth_rotation_angle_rad(t + 3600.0).expect("finite");
        let rate = (later - era).rem_euclid(TAU) / 3600.0;
        // Per TDB second: TDB − TT's annual term changes the rate by up to 3.3e-10.
        assert!(close(rate, 7.292_115_146_706_979e-5, 5e-14), "{rate}");
    }

    #[test]
    fn precession_moves_the_pole_at_the_known_rate() {
        // The mean pole of date against the polynomial part of the IAU 2006 X, Y series
        // (IERS 2010 eq. 5.16; the series' non-polynomial terms are the nutation, neglected).
        let t = 0.19;
        let pb = bias_precession_matrix(t * S_PER_CENTURY).expect("finite");
        let x = pb[(2, 0)] / ARCSEC_RAD;
        let y = pb[(2, 1)] / ARCSEC_RAD;
        let x_poly = poly(t, &[-0.016617, 2004.191898, -0.4297829, -0.19861834]);
        let y_poly = poly(t, &[-0.006951, -0.025896, -22.4072747, 0.00190059]);
        println!("X, Y at T = {t}: {x:.4}\", {y:.4}\" (polynomials {x_poly:.4}\", {y_poly:.4}\")");
        assert!(close(x, x_poly, 0.01), "{x} vs {x_poly}");
        assert!(close(y, y_poly, 0.01), "{y} vs {y_poly}");
        let m = itrf_to_icrf(2.6e8).expect("finite");
        assert!((m * m.transpose() - Matrix3::identity()).amax() < 1e-14);
        assert!((m.determinant() - 1.0).abs() < 1e-14);
        assert!(itrf_to_icrf(f64::NAN).is_err());
    }

    #[test]
    fn zenith_target_has_90_deg_elevation_and_its_sub_point_is_the_station() {
        let st = Geodetic {
            lat_rad: 38.4331_f64.to_radians(),
            lon_rad: (-79.8398_f64).to_radians(),
            height_m: 824.0,
        };
        let t = 5.965e8;
        let m = itrf_to_icrf(t).expect("finite");
        let (up, north, _) = local_une(st.lat_rad, st.lon_rad);
        let site = geodetic_to_itrf(st.lat_rad, st.lon_rad, st.height_m);
        let target = m * (site + 1.0e11 * up);
        let (_, el) = topocentric_az_el(&st, &target, t).expect("ok");
        assert!(close(el.to_degrees(), 90.0, 1e-6), "{}", el.to_degrees());
        let north_target = m * (site + 1.0e6 * north);
        let (az, el) = topocentric_az_el(&st, &north_target, t).expect("ok");
        assert!(close(az.min(TAU - az), 0.0, 1e-9) && close(el, 0.0, 1e-9));
        let sub = sub_point_of_position(&target, t).expect("ok");
        assert!(close(sub.lat_rad, st.lat_rad, 1e-12) && close(sub.lon_rad, st.lon_rad, 1e-12));
        let dir = sub_point_of_direction(&(m * up), t).expect("ok");
        assert!(close(dir.lat_rad, st.lat_rad, 1e-12) && close(dir.lon_rad, st.lon_rad, 1e-12));
        assert!(sub_point_of_direction(&Vector3::zeros(), t).is_err());
    }
}
