//! Propagation helpers on the Cartesian equations: to an epoch, and to the surface.
//!
//! A trajectory toward the planet ends at **surface impact**, the first falling crossing of
//! h = |r| − R = 0 (located on the dense output to the integrator's event tolerance), or as a
//! **miss**, decided at each periapsis passage (r·ṙ changes sign from negative to positive)
//! above the surface:
//!
//! * two-body energy v²/2 − μ/r ≥ 0: the vehicle escapes (flew past, or skipped out);
//! * energy < 0 and zero atmospheric density at periapsis: it stays in orbit;
//! * otherwise (captured by drag, periapsis inside the atmosphere) the flight continues and the
//!   vehicle comes back for another pass; the number of such skips is reported with the impact.
//!
//! A miss is a result, not an error. A flight still going at the time limit is an error.

use nalgebra::{Vector3, Vector6};
use serde::{Deserialize, Serialize};

use crate::eom::{CartesianEom, CartesianFlight, EomError};
use crate::frames::CartesianState;
use crate::integrator::{DenseSegment, Direction, Event, IntegrationError, Options, integrate};

/// Integration tolerances as a scenario gives them (units in the names).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance on position components, m.
    pub atol_position_m: f64,
    /// Absolute tolerance on velocity components, m/s.
    pub atol_velocity_m_s: f64,
    /// Largest step, s.
    pub max_step_s: f64,
    /// Time tolerance of event location, s.
    pub event_time_tol_s: f64,
}

/// Defaults: rtol 1e-9, atol 1 mm and 1 µm/s. Measured on probe flights of 0.8–3.1 days
/// (E−x to impact) against rtol 1e-13: landing sites within 0.065 m (rtol 1e-10: 0.05 m, at
/// 25 % more cost). Studies that difference nearby trajectories (finite-difference Jacobians)
/// use tighter tolerances of their own.
impl Default for Tolerances {
    fn default() -> Self {
        Self {
            rtol: 1e-9,
            atol_position_m: 1e-3,
            atol_velocity_m_s: 1e-6,
            max_step_s: 3600.0,
            event_time_tol_s: 1e-6,
        }
    }
}

impl Tolerances {
    /// Integrator options for a 6-D Cartesian state.
    pub fn options(&self) -> Options<6> {
        let a = Vector6::new(
            self.atol_position_m,
            self.atol_position_m,
            self.atol_position_m,
            self.atol_velocity_m_s,
            self.atol_velocity_m_s,
            self.atol_velocity_m_s,
        );
        let mut o = Options::new(self.rtol, 1.0)
            .with_atol(a)
            .with_max_step(self.max_step_s);
        o.event_time_tol = self.event_time_tol_s;
        o
    }
}

/// How a trajectory toward the planet ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Landing {
    /// Surface impact at time `t_s` with inertial state `state`.
    Impact {
        /// Time of impact, s.
        t_s: f64,
        /// Inertial state at impact.
        state: CartesianState,
        /// Periapsis passages inside the atmosphere before impact (skips).
        skips: u32,
    },
    /// The vehicle passed periapsis above the surface.
    Miss {
        /// Time of periapsis, s.
        t_s: f64,
        /// Periapsis altitude, m.
        periapsis_altitude_m: f64,
        /// Inertial state at periapsis.
        state: CartesianState,
        /// Why it does not come back: escape or a stable orbit.
        reason: MissReason,
    },
}

/// Why a vehicle missed the planet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MissReason {
    /// Non-negative two-body energy at periapsis.
    Escape,
    /// Bound orbit with periapsis above the atmosphere.
    Orbit,
}

/// Propagation failure.
#[derive(Debug, thiserror::Error)]
pub enum TrajectoryError {
    /// The integrator failed.
    #[error("integration failed")]
    Integration(#[from] IntegrationError<EomError>),
    /// Neither impact nor periapsis before the time limit.
    #[error("no surface impact or periapsis passage before t = {t_limit_s} s")]
    NoEnding {
        /// The limit, s.
        t_limit_s: f64,
    },
}

/// Propagate to epoch `t1_s` (forward or backward) and return the state.
pub fn propagate_to(
    eom: &CartesianEom<'_>,
    t0_s: f64,
    x0: CartesianState,
    t1_s: f64,
    tol: &Tolerances,
) -> Result<CartesianState, TrajectoryError> {
    Ok(integrate(eom, t0_s, x0, t1_s, &tol.options(), &[], |_| {})?.y)
}

/// Propagate forward from `(t0_s, x0)` until surface impact or periapsis passage, handing each
/// accepted step to `observer`; `t_limit_s` bounds the search. `sys` is a [`CartesianEom`] or
/// a [`crate::eom::RecordingEom`] of one (the same trajectory, bit for bit).
pub fn fly_to_surface_with(
    sys: &impl CartesianFlight,
    t0_s: f64,
    x0: CartesianState,
    t_limit_s: f64,
    tol: &Tolerances,
    observer: impl FnMut(&DenseSegment<6>),
) -> Result<Landing, TrajectoryError> {
    let eom = sys.equations();
    let radius = eom.body.radius_m;
    let impact = move |_t: f64, y: &Vector6<f64>| Vector3::new(y[0], y[1], y[2]).norm() - radius;
    let periapsis = |_t: f64, y: &Vector6<f64>| y[0] * y[3] + y[1] * y[4] + y[2] * y[5];
    let events = [
        Event {
            name: "impact",
            g: &impact,
            direction: Direction::Falling,
            terminal: true,
        },
        Event {
            name: "periapsis",
            g: &periapsis,
            direction: Direction::Rising,
            terminal: true,
        },
    ];
    let mut observer = observer;
    let (mut t, mut x, mut skips) = (t0_s, x0, 0u32);
    loop {
        let sol = integrate(sys, t, x, t_limit_s, &tol.options(), &events, &mut observer)?;
        match sol.terminated_by {
            Some(0) => {
                return Ok(Landing::Impact {
                    t_s: sol.t,
                    state: sol.y,
                    skips,
                });
            }
            Some(_) => {
                let r = Vector3::new(sol.y[0], sol.y[1], sol.y[2]);
                let v = Vector3::new(sol.y[3], sol.y[4], sol.y[5]);
                let altitude = r.norm() - radius;
                let energy = 0.5 * v.norm_squared() - eom.body.mu_m3_s2 / r.norm();
                let reason = if energy >= 0.0 {
                    Some(MissReason::Escape)
                } else {
                    let rho = eom.atmosphere.density_kg_m3(altitude).map_err(|source| {
                        IntegrationError::Model {
                            t: sol.t,
                            source: EomError::Atmosphere {
                                altitude_m: altitude,
                                source,
                            },
                        }
                    })?;
                    (rho == 0.0).then_some(MissReason::Orbit)
                };
                if let Some(reason) = reason {
                    return Ok(Landing::Miss {
                        t_s: sol.t,
                        periapsis_altitude_m: altitude,
                        state: sol.y,
                        reason,
                    });
                }
                // Captured by drag: go round again.
                skips += 1;
                t = sol.t;
                x = sol.y;
            }
            None => return Err(TrajectoryError::NoEnding { t_limit_s }),
        }
    }
}
