//! Isothermal exponential atmosphere.
//!
//! ```text
//! ρ(h) = ρ0 · exp(−(h − h0)/H)     for h ≤ h_top (or all h if no top)
//! ρ(h) = 0                          for h > h_top
//! ```
//!
//! with reference density `ρ0 > 0` (kg/m³) at reference altitude `h0` (m) and scale height
//! `H > 0` (m). All parameters must be finite; [`Exponential::new`] checks this.

use serde::{Deserialize, Serialize};

use crate::error::AtmosphereError;
use crate::model::Atmosphere;

/// `ρ = ρ0 exp(−(h − h0)/H)`, zero strictly above the optional top altitude.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Exponential {
    /// Density at the reference altitude, kg/m³ (> 0).
    pub rho0_kg_m3: f64,
    /// Reference altitude, m.
    pub ref_altitude_m: f64,
    /// Scale height, m (> 0).
    pub scale_height_m: f64,
    /// Density is zero strictly above this altitude, m, if set.
    pub top_altitude_m: Option<f64>,
}

impl Exponential {
    /// Validated constructor: all values finite, `rho0_kg_m3 > 0`, `scale_height_m > 0`.
    pub fn new(
        rho0_kg_m3: f64,
        ref_altitude_m: f64,
        scale_height_m: f64,
        top_altitude_m: Option<f64>,
    ) -> Result<Self, AtmosphereError> {
        let model = Self {
            rho0_kg_m3,
            ref_altitude_m,
            scale_height_m,
            top_altitude_m,
        };
        model.validate()?;
        Ok(model)
    }

    /// Checks the parameters (useful after deserializing or building with a struct literal).
    pub fn validate(&self) -> Result<(), AtmosphereError> {
        let bad = |parameter, value, requirement| {
            Err(AtmosphereError::InvalidExponential {
                parameter,
                value,
                requirement,
            })
        };
        if !(self.rho0_kg_m3.is_finite() && self.rho0_kg_m3 > 0.0) {
            return bad("rho0_kg_m3", self.rho0_kg_m3, "finite and > 0");
        }
        if !self.ref_altitude_m.is_finite() {
            return bad("ref_altitude_m", self.ref_altitude_m, "finite");
        }
        if !(self.scale_height_m.is_finite() && self.scale_height_m > 0.0) {
            return bad("scale_height_m", self.scale_height_m, "finite and > 0");
        }
        if let Some(top) = self.top_altitude_m
            && !top.is_finite()
        {
            return bad("top_altitude_m", top, "finite");
        }
        Ok(())
    }
}

impl Atmosphere for Exponential {
    #[inline]
    fn density_kg_m3(&self, altitude_m: f64) -> Result<f64, AtmosphereError> {
        if !altitude_m.is_finite() {
            return Err(AtmosphereError::NonFiniteAltitude { altitude_m });
        }
        if let Some(top) = self.top_altitude_m
            && altitude_m > top
        {
            return Ok(0.0);
        }
        let rho =
            self.rho0_kg_m3 * (-(altitude_m - self.ref_altitude_m) / self.scale_height_m).exp();
        if rho.is_finite() && rho >= 0.0 {
            Ok(rho)
        } else {
            // Only reachable with invalid parameters or overflow far below h0.
            self.validate()?;
            Err(AtmosphereError::InvalidExponential {
                parameter: "altitude_m",
                value: altitude_m,
                requirement: "high enough that the density does not overflow",
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn follows_the_formula_and_top() {
        let m = Exponential::new(0.020, 0.0, 11_100.0, Some(150_000.0))
            .unwrap_or_else(|e| panic!("{e}"));
        for h in [-1000.0, 0.0, 11_100.0, 50_000.0, 150_000.0] {
            let expected = 0.020 * (-h / 11_100.0_f64).exp();
            let got = m.density_kg_m3(h).unwrap_or_else(|e| panic!("{e}"));
            assert!(
                ((got - expected) / expected).abs() < 1e-15,
                "rho({h}): expected {expected}, got {got}"
            );
        }
        let got = m.density_kg_m3(150_000.1).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(got, 0.0, "above top: expected 0, got {got}");
        let got = m.density_kg_m3(0.0).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(got, 0.020, "at h0: expected rho0, got {got}");
    }

    #[test]
    fn invalid_parameters_and_queries_are_errors() {
        let cases = [
            (Exponential::new(0.0, 0.0, 1.0, None), "rho0_kg_m3 = 0"),
            (Exponential::new(-1.0, 0.0, 1.0, None), "rho0_kg_m3 = -1"),
            (
                Exponential::new(f64::NAN, 0.0, 1.0, None),
                "rho0_kg_m3 = NaN",
            ),
            (
                Exponential::new(1.0, f64::INFINITY, 1.0, None),
                "ref_altitude_m = inf",
            ),
            (Exponential::new(1.0, 0.0, 0.0, None), "scale_height_m = 0"),
            (
                Exponential::new(1.0, 0.0, -5.0, None),
                "scale_height_m = -5",
            ),
            (
                Exponential::new(1.0, 0.0, 1.0, Some(f64::NAN)),
                "top_altitude_m = NaN",
            ),
        ];
        for (result, expected) in cases {
            match result {
                Ok(m) => panic!("expected error `{expected}`, got {m:?}"),
                Err(e) => {
                    let msg = e.to_string();
                    assert!(msg.contains(expected), "expected `{expected}` in: {msg}");
                }
            }
        }
        let m = Exponential::new(1.0, 0.0, 1.0, None).unwrap_or_else(|e| panic!("{e}"));
        for h in [f64::NAN, f64::NEG_INFINITY] {
            assert!(m.density_kg_m3(h).is_err(), "query {h}: expected an error");
        }
        match m.density_kg_m3(-1.0e6) {
            Ok(v) => panic!("expected overflow error, got {v}"),
            Err(e) => assert!(e.to_string().contains("overflow"), "got: {e}"),
        }
        let literal = Exponential {
            rho0_kg_m3: 1.0,
            ref_altitude_m: 0.0,
            scale_height_m: -1.0,
            top_altitude_m: None,
        };
        match literal.density_kg_m3(1.0e6) {
            Ok(v) => panic!("expected invalid-parameter error, got {v}"),
            Err(e) => assert!(e.to_string().contains("scale_height_m"), "got: {e}"),
        }
    }
}
