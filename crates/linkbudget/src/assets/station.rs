//! Earth stations, the Earth end of a direct-to-Earth (DTE) link, and the DTE geometry seen
//! from both ends: Mars's elevation at a radio telescope, the sub-Mars point on the Earth and
//! the Earth's elevation at a Mars surface site.
//!
//! # Model
//!
//! * **Stations** ([`EarthStation`]) are WGS84 geodetic latitude, east longitude and height
//!   above the ellipsoid; their geocentric ICRF position comes from [`crate::earth`] (IAU 2006
//!   precession + Earth Rotation Angle, nutation, polar motion and UT1 − UTC neglected:
//!   ≲ 0.008° together).
//! * **Light time.** A signal received at `t` left the emitter at `t − τ`, with τ solved by
//!   fixed-point iteration of |r_rx(t) − r_tx(t − τ)| = c τ on heliocentric ICRF positions
//!   from the [`Ephemeris`] ([`solve_light_time`]), to 1 µs (it converges by a factor
//!   v/c ≈ 1e-4 per step: three or four steps). Heliocentric rather than barycentric
//!   coordinates: the Sun moves ≈ 5 km about the barycentre during τ ≈ 500 s, 3e-8 rad at
//!   Earth–Mars distance, but 23 µs of light time against skyfield's barycentric solution
//!   (`tests/dte_de421.rs`). No Shapiro delay (≤ 0.25 ms near conjunction).
//! * **Mars at a station** ([`EarthStation::mars_look`]): the direction from the station at
//!   reception time `t` to Mars's centre at `t − τ` (the astrometric direction), in the
//!   station's geodetic horizon frame. No aberration (annual ≤ 20.5″ ≈ 0.006°), no
//!   gravitational deflection, no refraction (which lifts a source by ≈ 0.5° at the horizon and
//!   < 0.03° above 30°: apply it in the link budget if wanted).
//! * **Sub-Mars point** ([`sub_mars_point`]): the geocentric astrometric Mars (geocentre at
//!   `t`, Mars at `t − τ`), and the geodetic point of the WGS84 ellipsoid whose normal passes
//!   through it ([`crate::earth::sub_point_of_position`]): where Mars is at the geodetic zenith.
//! * **The Earth from a Mars site** ([`MarsSite::earth_look`]): the site is at planetocentric
//!   latitude and east longitude on the IAU 2015 Mars ellipsoid (equatorial radius
//!   3396.19 km, polar 3376.20 km; NAIF pck00011 `BODY499_RADII`), in the IAU 2015 body-fixed
//!   frame of [`marsnet_dynamics::mars_orientation`] at `t`; the Earth's centre is taken at
//!   `t − τ` (the Earth as *seen* from the site at `t`, the receive convention; a lander that
//!   *transmits* at `t` should point at the Earth at `t + τ`, a direction 2 v⊥ τ / ρ away:
//!   ≤ 2 · 30 km/s / c ≈ 0.011° in general, 0.0005° around InSight's EDL, when the Earth's
//!   velocity was nearly along the line of sight; unit test below). The elevation is above the horizon normal to the ellipsoid (planetographic
//!   vertical, [`MarsLook::elevation_deg`]), also given above the horizon normal to the radius
//!   vector (planetocentric vertical, [`MarsLook::elevation_radial_deg`]); at InSight's 4.5°
//!   latitude the two verticals are 0.054° apart. The site height (InSight: −2.6 km below the
//!   areoid) moves these directions by < 1e-5° and is ignored.
//!
//! Validation: `tests/dte_de421.rs` against skyfield + JPL DE421 (`scripts/dte/`), 66 epochs
//! in 2018: Mars's elevation/azimuth at Green Bank and Effelsberg and the sub-Mars point within
//! 0.0014° (the neglected nutation and UT1 − UTC), the Earth's elevation/azimuth at InSight
//! within 5e-6°, light times within 24 µs; with VSOP87 or the DE421 SPK alike.
//!
//! Epochs are TDB seconds past J2000; positions m, times s; angles in degrees at this
//! boundary (names say so).

use marsnet_dynamics::ephemeris::{Body, Ephemeris, EphemerisError};
use marsnet_dynamics::mars_orientation::icrf_to_body_fixed;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use thiserror::Error;

pub use crate::budget::SPEED_OF_LIGHT_M_S;
use crate::earth::{self, EarthError, Geodetic};
pub use crate::visibility::{MARS_EQUATORIAL_RADIUS_M, MARS_POLAR_RADIUS_M};

/// Convergence tolerance of the light-time iteration, s.
pub const LIGHT_TIME_TOL_S: f64 = 1e-6;

/// Most light-time iterations before giving up.
const LIGHT_TIME_MAX_ITER: usize = 20;

/// Errors from the DTE geometry.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum StationError {
    /// The ephemeris could not give a state.
    #[error(transparent)]
    Ephemeris(#[from] EphemerisError),
    /// Earth orientation failed (non-finite epoch, degenerate vector).
    #[error(transparent)]
    Earth(#[from] EarthError),
    /// The light-time iteration did not converge.
    #[error("light time at {tdb_s} s TDB did not converge (last change {last_change_s} s)")]
    LightTimeNotConverged {
        /// The reception epoch, TDB seconds past J2000.
        tdb_s: f64,
        /// The last correction of τ, s.
        last_change_s: f64,
    },
}

/// Where one end of a link sees the other.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LookAngles {
    /// Azimuth from north through east, degrees in [0, 360).
    pub azimuth_deg: f64,
    /// Elevation above the geodetic horizon, degrees.
    pub elevation_deg: f64,
    /// Distance from the receiver at `t` to the emitter at `t − τ`, m (= c τ).
    pub range_m: f64,
    /// One-way light time τ, s.
    pub light_time_s: f64,
}

/// A point on the Earth below a target.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SubPoint {
    /// Geodetic latitude, degrees.
    pub lat_deg: f64,
    /// East longitude, degrees in (−180, 180].
    pub lon_deg: f64,
    /// One-way light time from the target to the geocentre, s.
    pub light_time_s: f64,
}

/// Light time τ (s) and the emitter's heliocentric ICRF position at `t_receive_tdb_s − τ`, for a
/// signal from `emitter` received at heliocentric ICRF position `receiver_helio_icrf_m` (m) at
/// `t_receive_tdb_s`.
///
/// # Errors
/// [`StationError::Ephemeris`] from the ephemeris, [`StationError::LightTimeNotConverged`]
/// if 20 iterations do not reach [`LIGHT_TIME_TOL_S`].
pub fn solve_light_time(
    eph: &dyn Ephemeris,
    emitter: Body,
    receiver_helio_icrf_m: &Vector3<f64>,
    t_receive_tdb_s: f64,
) -> Result<(f64, Vector3<f64>), StationError> {
    let mut tau = 0.0;
    let mut last_change = f64::INFINITY;
    for _ in 0..LIGHT_TIME_MAX_ITER {
        let r_tx = eph.position_icrf(emitter, t_receive_tdb_s - tau)?;
        let next = (receiver_helio_icrf_m - r_tx).norm() / SPEED_OF_LIGHT_M_S;
        last_change = next - tau;
        tau = next;
        if last_change.abs() < LIGHT_TIME_TOL_S {
            let r_tx = eph.position_icrf(emitter, t_receive_tdb_s - tau)?;
            return Ok((tau, r_tx));
        }
    }
    Err(StationError::LightTimeNotConverged {
        tdb_s: t_receive_tdb_s,
        last_change_s: last_change,
    })
}

/// A ground station on the Earth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EarthStation {
    /// Name, e.g. `"Green Bank"`.
    pub name: String,
    /// WGS84 geodetic latitude, degrees north.
    pub lat_deg: f64,
    /// East longitude, degrees.
    pub lon_deg: f64,
    /// Height above the WGS84 ellipsoid, m.
    pub height_m: f64,
}

impl EarthStation {
    /// A station at WGS84 geodetic latitude/east longitude (degrees) and ellipsoidal height (m).
    #[must_use]
    pub fn new(name: &str, lat_deg: f64, lon_deg: f64, height_m: f64) -> Self {
        Self {
            name: name.to_owned(),
            lat_deg,
            lon_deg,
            height_m,
        }
    }

    /// The Robert C. Byrd Green Bank Telescope (100 m), West Virginia: 38.4331° N, 79.8398° W,
    /// 824 m (Wallace et al.).
    #[must_use]
    pub fn green_bank() -> Self {
        Self::new("Green Bank", 38.4331, -79.8398, 824.0)
    }

    /// The Effelsberg 100 m radio telescope, Germany: 50.5248° N, 6.8836° E, 417 m
    /// (Wallace et al.).
    #[must_use]
    pub fn effelsberg() -> Self {
        Self::new("Effelsberg", 50.5248, 6.8836, 417.0)
    }

    /// The station's geodetic coordinates in radians and metres.
    #[must_use]
    pub fn geodetic(&self) -> Geodetic {
        Geodetic {
            lat_rad: self.lat_deg.to_radians(),
            lon_rad: self.lon_deg.to_radians(),
            height_m: self.height_m,
        }
    }

    /// Heliocentric ICRF position (m) of the station at `tdb_s`.
    ///
    /// # Errors
    /// As [`StationError`].
    pub fn position_helio_icrf_m(
        &self,
        eph: &dyn Ephemeris,
        tdb_s: f64,
    ) -> Result<Vector3<f64>, StationError> {
        let geo = earth::station_icrf(&self.geodetic(), tdb_s)?;
        Ok(eph.position_icrf(Body::Earth, tdb_s)? + geo)
    }

    /// Mars's centre seen from the station at reception time `t_receive_tdb_s`: azimuth and
    /// elevation of Mars at `t − τ` (light time solved, geometric, no aberration or
    /// refraction; see the module docs).
    ///
    /// # Errors
    /// As [`StationError`].
    pub fn mars_look(
        &self,
        eph: &dyn Ephemeris,
        t_receive_tdb_s: f64,
    ) -> Result<LookAngles, StationError> {
        let earth_helio = eph.position_icrf(Body::Earth, t_receive_tdb_s)?;
        let g = self.geodetic();
        let rx = earth_helio + earth::station_icrf(&g, t_receive_tdb_s)?;
        let (tau, mars) = solve_light_time(eph, Body::Mars, &rx, t_receive_tdb_s)?;
        let (az, el) = earth::topocentric_az_el(&g, &(mars - earth_helio), t_receive_tdb_s)?;
        Ok(LookAngles {
            azimuth_deg: az.to_degrees(),
            elevation_deg: el.to_degrees(),
            range_m: (rx - mars).norm(),
            light_time_s: tau,
        })
    }

    /// One-way light time (s) from Mars's centre to the station, for reception at
    /// `t_receive_tdb_s`.
    ///
    /// # Errors
    /// As [`StationError`].
    pub fn light_time_s(
        &self,
        eph: &dyn Ephemeris,
        t_receive_tdb_s: f64,
    ) -> Result<f64, StationError> {
        let rx = self.position_helio_icrf_m(eph, t_receive_tdb_s)?;
        Ok(solve_light_time(eph, Body::Mars, &rx, t_receive_tdb_s)?.0)
    }
}

/// The sub-Mars point at `t_tdb_s`: the geodetic point where Mars (astrometric: Mars at
/// `t − τ`, geocentre at `t`) is at the geodetic zenith, with the geocentric light time.
///
/// # Errors
/// As [`StationError`].
pub fn sub_mars_point(eph: &dyn Ephemeris, t_tdb_s: f64) -> Result<SubPoint, StationError> {
    let earth_helio = eph.position_icrf(Body::Earth, t_tdb_s)?;
    let (tau, mars) = solve_light_time(eph, Body::Mars, &earth_helio, t_tdb_s)?;
    let g = earth::sub_point_of_position(&(mars - earth_helio), t_tdb_s)?;
    Ok(SubPoint {
        lat_deg: g.lat_deg(),
        lon_deg: g.lon_deg(),
        light_time_s: tau,
    })
}

/// The Earth seen from a Mars surface site.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MarsLook {
    /// Azimuth from north (towards the Mars north pole) through east, degrees in [0, 360), in
    /// the ellipsoid-normal horizon.
    pub azimuth_deg: f64,
    /// Elevation above the horizon normal to the ellipsoid (planetographic vertical), degrees.
    pub elevation_deg: f64,
    /// Elevation above the horizon normal to the radius vector (planetocentric vertical),
    /// degrees.
    pub elevation_radial_deg: f64,
    /// Distance from the site at `t` to the Earth's centre at `t − τ`, m.
    pub range_m: f64,
    /// One-way light time τ, s.
    pub light_time_s: f64,
}

/// A site on the Mars surface (the lander end of a DTE link), on the IAU 2015 ellipsoid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MarsSite {
    /// Name, e.g. `"InSight"`.
    pub name: String,
    /// Planetocentric latitude, degrees north.
    pub lat_deg: f64,
    /// East longitude, degrees.
    pub lon_deg: f64,
}

impl MarsSite {
    /// A site at planetocentric latitude / east longitude (degrees) on the IAU 2015 ellipsoid.
    #[must_use]
    pub fn new(name: &str, lat_deg: f64, lon_deg: f64) -> Self {
        Self {
            name: name.to_owned(),
            lat_deg,
            lon_deg,
        }
    }

    /// The InSight landing site, Elysium Planitia: 4.502° N, 135.623° E planetocentric
    /// (Wallace et al.).
    #[must_use]
    pub fn insight() -> Self {
        Self::new("InSight", 4.502, 135.623)
    }

    /// Unit radius vector (planetocentric vertical) in the Mars body-fixed frame.
    #[must_use]
    pub fn radial_unit_body_fixed(&self) -> Vector3<f64> {
        let (sp, cp) = self.lat_deg.to_radians().sin_cos();
        let (sl, cl) = self.lon_deg.to_radians().sin_cos();
        Vector3::new(cp * cl, cp * sl, sp)
    }

    /// Position on the ellipsoid in the Mars body-fixed frame, m.
    #[must_use]
    pub fn position_body_fixed_m(&self) -> Vector3<f64> {
        let u = self.radial_unit_body_fixed();
        let (a, b) = (MARS_EQUATORIAL_RADIUS_M, MARS_POLAR_RADIUS_M);
        let horiz2 = u.x * u.x + u.y * u.y;
        let r = 1.0 / (horiz2 / (a * a) + u.z * u.z / (b * b)).sqrt();
        r * u
    }

    /// Unit ellipsoid normal (planetographic vertical) at the site, Mars body-fixed frame.
    #[must_use]
    pub fn normal_unit_body_fixed(&self) -> Vector3<f64> {
        let p = self.position_body_fixed_m();
        let (a, b) = (MARS_EQUATORIAL_RADIUS_M, MARS_POLAR_RADIUS_M);
        Vector3::new(p.x / (a * a), p.y / (a * a), p.z / (b * b)).normalize()
    }

    /// The Earth's centre seen from the site at `t_tdb_s` (the Earth at `t − τ`; see the module
    /// docs for the conventions).
    ///
    /// # Errors
    /// As [`StationError`] (a non-finite epoch is [`EarthError::NonFiniteEpoch`]).
    pub fn earth_look(&self, eph: &dyn Ephemeris, t_tdb_s: f64) -> Result<MarsLook, StationError> {
        if !t_tdb_s.is_finite() {
            return Err(EarthError::NonFiniteEpoch { tdb_s: t_tdb_s }.into());
        }
        let m = icrf_to_body_fixed(t_tdb_s);
        let rx =
            eph.position_icrf(Body::Mars, t_tdb_s)? + m.transpose() * self.position_body_fixed_m();
        let (tau, earth) = solve_light_time(eph, Body::Earth, &rx, t_tdb_s)?;
        let rel = earth - rx;
        let range_m = rel.norm();
        let u = m * (rel / range_m);
        let normal = self.normal_unit_body_fixed();
        let east = Vector3::z().cross(&normal).normalize();
        let north = normal.cross(&east);
        let el = u.dot(&normal).clamp(-1.0, 1.0).asin();
        let el_radial = u
            .dot(&self.radial_unit_body_fixed())
            .clamp(-1.0, 1.0)
            .asin();
        let az = u
            .dot(&east)
            .atan2(u.dot(&north))
            .rem_euclid(std::f64::consts::TAU);
        Ok(MarsLook {
            azimuth_deg: az.to_degrees(),
            elevation_deg: el.to_degrees(),
            elevation_radial_deg: el_radial.to_degrees(),
            range_m,
            light_time_s: tau,
        })
    }

    /// The Earth's elevation (degrees, above the ellipsoid-normal horizon) at the site at
    /// `t_tdb_s` (see [`MarsSite::earth_look`]).
    ///
    /// # Errors
    /// As [`StationError`].
    pub fn earth_elevation_deg(
        &self,
        eph: &dyn Ephemeris,
        t_tdb_s: f64,
    ) -> Result<f64, StationError> {
        Ok(self.earth_look(eph, t_tdb_s)?.elevation_deg)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use marsnet_dynamics::ephemeris::Vsop87Ephemeris;
    use marsnet_dynamics::time::{parse_utc, tdb_seconds_j2000};

    fn edl() -> f64 {
        tdb_seconds_j2000(parse_utc("2018-11-26T19:45:00 UTC").expect("date"))
    }

    #[test]
    fn light_time_is_about_487_s_at_insight_edl_and_self_consistent() {
        let eph = Vsop87Ephemeris::new();
        let t = edl();
        let gb = EarthStation::green_bank();
        let look = gb.mars_look(&eph, t).expect("geometry");
        println!("{look:?}");
        assert!(
            (look.light_time_s - 487.4).abs() < 0.5,
            "{}",
            look.light_time_s
        );
        assert!(
            (look.range_m / SPEED_OF_LIGHT_M_S - look.light_time_s).abs() < 2.0 * LIGHT_TIME_TOL_S
        );
        assert_eq!(gb.light_time_s(&eph, t).expect("ok"), look.light_time_s);
        let site = MarsSite::insight().earth_look(&eph, t).expect("ok");
        println!("{site:?}");
        assert!((site.light_time_s - 487.3).abs() < 0.5);
    }

    #[test]
    fn receive_and_transmit_directions_from_insight_differ_by_under_0_015_deg() {
        // The Earth at t − τ (seen at t) against the Earth at t + τ (aimed at by a transmitter
        // at t), from the site at t, every hour over a day around EDL.
        let eph = Vsop87Ephemeris::new();
        let site = MarsSite::insight();
        let mut worst = 0.0_f64;
        for k in -12..=12 {
            let t = edl() + 3600.0 * f64::from(k);
            let m = icrf_to_body_fixed(t);
            let rx = eph.position_icrf(Body::Mars, t).expect("ok")
                + m.transpose() * site.position_body_fixed_m();
            let (tau, seen) = solve_light_time(&eph, Body::Earth, &rx, t).expect("ok");
            let aimed = eph.position_icrf(Body::Earth, t + tau).expect("ok");
            let angle = (seen - rx).angle(&(aimed - rx)).to_degrees();
            worst = worst.max(angle);
        }
        println!("receive vs transmit Earth direction from InSight: worst {worst:.5} deg");
        assert!(worst < 0.015);
    }

    #[test]
    fn mars_site_geometry() {
        let s = MarsSite::insight();
        let p = s.position_body_fixed_m();
        assert!(p.norm() > MARS_POLAR_RADIUS_M && p.norm() < MARS_EQUATORIAL_RADIUS_M);
        // On the ellipsoid.
        let (a, b) = (MARS_EQUATORIAL_RADIUS_M, MARS_POLAR_RADIUS_M);
        let f = (p.x * p.x + p.y * p.y) / (a * a) + p.z * p.z / (b * b);
        assert!((f - 1.0).abs() < 1e-14);
        // Planetographic latitude: tan φg = (a/b)² tan φc.
        let n = s.normal_unit_body_fixed();
        let lat_g = n.z.asin().to_degrees();
        let expect = ((a / b).powi(2) * s.lat_deg.to_radians().tan())
            .atan()
            .to_degrees();
        println!(
            "planetographic latitude {lat_g:.6} deg (planetocentric {})",
            s.lat_deg
        );
        assert!((lat_g - expect).abs() < 1e-10);
    }

    #[test]
    fn non_finite_epoch_is_an_error() {
        let eph = Vsop87Ephemeris::new();
        assert!(
            EarthStation::effelsberg()
                .mars_look(&eph, f64::NAN)
                .is_err()
        );
        assert!(MarsSite::insight().earth_look(&eph, f64::NAN).is_err());
        assert!(sub_mars_point(&eph, f64::INFINITY).is_err());
    }
}
