//! The [`Atmosphere`] trait every density model implements, and its forwarding impls for
//! references and smart pointers.

use std::sync::Arc;

use crate::error::AtmosphereError;

/// Any density model: density at geometric altitude above the reference sphere.
pub trait Atmosphere: Send + Sync + std::fmt::Debug {
    /// Density in kg/m³ at `altitude_m` (m above the reference sphere).
    ///
    /// Errors for a non-finite altitude and, depending on the model, outside its valid range.
    fn density_kg_m3(&self, altitude_m: f64) -> Result<f64, AtmosphereError>;
}

impl<T: Atmosphere + ?Sized> Atmosphere for &T {
    #[inline]
    fn density_kg_m3(&self, altitude_m: f64) -> Result<f64, AtmosphereError> {
        (**self).density_kg_m3(altitude_m)
    }
}

impl<T: Atmosphere + ?Sized> Atmosphere for Box<T> {
    #[inline]
    fn density_kg_m3(&self, altitude_m: f64) -> Result<f64, AtmosphereError> {
        (**self).density_kg_m3(altitude_m)
    }
}

impl<T: Atmosphere + ?Sized> Atmosphere for Arc<T> {
    #[inline]
    fn density_kg_m3(&self, altitude_m: f64) -> Result<f64, AtmosphereError> {
        (**self).density_kg_m3(altitude_m)
    }
}
