//! Equations of motion of an atmospheric-flight vehicle about a rotating oblate planet.
//!
//! Two equivalent formulations (Albert & Schaub, Section II and appendix):
//!
//! **Cartesian, inertial** ([`CartesianEom`]; the workhorse, regular during the long coast):
//!
//! ```text
//!   ṙ = v
//!   v̇ = a_J2(r) − (D/V_rel) v_rel + L (cos σ ê_γ + sin σ ê_ψ)
//!   v_rel = v − ω × r,  V_rel = |v_rel|,  D = ρ(h) V_rel² / (2β),  L = D · (L/D)
//!   ê_ψ = (v_rel × r) / |v_rel × r|   (horizontal, to the right of the heading)
//!   ê_γ = ê_ψ × v̂_rel                 (perpendicular to v_rel, upward)
//! ```
//!
//! with h = |r| − R and a_J2 from [`crate::gravity`].
//!
//! **Planet-relative spherical** ([`SphericalEom`]; Eqs. 11–13, state r, θ, φ, V, γ, ψ):
//!
//! ```text
//!   ṙ = V sin γ                                            (11a)
//!   θ̇ = V cos γ sin ψ / (r cos φ)                          (11b)
//!   φ̇ = V cos γ cos ψ / r                                  (11c)
//!   V̇ = −D − g_r sin γ − g_φ cos γ cos ψ
//!       + ω² r cos φ (cos φ sin γ − sin φ cos γ cos ψ)     (12a)
//!   V γ̇ = L cos σ + cos γ (V²/r − g_r) + g_φ sin γ cos ψ + 2ωV cos φ sin ψ
//!       + ω² r cos φ (cos φ cos γ + sin φ sin γ cos ψ)     (12b)
//!   V ψ̇ = L sin σ / cos γ + (V²/r) tan φ cos γ sin ψ + g_φ sin ψ / cos γ
//!       − 2ωV (cos φ tan γ cos ψ − sin φ) + ω² r cos φ sin φ sin ψ / cos γ   (12c)
//! ```
//!
//! Eqs. 12b–c are garbled in the paper's text conversion; the forms above were re-derived
//! (Coriolis −2ω×v and centripetal −ω×(ω×r) projected on the γ̂ and ψ̂ directions) and are
//! checked against the Cartesian form by a validation test. The spherical form is singular at
//! the poles (cos φ = 0) and for vertical flight (cos γ = 0).

use std::cell::Cell;

use marsnet_atmosphere::{Atmosphere, AtmosphereError};
use nalgebra::{Vector3, Vector6};

use crate::body::Body;
use crate::gravity;
use crate::integrator::OdeSystem;
use crate::vehicle::Vehicle;

/// Failure of an equation-of-motion evaluation.
#[derive(Debug, thiserror::Error)]
pub enum EomError {
    /// The atmosphere could not give a density.
    #[error("atmosphere density at altitude {altitude_m:.1} m")]
    Atmosphere {
        /// The altitude queried, m.
        altitude_m: f64,
        /// The atmosphere's error.
        #[source]
        source: AtmosphereError,
    },
}

/// Inertial Cartesian equations of motion with J2 gravity, drag and lift.
#[derive(Debug, Clone, Copy)]
pub struct CartesianEom<'a> {
    /// The planet.
    pub body: Body,
    /// The vehicle.
    pub vehicle: Vehicle,
    /// The atmosphere (co-rotating).
    pub atmosphere: &'a dyn Atmosphere,
}

impl CartesianEom<'_> {
    /// Aerodynamic acceleration at inertial position `r` and inertial velocity `v`, m/s².
    #[inline]
    pub fn aero_acceleration(
        &self,
        r: &Vector3<f64>,
        v: &Vector3<f64>,
    ) -> Result<Vector3<f64>, EomError> {
        self.aero_with_conditions(r, v).map(|(a, _)| a)
    }

    /// The right-hand side ṙ = v, v̇ = a_J2 + a_aero at state `y` and the flight conditions
    /// of its aerodynamic term (both right-hand sides, [`CartesianEom`]'s and
    /// [`RecordingEom`]'s, are this; inlined so that the conditions cost nothing unused).
    #[inline(always)]
    pub fn derivative_with_conditions(
        &self,
        y: &Vector6<f64>,
    ) -> Result<(Vector6<f64>, Conditions), EomError> {
        let r = Vector3::new(y[0], y[1], y[2]);
        let v = Vector3::new(y[3], y[4], y[5]);
        let (aero, conditions) = self.aero_with_conditions(&r, &v)?;
        let a = gravity::acceleration(&self.body, &r) + aero;
        Ok((Vector6::new(v.x, v.y, v.z, a.x, a.y, a.z), conditions))
    }

    /// [`Self::aero_acceleration`] and the flight conditions it was computed from. Always
    /// inlined: both right-hand sides are built on it, and an out-of-line call would return
    /// the conditions through memory on every evaluation.
    #[inline(always)]
    pub fn aero_with_conditions(
        &self,
        r: &Vector3<f64>,
        v: &Vector3<f64>,
    ) -> Result<(Vector3<f64>, Conditions), EomError> {
        let altitude_m = r.norm() - self.body.radius_m;
        let rho = self
            .atmosphere
            .density_kg_m3(altitude_m)
            .map_err(|source| EomError::Atmosphere { altitude_m, source })?;
        let mut conditions = Conditions {
            altitude_m,
            rho_kg_m3: rho,
            speed_m_s: 0.0,
            lift_applied: false,
        };
        if rho == 0.0 {
            return Ok((Vector3::zeros(), conditions));
        }
        let w = self.body.rotation_rate_rad_s();
        let v_rel = Vector3::new(v.x + w * r.y, v.y - w * r.x, v.z);
        let speed = v_rel.norm();
        conditions.speed_m_s = speed;
        if speed == 0.0 {
            return Ok((Vector3::zeros(), conditions));
        }
        let drag = rho * speed * speed / (2.0 * self.vehicle.beta_kg_m2);
        let v_hat = v_rel / speed;
        let mut a = -v_hat * drag;
        if self.vehicle.lift_to_drag != 0.0
            && let Some(e_psi) = v_hat.cross(r).try_normalize(0.0)
        {
            let e_gamma = e_psi.cross(&v_hat);
            let (s, c) = self.vehicle.bank_rad.sin_cos();
            a += (e_gamma * c + e_psi * s) * (drag * self.vehicle.lift_to_drag);
            conditions.lift_applied = true;
        }
        Ok((a, conditions))
    }
}

/// The atmospheric flight conditions of one evaluation of the aerodynamic acceleration.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Conditions {
    /// Altitude above the reference sphere, m.
    pub altitude_m: f64,
    /// Density, kg/m³ (0 in vacuum).
    pub rho_kg_m3: f64,
    /// Atmosphere-relative speed |v − ω × r|, m/s (0 where the density is 0: not computed).
    pub speed_m_s: f64,
    /// Whether lift was applied (L/D ≠ 0 and a defined lift direction): |a_aero| = D √(1 +
    /// (L/D)²), else D.
    pub lift_applied: bool,
}

/// [`CartesianEom`] that remembers the [`Conditions`] of its latest evaluation, for an
/// integrator observer that measures loads without evaluating the atmosphere again (see
/// [`crate::loads`]). Its derivatives are bit for bit those of the wrapped equations.
///
/// After an accepted step whose segment [`crate::integrator::DenseSegment::is_whole`], the
/// latest evaluation of Dormand–Prince was at the segment's end (the FSAL stage), so
/// [`Self::latest`] describes the end of the step the observer is shown. Not `Sync`: one
/// per flight.
#[derive(Debug)]
pub struct RecordingEom<'e, 'a> {
    /// The equations of motion.
    pub eom: &'e CartesianEom<'a>,
    latest: Cell<Conditions>,
}

impl<'e, 'a> RecordingEom<'e, 'a> {
    /// Record the evaluations of `eom`.
    pub fn new(eom: &'e CartesianEom<'a>) -> Self {
        Self {
            eom,
            latest: Cell::new(Conditions::default()),
        }
    }

    /// The conditions of the latest evaluation.
    #[inline]
    pub fn latest(&self) -> Conditions {
        self.latest.get()
    }
}

impl OdeSystem<6> for RecordingEom<'_, '_> {
    type Error = EomError;

    #[inline]
    fn derivative(&self, _t: f64, y: &Vector6<f64>) -> Result<Vector6<f64>, EomError> {
        let (dy, conditions) = self.eom.derivative_with_conditions(y)?;
        self.latest.set(conditions);
        Ok(dy)
    }
}

impl OdeSystem<6> for CartesianEom<'_> {
    type Error = EomError;

    #[inline]
    fn derivative(&self, _t: f64, y: &Vector6<f64>) -> Result<Vector6<f64>, EomError> {
        self.derivative_with_conditions(y).map(|(dy, _)| dy)
    }
}

/// Equations of motion a flight integrates: a right-hand side and the [`CartesianEom`] it is
/// built on (the body and atmosphere of the end-of-flight checks).
pub trait CartesianFlight: OdeSystem<6, Error = EomError> {
    /// The equations of motion.
    fn equations(&self) -> &CartesianEom<'_>;
}

impl CartesianFlight for CartesianEom<'_> {
    fn equations(&self) -> &CartesianEom<'_> {
        self
    }
}

impl CartesianFlight for RecordingEom<'_, '_> {
    fn equations(&self) -> &CartesianEom<'_> {
        self.eom
    }
}

/// The spherical state [r (m), θ (rad), φ (rad), V (m/s), γ (rad), ψ (rad)] of Eqs. 11–13.
pub type SphericalState = Vector6<f64>;

/// Planet-relative spherical equations of motion (Albert & Schaub Eqs. 11–13).
#[derive(Debug, Clone, Copy)]
pub struct SphericalEom<'a> {
    /// The planet.
    pub body: Body,
    /// The vehicle.
    pub vehicle: Vehicle,
    /// The atmosphere.
    pub atmosphere: &'a dyn Atmosphere,
}

impl OdeSystem<6> for SphericalEom<'_> {
    type Error = EomError;

    fn derivative(&self, _t: f64, y: &SphericalState) -> Result<SphericalState, EomError> {
        let (r, phi, v, gam, psi) = (y[0], y[2], y[3], y[4], y[5]);
        let altitude_m = r - self.body.radius_m;
        let rho = self
            .atmosphere
            .density_kg_m3(altitude_m)
            .map_err(|source| EomError::Atmosphere { altitude_m, source })?;
        let d = rho * v * v / (2.0 * self.vehicle.beta_kg_m2);
        let l = d * self.vehicle.lift_to_drag;
        let (gr, gphi) = gravity::spherical_components(&self.body, r, phi);
        let w = self.body.rotation_rate_rad_s();
        let (sp, cp) = phi.sin_cos();
        let (sg, cg) = gam.sin_cos();
        let (ss, cs) = psi.sin_cos();
        let (sb, cb) = self.vehicle.bank_rad.sin_cos();
        let tg = sg / cg;
        let r_dot = v * sg;
        let theta_dot = v * cg * ss / (r * cp);
        let phi_dot = v * cg * cs / r;
        let v_dot = -d - gr * sg - gphi * cg * cs + w * w * r * cp * (cp * sg - sp * cg * cs);
        let gam_dot = (l * cb
            + cg * (v * v / r - gr)
            + gphi * sg * cs
            + 2.0 * w * v * cp * ss
            + w * w * r * cp * (cp * cg + sp * sg * cs))
            / v;
        let psi_dot = (l * sb / cg + v * v / r * (sp / cp) * cg * ss + gphi * ss / cg
            - 2.0 * w * v * (cp * tg * cs - sp)
            + w * w * r / cg * cp * sp * ss)
            / v;
        Ok(SphericalState::new(
            r_dot, theta_dot, phi_dot, v_dot, gam_dot, psi_dot,
        ))
    }
}

/// Spherical state from the planet-relative description.
pub fn spherical_from_planet_relative(
    body: &Body,
    p: &crate::frames::PlanetRelative,
) -> SphericalState {
    SphericalState::new(
        body.radius_m + p.altitude_m,
        p.lon_rad,
        p.lat_rad,
        p.speed_m_s,
        p.fpa_rad,
        p.heading_rad,
    )
}

/// Planet-relative description of a spherical state.
pub fn planet_relative_from_spherical(
    body: &Body,
    y: &SphericalState,
) -> crate::frames::PlanetRelative {
    crate::frames::PlanetRelative {
        lat_rad: y[2],
        lon_rad: y[1],
        altitude_m: y[0] - body.radius_m,
        speed_m_s: y[3],
        fpa_rad: y[4],
        heading_rad: y[5],
    }
}
