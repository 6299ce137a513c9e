//! The entry interface state as scenarios give it: position (altitude, latitude, longitude)
//! and velocity (speed, flight-path angle, heading), angles in degrees, at t = 0.
//!
//! One type for every analysis that starts at the entry interface (`target`'s central entry,
//! `link`'s EDL); [`EntryInterface::planet_relative`] is its one conversion to the SI
//! [`PlanetRelative`] state the equations of motion take. A scenario whose `[entry]` table
//! may leave keys out reads it with [`EntryInterface::deserialize_over`] its own defaults.

use serde::{Deserialize, Deserializer, Serialize};

use crate::frames::PlanetRelative;

/// The entry interface state, angles in degrees.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EntryInterface {
    /// Altitude above the reference sphere, m.
    pub altitude_m: f64,
    /// Latitude, deg.
    pub lat_deg: f64,
    /// East longitude, deg.
    pub lon_deg: f64,
    /// Speed, m/s.
    pub speed_m_s: f64,
    /// Flight-path angle above the local horizontal, deg (negative descending).
    pub fpa_deg: f64,
    /// Heading from north toward east, deg.
    pub heading_deg: f64,
}

impl EntryInterface {
    /// The state in radians, as the given velocity (planet-relative when the speed, flight-path
    /// angle and heading are).
    pub fn planet_relative(&self) -> PlanetRelative {
        PlanetRelative {
            lat_rad: self.lat_deg.to_radians(),
            lon_rad: self.lon_deg.to_radians(),
            altitude_m: self.altitude_m,
            speed_m_s: self.speed_m_s,
            fpa_rad: self.fpa_deg.to_radians(),
            heading_rad: self.heading_deg.to_radians(),
        }
    }
}

/// An entry table with every key optional (the keys and their order as [`EntryInterface`]).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PartialEntry {
    altitude_m: Option<f64>,
    lat_deg: Option<f64>,
    lon_deg: Option<f64>,
    speed_m_s: Option<f64>,
    fpa_deg: Option<f64>,
    heading_deg: Option<f64>,
}

impl EntryInterface {
    /// Read an entry table in which every key is optional: a missing key takes its value from
    /// `defaults` (unknown keys are errors).
    ///
    /// # Errors
    /// The deserializer's error for a malformed table or an unknown key.
    pub fn deserialize_over<'de, D: Deserializer<'de>>(
        deserializer: D,
        defaults: &EntryInterface,
    ) -> Result<Self, D::Error> {
        let p = PartialEntry::deserialize(deserializer)?;
        Ok(Self {
            altitude_m: p.altitude_m.unwrap_or(defaults.altitude_m),
            lat_deg: p.lat_deg.unwrap_or(defaults.lat_deg),
            lon_deg: p.lon_deg.unwrap_or(defaults.lon_deg),
            speed_m_s: p.speed_m_s.unwrap_or(defaults.speed_m_s),
            fpa_deg: p.fpa_deg.unwrap_or(defaults.fpa_deg),
            heading_deg: p.heading_deg.unwrap_or(defaults.heading_deg),
        })
    }
}
