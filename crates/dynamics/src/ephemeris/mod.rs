//! Planetary ephemerides: heliocentric states of the Sun, Earth, Mars and Jupiter in
//! ICRF/EME2000.
//!
//! * [`Ephemeris`] — the trait the dynamics use: [`Ephemeris::state_icrf`] returns the
//!   heliocentric position (m) and velocity (m/s) of a [`Body`] at a TDB epoch given as seconds
//!   past J2000 (see [`crate::time`]). Heliocentric: the Sun's own state is zero.
//! * [`Vsop87Ephemeris`] — the embedded analytic ephemeris (VSOP87A, no files needed), see
//!   [`vsop`] for the model, its accuracy against DE421 and its cost.
//! * [`SpkEphemeris`] — JPL DE planetary kernels (NAIF SPK `.bsp`, e.g. `de421.bsp`) read and
//!   evaluated by `anise`: Earth 399, Mars 499 (or barycentre 4), Jupiter barycentre 5 relative
//!   to the Sun, see [`spk`] for the model and the NAIF ids.
//! * [`TabulatedEphemeris`] — any ephemeris sampled on a grid and Hermite-interpolated, for
//!   propagators that call it thousands of times (see [`table`]).
//! * [`frames`] — the ecliptic J2000 ↔ ICRF rotation.
//!
//! Validation against JPL DE421: `tests/de421_ephemeris.rs` (VSOP87) and `tests/spk_de421.rs`
//! ([`SpkEphemeris`] on `de421.bsp`), with reference states written by
//! `scripts/de421/make_reference.py`.

pub mod frames;
pub mod spk;
pub mod table;
pub mod vsop;

use nalgebra::{Vector3, Vector6};
use thiserror::Error;

pub use spk::{SpkEphemeris, SpkProblem};
pub use table::TabulatedEphemeris;
pub use vsop::Vsop87Ephemeris;

/// Astronomical unit, m (IAU 2012 Resolution B2: 149 597 870.7 km exactly).
pub const AU_M: f64 = 149_597_870_700.0;

/// Bodies an [`Ephemeris`] knows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Body {
    /// The Sun: the origin (heliocentric states), always zero.
    Sun,
    /// The Earth itself (the planet's centre), not the Earth–Moon barycentre.
    Earth,
    /// Mars (VSOP87's Mars: the planet; its offset from the Mars system barycentre is < 1 m).
    Mars,
    /// Jupiter (VSOP87's Jupiter: the planet; ≈ system barycentre for point-mass gravity).
    Jupiter,
}

impl Body {
    /// All bodies, in declaration order.
    pub const ALL: [Body; 4] = [Body::Sun, Body::Earth, Body::Mars, Body::Jupiter];

    /// Lower-case name (`"sun"`, `"earth"`, `"mars"`, `"jupiter"`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Body::Sun => "sun",
            Body::Earth => "earth",
            Body::Mars => "mars",
            Body::Jupiter => "jupiter",
        }
    }
}

impl std::fmt::Display for Body {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Errors from an ephemeris query.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum EphemerisError {
    /// The epoch is not a finite number.
    #[error("epoch {tdb_s} s TDB past J2000 is not finite")]
    NonFiniteEpoch {
        /// The epoch given, TDB seconds past J2000.
        tdb_s: f64,
    },
    /// The epoch lies outside the span where the ephemeris is valid.
    #[error(
        "{body} at {tdb_s} s TDB past J2000 is outside the ephemeris span [{min_s}, {max_s}] s"
    )]
    OutOfRange {
        /// The body asked for.
        body: Body,
        /// The epoch given, TDB seconds past J2000.
        tdb_s: f64,
        /// Start of the valid span, TDB seconds past J2000.
        min_s: f64,
        /// End of the valid span, TDB seconds past J2000.
        max_s: f64,
    },
    /// A tabulated ephemeris was asked for with a bad grid.
    #[error(
        "bad ephemeris table: span [{t0_s}, {t1_s}] s, step {step_s} s (times must be finite, \
         the step > 0 and the end not before the start)"
    )]
    InvalidTable {
        /// First epoch asked for, TDB seconds past J2000.
        t0_s: f64,
        /// Last epoch asked for, TDB seconds past J2000.
        t1_s: f64,
        /// Node spacing asked for, s.
        step_s: f64,
    },
    /// The ephemeris has no data for this body.
    #[error("{body} is not in this ephemeris")]
    BodyNotAvailable {
        /// The body asked for.
        body: Body,
    },
    /// An SPK kernel could not be loaded or evaluated (see [`SpkEphemeris`]).
    #[error("SPK ephemeris: {}: {problem}", path.display())]
    Spk {
        /// The kernel.
        path: std::path::PathBuf,
        /// What went wrong.
        problem: SpkProblem,
    },
}

/// The start of every heliocentric [`Ephemeris::state_icrf`]: [`EphemerisError::NonFiniteEpoch`]
/// for a NaN or infinite epoch, `Some(zeros)` for [`Body::Sun`] (the origin), else `None` (the
/// implementation evaluates the body).
pub(crate) fn sun_or_bad_epoch(
    body: Body,
    tdb_s: f64,
) -> Result<Option<Vector6<f64>>, EphemerisError> {
    if !tdb_s.is_finite() {
        return Err(EphemerisError::NonFiniteEpoch { tdb_s });
    }
    Ok((body == Body::Sun).then(Vector6::zeros))
}

/// [`EphemerisError::OutOfRange`] unless `min_s ≤ tdb_s ≤ max_s` (TDB seconds past J2000).
pub(crate) fn within_span(
    body: Body,
    tdb_s: f64,
    (min_s, max_s): (f64, f64),
) -> Result<(), EphemerisError> {
    if tdb_s < min_s || tdb_s > max_s {
        return Err(EphemerisError::OutOfRange {
            body,
            tdb_s,
            min_s,
            max_s,
        });
    }
    Ok(())
}

/// A source of heliocentric planetary states in ICRF/EME2000.
pub trait Ephemeris: Send + Sync {
    /// Heliocentric state of `body` at `tdb_s` TDB seconds past J2000: position (m) in the
    /// first three components, velocity (m/s) in the last three, ICRF/EME2000 axes.
    /// [`Body::Sun`] gives zeros.
    ///
    /// # Errors
    /// [`EphemerisError`] when the epoch is not finite, outside the ephemeris span, or the body
    /// is unknown to the implementation.
    fn state_icrf(&self, body: Body, tdb_s: f64) -> Result<Vector6<f64>, EphemerisError>;

    /// Heliocentric position (m, ICRF) of `body` at `tdb_s`. The default takes the first three
    /// components of [`Ephemeris::state_icrf`]; implementations may do it more cheaply.
    ///
    /// # Errors
    /// As [`Ephemeris::state_icrf`].
    fn position_icrf(&self, body: Body, tdb_s: f64) -> Result<Vector3<f64>, EphemerisError> {
        self.state_icrf(body, tdb_s)
            .map(|s| Vector3::new(s[0], s[1], s[2]))
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn sun_is_zero() {
        let eph = Vsop87Ephemeris::new();
        for t in [-3.0e8, 0.0, 2.6e8] {
            assert_eq!(eph.state_icrf(Body::Sun, t).unwrap(), Vector6::zeros());
            assert_eq!(eph.position_icrf(Body::Sun, t).unwrap(), Vector3::zeros());
        }
    }

    #[test]
    fn names_and_trait_object() {
        assert_eq!(Body::Earth.to_string(), "earth");
        assert_eq!(Body::ALL.len(), 4);
        let eph: Box<dyn Ephemeris> = Box::new(Vsop87Ephemeris::new());
        let r = eph.position_icrf(Body::Mars, 0.0).unwrap();
        assert!((r.norm() / AU_M - 1.39).abs() < 0.02, "{}", r.norm() / AU_M);
    }

    #[test]
    fn non_finite_epoch_is_an_error() {
        let eph = Vsop87Ephemeris::new();
        assert!(matches!(
            eph.state_icrf(Body::Earth, f64::NAN),
            Err(EphemerisError::NonFiniteEpoch { .. })
        ));
        assert!(matches!(
            eph.state_icrf(Body::Sun, f64::INFINITY),
            Err(EphemerisError::NonFiniteEpoch { .. })
        ));
    }
}
