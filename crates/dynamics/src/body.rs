//! The central body: gravitational parameter, reference radius, J2 and rotation.
//!
//! Every value is data, set from the scenario. The named Mars sets and their sources are in
//! [`crate::mars`], which also gives `Body::default()` and [`Body::mars_albert_schaub`]
//! (Albert & Schaub's constants, after Vallado).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Seconds per day (86400 s, the day used by the paper for rotation period and jettison times).
pub use crate::time::SECONDS_PER_DAY;

/// A [`Body`] constant that is not physical.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[error("{field} = {value} is not a physical value")]
pub struct BodyError {
    /// The field, e.g. `mu_m3_s2`.
    pub field: &'static str,
    /// Its value.
    pub value: f64,
}

/// A rotating oblate planet: point-mass + J2 gravity about the z axis, uniform rotation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Body {
    /// Gravitational parameter μ, m³/s².
    pub mu_m3_s2: f64,
    /// Equatorial reference radius R (also the sphere for altitude and distances), m.
    pub radius_m: f64,
    /// Second zonal harmonic J2 (unnormalised), referred to `radius_m`.
    pub j2: f64,
    /// Sidereal rotation period, s.
    pub rotation_period_s: f64,
}

impl Body {
    /// Rotation rate ω = 2π / period, rad/s.
    pub fn rotation_rate_rad_s(&self) -> f64 {
        std::f64::consts::TAU / self.rotation_period_s
    }

    /// The rotation vector ω ẑ, rad/s.
    pub fn omega_vector(&self) -> Vector3<f64> {
        Vector3::new(0.0, 0.0, self.rotation_rate_rad_s())
    }

    /// Altitude above the reference sphere, h = |r| − R, m.
    pub fn altitude_m(&self, r: &Vector3<f64>) -> f64 {
        r.norm() - self.radius_m
    }

    /// Check that every constant is physical.
    ///
    /// # Errors
    /// [`BodyError`] naming the first field that is not finite or out of range.
    pub fn validate(&self) -> Result<(), BodyError> {
        let checks = [
            ("mu_m3_s2", self.mu_m3_s2, self.mu_m3_s2 > 0.0),
            ("radius_m", self.radius_m, self.radius_m > 0.0),
            ("j2", self.j2, self.j2.abs() < 0.1),
            (
                "rotation_period_s",
                self.rotation_period_s,
                self.rotation_period_s != 0.0,
            ),
        ];
        for (name, v, ok) in checks {
            if !v.is_finite() || !ok {
                return Err(BodyError {
                    field: name,
                    value: v,
                });
            }
        }
        Ok(())
    }
}
