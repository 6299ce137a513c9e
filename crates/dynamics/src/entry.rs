//! The entry interface state as scenarios give it: position (altitude, latitude, longitude)
//! and velocity (speed, flight-path angle, heading), angles in degrees, at t = 0.
//!
//! One type for every analysis that starts at the entry interface (`target`'s central entry,
//! `link`'s EDL); [`EntryInterface::planet_relative`] is its one conversion to the SI
//! [`PlanetRelative`] state the equations of motion take. [`EntryState`] adds the frame of the
//! given velocity (InSight publishes an inertial entry velocity) and its conversion
//! (v_F = v_I − ω × r at t = 0). A scenario whose `[entry]` table may leave keys out reads it
//! with `deserialize_over` its own defaults.

use std::fmt;

use serde::de::{self, MapAccess, Visitor};
use serde::ser::SerializeStruct;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use marsnet_scenario::{Checks, Rule, check_field};

use crate::Body;
use crate::frames::{CartesianState, PlanetRelative};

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

/// Entry interface altitudes: above the reference sphere, below 1000 km (atmosphere tables end
/// far below; InSight: 126 km, the probe paper: 125 km).
const ALTITUDE: Rule = Rule::left_open(0.0, 1e6, "finite, within (0, 1e6] m");
/// Latitudes off the poles (the heading is undefined there).
const LATITUDE: Rule = Rule::open(-90.0, 90.0, "finite, within (-90, 90)");
/// Entry speeds: at most 20 km/s (a Mars arrival from an Earth transfer enters at 5-8 km/s).
const SPEED: Rule = Rule::left_open(0.0, 20_000.0, "finite, within (0, 20000] m/s");
/// Descending flight-path angles.
const DESCENDING: Rule = Rule::open(-90.0, 0.0, "finite, within (-90, 0) (descending)");

impl EntryInterface {
    /// The ranges of every scenario's entry interface (`target`'s `[entry]`, `link`'s
    /// `[edl.entry]`), into the section `c`: altitude in (0, 1000] km, latitude in (−90°, 90°),
    /// speed in (0, 20] km/s, a descending flight-path angle, finite longitude and heading.
    pub fn validate_into(&self, mut c: Checks) {
        let e = self;
        check_field!(c, e.altitude_m, ALTITUDE);
        check_field!(c, e.lat_deg, LATITUDE);
        check_field!(c, e.lon_deg, Rule::FINITE);
        check_field!(c, e.speed_m_s, SPEED);
        check_field!(c, e.fpa_deg, DESCENDING);
        check_field!(c, e.heading_deg, Rule::FINITE);
    }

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

/// The keys of an `[entry]` table of [`EntryInterface`], in its serialisation order.
const INTERFACE_KEYS: &[&str] = &[
    "altitude_m",
    "lat_deg",
    "lon_deg",
    "speed_m_s",
    "fpa_deg",
    "heading_deg",
];

/// The keys of an `[entry]` table of [`EntryState`], in its serialisation order.
const STATE_KEYS: &[&str] = &[
    "lat_deg",
    "lon_deg",
    "altitude_m",
    "speed_m_s",
    "fpa_deg",
    "heading_deg",
    "velocity_frame",
];

/// A key of an entry table, read as an identifier so that an unknown key fails while the
/// key itself is read (the TOML error then points at the key, as serde's derive does).
struct EntryKey(String);

/// Reads an [`EntryKey`]: one of `allowed`, else `unknown_field`.
struct EntryKeySeed {
    allowed: &'static [&'static str],
}

impl<'de> de::DeserializeSeed<'de> for EntryKeySeed {
    type Value = EntryKey;

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<EntryKey, D::Error> {
        d.deserialize_identifier(self)
    }
}

impl Visitor<'_> for EntryKeySeed {
    type Value = EntryKey;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("an entry interface key")
    }

    fn visit_str<E: de::Error>(self, key: &str) -> Result<EntryKey, E> {
        if self.allowed.contains(&key) {
            Ok(EntryKey(key.to_string()))
        } else {
            Err(E::unknown_field(key, self.allowed))
        }
    }
}

/// Reads an entry table key by key over defaults: the six keys of [`EntryInterface`] and, when
/// `frame` is given (an [`EntryState`]), `velocity_frame`. Unknown keys are errors naming the
/// allowed ones.
struct EntryVisitor {
    interface: EntryInterface,
    frame: Option<VelocityFrame>,
}

impl<'de> Visitor<'de> for EntryVisitor {
    type Value = (EntryInterface, Option<VelocityFrame>);

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("an entry interface table")
    }

    fn visit_map<A: MapAccess<'de>>(mut self, mut map: A) -> Result<Self::Value, A::Error> {
        let allowed = if self.frame.is_some() {
            STATE_KEYS
        } else {
            INTERFACE_KEYS
        };
        let e = &mut self.interface;
        while let Some(EntryKey(key)) = map.next_key_seed(EntryKeySeed { allowed })? {
            let slot = match key.as_str() {
                "altitude_m" => &mut e.altitude_m,
                "lat_deg" => &mut e.lat_deg,
                "lon_deg" => &mut e.lon_deg,
                "speed_m_s" => &mut e.speed_m_s,
                "fpa_deg" => &mut e.fpa_deg,
                "heading_deg" => &mut e.heading_deg,
                _ => {
                    // `velocity_frame`, the one other key `allowed` can hold.
                    self.frame = Some(map.next_value()?);
                    continue;
                }
            };
            *slot = map.next_value()?;
        }
        Ok((self.interface, self.frame))
    }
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
        let visitor = EntryVisitor {
            interface: *defaults,
            frame: None,
        };
        let (interface, _) = deserializer.deserialize_map(visitor)?;
        Ok(interface)
    }
}

/// The frame in which the entry speed, flight-path angle and heading are given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VelocityFrame {
    /// Inertial velocity (as published for InSight: 5.5 km/s, −12°).
    Inertial,
    /// Velocity relative to the rotating planet.
    PlanetRelative,
}

/// An entry interface state whose velocity may be given inertial or planet-relative (t = 0,
/// when the inertial and planet-fixed axes coincide). TOML: the keys of [`EntryInterface`] and
/// `velocity_frame`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EntryState {
    /// Position, and the velocity in `velocity_frame`.
    pub interface: EntryInterface,
    /// Frame of speed, flight-path angle and heading.
    pub velocity_frame: VelocityFrame,
}

impl EntryState {
    /// Read an entry table in which every key is optional: a missing key takes its value from
    /// `defaults` (unknown keys are errors).
    ///
    /// # Errors
    /// The deserializer's error for a malformed table or an unknown key.
    pub fn deserialize_over<'de, D: Deserializer<'de>>(
        deserializer: D,
        defaults: &EntryState,
    ) -> Result<Self, D::Error> {
        let visitor = EntryVisitor {
            interface: defaults.interface,
            frame: Some(defaults.velocity_frame),
        };
        let (interface, frame) = deserializer.deserialize_map(visitor)?;
        Ok(Self {
            interface,
            velocity_frame: frame.unwrap_or(defaults.velocity_frame),
        })
    }

    /// The planet-relative entry state (velocity relative to the rotating planet).
    pub fn planet_relative(&self, body: &Body) -> PlanetRelative {
        let given = self.interface.planet_relative();
        match self.velocity_frame {
            VelocityFrame::PlanetRelative => given,
            VelocityFrame::Inertial => {
                // At t = 0 the inertial and planet-fixed axes coincide: v_F = v_I − ω × r.
                let (r, v_i) = given.to_fixed(body);
                let v_f = v_i - body.omega_vector().cross(&r);
                PlanetRelative::from_fixed(body, &r, &v_f)
            }
        }
    }

    /// The inertial Cartesian state at entry (t = 0).
    pub fn inertial_state(&self, body: &Body) -> CartesianState {
        self.planet_relative(body).to_inertial(body, 0.0)
    }
}

/// Flat, in the order of [`STATE_KEYS`] (the keys of the `[entry]` table).
impl Serialize for EntryState {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let e = &self.interface;
        let mut t = s.serialize_struct("EntryState", STATE_KEYS.len())?;
        t.serialize_field("lat_deg", &e.lat_deg)?;
        t.serialize_field("lon_deg", &e.lon_deg)?;
        t.serialize_field("altitude_m", &e.altitude_m)?;
        t.serialize_field("speed_m_s", &e.speed_m_s)?;
        t.serialize_field("fpa_deg", &e.fpa_deg)?;
        t.serialize_field("heading_deg", &e.heading_deg)?;
        t.serialize_field("velocity_frame", &self.velocity_frame)?;
        t.end()
    }
}
