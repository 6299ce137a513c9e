//! Aerodynamic vehicle: ballistic coefficient, lift-to-drag ratio and bank angle.
//!
//! Albert & Schaub Eq. 13: D = ρV²/(2β), L = D · (L/D), with β = m/(C_D A) and V the speed
//! relative to the atmosphere (which co-rotates with the planet). Drag opposes the relative
//! velocity; lift is perpendicular to it, in the vertical plane for σ = 0 and rotated by the
//! bank angle σ toward the right of the heading for σ > 0 (so that, as in Eqs. 12b–c, L cos σ
//! raises the flight path and L sin σ turns the heading clockwise seen from above).

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// A [`Vehicle`] parameter that is not physical.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum VehicleError {
    /// β must be finite and positive.
    #[error("beta_kg_m2 = {0} must be finite and > 0")]
    BallisticCoefficient(f64),
    /// L/D and the bank angle must be finite.
    #[error("lift_to_drag and bank must be finite")]
    LiftOrBank,
}

/// A point-mass aerodynamic vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Vehicle {
    /// Ballistic coefficient β = m/(C_D A), kg/m².
    pub beta_kg_m2: f64,
    /// Lift-to-drag ratio L/D.
    pub lift_to_drag: f64,
    /// Bank angle σ, rad.
    pub bank_rad: f64,
}

impl Vehicle {
    /// A purely ballistic vehicle (L/D = 0).
    pub fn ballistic(beta_kg_m2: f64) -> Self {
        Self {
            beta_kg_m2,
            lift_to_drag: 0.0,
            bank_rad: 0.0,
        }
    }

    /// Check the parameters are physical.
    ///
    /// # Errors
    /// [`VehicleError`] naming the parameter.
    pub fn validate(&self) -> Result<(), VehicleError> {
        if !(self.beta_kg_m2.is_finite() && self.beta_kg_m2 > 0.0) {
            return Err(VehicleError::BallisticCoefficient(self.beta_kg_m2));
        }
        if !self.lift_to_drag.is_finite() || !self.bank_rad.is_finite() {
            return Err(VehicleError::LiftOrBank);
        }
        Ok(())
    }
}
