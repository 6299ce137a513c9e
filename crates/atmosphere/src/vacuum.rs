//! No atmosphere: density zero everywhere (vacuum propagation through the same equations).

use crate::error::AtmosphereError;
use crate::model::Atmosphere;

/// Zero density at every altitude.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Vacuum;

impl Atmosphere for Vacuum {
    fn density_kg_m3(&self, altitude_m: f64) -> Result<f64, AtmosphereError> {
        if altitude_m.is_finite() {
            Ok(0.0)
        } else {
            Err(AtmosphereError::NonFiniteAltitude { altitude_m })
        }
    }
}
