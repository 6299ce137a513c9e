//! marsnet dynamics: the building block under every analysis.
//!
//! * [`body`] — the planet as data (μ, R, J2, rotation), Albert & Schaub's Mars by default.
//! * [`mars`] — every Mars constant, in named sets with their sources (the one mission model).
//! * [`entry`] — the entry interface state as scenarios give it (degrees, units in names).
//! * [`frames`] — inertial ↔ planet-fixed ↔ planet-relative (lat, lon, alt, V, γ, ψ); RTN.
//! * [`sphere`] — great-circle distance, azimuth and destination point.
//! * [`gravity`], [`vehicle`], [`eom`] — J2 gravity, drag and lift, Cartesian and spherical
//!   equations of motion.
//! * [`loads`] — entry loads of a flight: peak deceleration, dynamic pressure, Sutton–Graves
//!   heat rate and heat load, from the integrator's dense output.
//! * [`integrator`] — adaptive Dormand–Prince 5(4) with dense output and events, generic over
//!   fixed-size systems.
//! * [`conics`] — two-body elements and analytic Kepler propagation.
//! * [`roots`] — bracketed scalar root finding (Brent).
//! * [`trajectory`] — propagation helpers: to an epoch, to an altitude, to surface impact.
//! * [`time`], [`ephemeris`] — UTC/TDB epochs; VSOP87 planets in ICRF (validated against DE421).
//! * [`nbody`] — heliocentric n-body motion and its state transition matrix.
//! * [`arrival`] — the arrival chain: launch date → Lambert approach → B-plane aimpoint →
//!   entry interface → an EDL model → landing site, and the aimpoint that lands on a site.
//! * [`lambert`], [`bplane`], [`mars_orientation`] — Izzo's Lambert solver, C3/DLA/RLA; the
//!   B-plane; the IAU 2015 Mars orientation.
//!
//! SI units throughout (m, s, rad, kg).

pub mod arrival;
pub mod body;
pub mod bplane;
pub mod conics;
pub mod entry;
pub mod eom;
pub mod ephemeris;
pub mod frames;
pub mod gravity;
pub mod integrator;
pub mod lambert;
pub mod loads;
pub mod mars;
pub mod mars_orientation;
pub mod nbody;
pub mod roots;
pub mod sphere;
pub mod time;
pub mod trajectory;
pub mod vehicle;

pub use body::{Body, BodyError};
pub use eom::{CartesianEom, EomError, SphericalEom};
pub use frames::{CartesianState, PlanetRelative, Rtn};
pub use integrator::{OdeSystem, Options};
pub use mars::MarsConstants;
pub use vehicle::{Vehicle, VehicleError};
