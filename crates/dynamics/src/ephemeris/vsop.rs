//! Embedded analytic ephemeris: VSOP87A rotated to ICRF.
//!
//! # Model
//!
//! * Positions: VSOP87A (Bretagnon & Francou 1988, A&A 202, 309), heliocentric rectangular
//!   coordinates on the dynamical ecliptic and equinox J2000, in AU, evaluated by the `vsop87`
//!   crate (3.0, full series) at the TDB Julian date JDE = 2451545.0 + t/86400.
//!   AU = 149 597 870.7 km ([`super::AU_M`]).
//! * Earth: `vsop87a::earth`, the planet's centre (VSOP87A builds it from the Earth–Moon
//!   barycentre and the lunar theory), *not* `earth_moon` (the EMB, up to 4 700 km away). The
//!   trajectory starts from the Earth and is perturbed by the Earth, so the planet is wanted;
//!   the Moon, if modelled, is a separate body.
//! * Mars and Jupiter: `vsop87a::mars`, `vsop87a::jupiter` (the planets; the offsets from
//!   their system barycentres are < 1 m for Mars and ≈ 0.1 km for Jupiter… negligible for
//!   point-mass third-body gravity).
//! * Frame: [`super::frames::ecliptic_to_icrf`], the VSOP87 → FK5 rotation published with the
//!   theory (FK5 J2000 taken as ICRF; the ≈ 20 mas frame bias is neglected).
//! * Velocities: the crate gives positions only (its series tables are private), so velocities
//!   are the central difference (r(t+h) − r(t−h)) / 2h with h = 2⁻⁷ day = 675 s. The
//!   truncation error h²/6 · |d³r/dt³| is ≈ 1e-4 m/s for the Earth (orbital jerk v ω² ≈
//!   1.2e-9 m/s³; the monthly wobble about the EMB adds ≈ 1e-11 m/s³) and less for Mars.
//!   Because h is a power of two of a day, t ± h are exact in the `f64` Julian date, so no
//!   time-rounding error enters the difference; round-off in the series sum (~1e-4 m) gives
//!   < 1e-7 m/s. The unit tests check the central difference against a five-point stencil.
//! * Epoch quantization: an `f64` Julian date resolves 2⁻³¹ day ≈ 40 µs. [`Vsop87Ephemeris`]
//!   corrects the position to the exact epoch with the velocity (r + v·δt) in
//!   [`Ephemeris::state_icrf`]; [`Ephemeris::position_icrf`] (one series evaluation) does
//!   not, and may be off by ≤ 20 µs · 30 km/s = 0.6 m.
//! * Span: VSOP87 claims 1″ over ±4000 years about J2000 for the Earth and Mars and ±2000
//!   years for Jupiter; epochs outside give [`EphemerisError::OutOfRange`].
//!
//! # Accuracy and cost
//!
//! Against DE421 over 2000–2030 (44 epochs, `tests/de421_ephemeris.rs`), measured worst
//! differences: Earth 19.1 km and 5.8 mm/s, Mars 43.2 km and 4.8 mm/s (with the plain IAU 2006
//! obliquity rotation instead: 60 km and 108 km).
//!
//! Cost (release build, this 2-core machine): `state_icrf` ≈ 240 µs for the Earth, ≈ 510 µs
//! for Mars, ≈ 310 µs for Jupiter (three series evaluations each); `position_icrf` ≈ 80 /
//! 180 / 100 µs (one evaluation). A few thousand calls per trajectory are ≈ 1 s, so a
//! propagator that calls the ephemeris at every right-hand-side evaluation should use
//! [`super::TabulatedEphemeris`] built from this one (≈ 5 m, 0.4 mm/s interpolation error at
//! 0.5-day nodes; well under 1 µs per call).

use nalgebra::{Vector3, Vector6};
use vsop87::vsop87a;

use super::frames::ecliptic_to_icrf;
use super::{AU_M, Body, Ephemeris, EphemerisError, within_span};
use crate::time::{J2000_JD, SECONDS_PER_DAY};

/// Central-difference half step for velocities, days (2⁻⁷ day = 675 s, exact in binary).
pub const VELOCITY_HALF_STEP_DAYS: f64 = 1.0 / 128.0;

/// Seconds in a Julian year.
const SECONDS_PER_JULIAN_YEAR: f64 = 365.25 * SECONDS_PER_DAY;

/// The embedded VSOP87A ephemeris (no data files). Stateless and cheap to copy.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Vsop87Ephemeris;

impl Vsop87Ephemeris {
    /// The ephemeris.
    #[must_use]
    pub fn new() -> Self {
        Self
    }

    /// Valid span of the theory for `body`, TDB seconds past J2000 (±4000 Julian years for the
    /// Earth and Mars, ±2000 for Jupiter, unbounded for the Sun).
    #[must_use]
    pub fn span_s(body: Body) -> (f64, f64) {
        let years = match body {
            Body::Sun => return (f64::NEG_INFINITY, f64::INFINITY),
            Body::Earth | Body::Mars => 4000.0,
            Body::Jupiter => 2000.0,
        };
        let s = years * SECONDS_PER_JULIAN_YEAR;
        (-s, s)
    }

    /// Heliocentric state on the VSOP87 ecliptic and equinox J2000: position m, velocity m/s.
    ///
    /// # Errors
    /// As [`Ephemeris::state_icrf`].
    pub fn state_ecliptic(&self, body: Body, tdb_s: f64) -> Result<Vector6<f64>, EphemerisError> {
        check(body, tdb_s)?;
        if body == Body::Sun {
            return Ok(Vector6::zeros());
        }
        let jd0 = J2000_JD + tdb_s / SECONDS_PER_DAY;
        let h = VELOCITY_HALF_STEP_DAYS;
        let r0 = ecliptic_au(body, jd0);
        let rp = ecliptic_au(body, jd0 + h);
        let rm = ecliptic_au(body, jd0 - h);
        let v = (rp - rm) * (AU_M / (2.0 * h * SECONDS_PER_DAY));
        // Exact epoch: jd0 is `tdb_s` rounded to the Julian-date grid (≤ 20 µs off).
        let dt = tdb_s - (jd0 - J2000_JD) * SECONDS_PER_DAY;
        let r = r0 * AU_M + v * dt;
        Ok(Vector6::new(r.x, r.y, r.z, v.x, v.y, v.z))
    }

    /// Heliocentric position on the VSOP87 ecliptic J2000, m (one series evaluation).
    ///
    /// # Errors
    /// As [`Ephemeris::state_icrf`].
    pub fn position_ecliptic(
        &self,
        body: Body,
        tdb_s: f64,
    ) -> Result<Vector3<f64>, EphemerisError> {
        check(body, tdb_s)?;
        if body == Body::Sun {
            return Ok(Vector3::zeros());
        }
        Ok(ecliptic_au(body, J2000_JD + tdb_s / SECONDS_PER_DAY) * AU_M)
    }
}

impl Ephemeris for Vsop87Ephemeris {
    fn state_icrf(&self, body: Body, tdb_s: f64) -> Result<Vector6<f64>, EphemerisError> {
        let s = self.state_ecliptic(body, tdb_s)?;
        let r = ecliptic_to_icrf(&Vector3::new(s[0], s[1], s[2]));
        let v = ecliptic_to_icrf(&Vector3::new(s[3], s[4], s[5]));
        Ok(Vector6::new(r.x, r.y, r.z, v.x, v.y, v.z))
    }

    fn position_icrf(&self, body: Body, tdb_s: f64) -> Result<Vector3<f64>, EphemerisError> {
        Ok(ecliptic_to_icrf(&self.position_ecliptic(body, tdb_s)?))
    }
}

/// Rejects non-finite epochs and epochs outside the theory's span.
fn check(body: Body, tdb_s: f64) -> Result<(), EphemerisError> {
    if !tdb_s.is_finite() {
        return Err(EphemerisError::NonFiniteEpoch { tdb_s });
    }
    within_span(body, tdb_s, Vsop87Ephemeris::span_s(body))
}

/// VSOP87A heliocentric ecliptic-J2000 position, AU, at TDB Julian date `jde`.
fn ecliptic_au(body: Body, jde: f64) -> Vector3<f64> {
    let c = match body {
        Body::Sun => return Vector3::zeros(),
        Body::Earth => vsop87a::earth(jde),
        Body::Mars => vsop87a::mars(jde),
        Body::Jupiter => vsop87a::jupiter(jde),
    };
    Vector3::new(c.x, c.y, c.z)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    /// Five-point-stencil velocity (error ∝ h⁴), m/s, with h = 2⁻² day.
    fn velocity_5pt(body: Body, tdb_s: f64) -> Vector3<f64> {
        let jd = J2000_JD + tdb_s / SECONDS_PER_DAY;
        let h = 0.25;
        let r = |k: f64| ecliptic_au(body, jd + k * h);
        (r(-2.0) - r(-1.0) * 8.0 + r(1.0) * 8.0 - r(2.0)) * (AU_M / (12.0 * h * SECONDS_PER_DAY))
    }

    #[test]
    fn central_difference_matches_five_point_stencil() {
        let eph = Vsop87Ephemeris::new();
        let mut worst: f64 = 0.0;
        for body in [Body::Earth, Body::Mars, Body::Jupiter] {
            for k in 0..12 {
                let t = -1.0e8 + 9.0e7 * f64::from(k);
                let s = eph.state_ecliptic(body, t).unwrap();
                let d = (Vector3::new(s[3], s[4], s[5]) - velocity_5pt(body, t)).norm();
                worst = worst.max(d);
            }
        }
        println!("worst |v_central − v_5pt| = {worst:.3e} m/s");
        assert!(worst < 5e-4, "worst {worst:e} m/s");
    }

    #[test]
    fn earth_is_the_planet_not_the_emb() {
        // The Earth–EMB distance is ≈ 4 670 km (Moon distance / (1 + 81.3)).
        let t = 1.0e8;
        let jd = J2000_JD + t / SECONDS_PER_DAY;
        let emb = vsop87a::earth_moon(jd);
        let d = (Vector3::new(emb.x, emb.y, emb.z) - ecliptic_au(Body::Earth, jd)).norm() * AU_M;
        assert!((4.2e6..5.0e6).contains(&d), "Earth–EMB {d} m");
    }

    #[test]
    fn span_is_enforced() {
        let eph = Vsop87Ephemeris::new();
        let (_, max) = Vsop87Ephemeris::span_s(Body::Jupiter);
        assert!(eph.state_icrf(Body::Jupiter, max * 1.01).is_err());
        assert!(eph.state_icrf(Body::Mars, max * 1.01).is_ok());
        assert!(matches!(
            eph.position_icrf(Body::Earth, -1e12),
            Err(EphemerisError::OutOfRange {
                body: Body::Earth,
                ..
            })
        ));
    }

    #[test]
    fn state_and_position_agree_and_orbit_speeds_are_sane() {
        let eph = Vsop87Ephemeris::new();
        for (body, v_lo, v_hi) in [
            (Body::Earth, 29.2e3, 30.4e3),
            (Body::Mars, 21.9e3, 26.6e3),
            (Body::Jupiter, 12.4e3, 13.8e3),
        ] {
            let t = 2.5e8;
            let s = eph.state_icrf(body, t).unwrap();
            let r = eph.position_icrf(body, t).unwrap();
            assert!((Vector3::new(s[0], s[1], s[2]) - r).norm() < 1.0);
            let v = Vector3::new(s[3], s[4], s[5]).norm();
            assert!((v_lo..v_hi).contains(&v), "{body} speed {v}");
        }
    }
}
