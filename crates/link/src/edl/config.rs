//! Scenario inputs of the EDL model, with the InSight stand-in defaults.

pub use marsnet_dynamics::entry::{EntryState, VelocityFrame};

use marsnet_dynamics::entry::EntryInterface;
use marsnet_dynamics::mars;
use marsnet_dynamics::trajectory::Tolerances;
use marsnet_dynamics::{Body, BodyError};
use serde::{Deserialize, Deserializer, Serialize};

/// Mars for the EDL model, the set [`mars::INSIGHT_EDL`]: μ = 42828.37e9 m³/s², R = 3396.19
/// km, J2 = 1.9555e-3, sidereal rotation at the IAU 2015 rate (period 360°/350.891982443297°
/// days = 88 642.66 s). The scenario's `[edl.body]` table carries these numbers.
pub fn mars_edl_body() -> Body {
    mars::INSIGHT_EDL.body()
}

/// Entry interface radius of the InSight stand-in, m (public: 3522.2 km).
const INSIGHT_ENTRY_RADIUS_M: f64 = 3_522_200.0;

/// Why an [`EdlConfig`] is not physical.
#[derive(Debug, thiserror::Error)]
pub enum EdlConfigError {
    /// The planet (`edl.body`).
    #[error(transparent)]
    Body(#[from] BodyError),
    /// A value outside its allowed range.
    #[error("{field} = {value} must be {allowed}")]
    Value {
        /// The field, dotted below `edl`.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// Two values in the wrong order.
    #[error("{field} must be {relation}")]
    Order {
        /// The field, dotted below `edl`.
        field: &'static str,
        /// What it must be relative to the other.
        relation: &'static str,
    },
}

impl EdlConfigError {
    /// The offending field, dotted below `edl` (`body.mu_m3_s2` for the planet's μ).
    pub fn field(&self) -> String {
        match self {
            Self::Body(e) => format!("body.{}", e.field),
            Self::Value { field, .. } | Self::Order { field, .. } => (*field).to_string(),
        }
    }
}

/// An `[edl.entry]` table: each key optional over the InSight entry state.
fn entry_over_insight<'de, D: Deserializer<'de>>(d: D) -> Result<EntryState, D::Error> {
    EntryState::deserialize_over(d, &EdlConfig::insight().entry)
}

/// Hypersonic aeroshell (70° sphere-cone).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Aeroshell {
    /// Entry mass, kg.
    pub entry_mass_kg: f64,
    /// Aeroshell diameter, m.
    pub diameter_m: f64,
    /// Hypersonic drag coefficient (constant over the entry).
    pub drag_coefficient: f64,
    /// Nose radius of the heat shield, m: the Sutton–Graves stagnation-point heating of the
    /// entry loads ([`marsnet_dynamics::loads`]). InSight (the Phoenix 70° sphere-cone):
    /// [`INSIGHT_NOSE_RADIUS_M`].
    pub nose_radius_m: f64,
}

/// InSight's heat-shield nose radius, m: the Phoenix / InSight 70° sphere-cone (Viking
/// heritage; 2.65 m diameter, nose radius ≈ D/4) is commonly given a nose radius of 0.6638 m
/// (Phoenix aerodynamics and aerothermal analyses, e.g. Edquist et al., "Aerodynamics for the
/// Mars Phoenix Entry Capsule", AIAA 2008-7219). The value is used as quoted; it could not be
/// checked against the paper's text here (0.25 · 2.65 m = 0.6625 m).
pub const INSIGHT_NOSE_RADIUS_M: f64 = 0.6638;

impl Aeroshell {
    /// Reference (frontal) area π D²/4, m².
    pub fn area_m2(&self) -> f64 {
        std::f64::consts::FRAC_PI_4 * self.diameter_m * self.diameter_m
    }

    /// Ballistic coefficient β = m/(C_D A), kg/m².
    pub fn beta_kg_m2(&self) -> f64 {
        self.entry_mass_kg / (self.drag_coefficient * self.area_m2())
    }
}

/// When the parachute is deployed: the first falling crossing of a threshold.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum ParachuteTrigger {
    /// Mach number (atmosphere-relative speed over the local speed of sound).
    Mach {
        /// Threshold Mach number.
        mach: f64,
    },
    /// Planet-relative (atmosphere-relative) speed.
    PlanetRelativeSpeed {
        /// Threshold speed, m/s.
        speed_m_s: f64,
    },
    /// Dynamic pressure ½ρV² (falling, i.e. after peak dynamic pressure).
    DynamicPressure {
        /// Threshold dynamic pressure, Pa.
        dynamic_pressure_pa: f64,
    },
}

/// Disk-gap-band parachute and the capsule drag under it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Parachute {
    /// Nominal diameter, m.
    pub diameter_m: f64,
    /// Drag coefficient on the nominal area.
    pub drag_coefficient: f64,
    /// Drag area C_D·A of the capsule (backshell + heat shield, then backshell + lander) that
    /// adds to the chute's, m². Kept constant across heat-shield jettison.
    pub capsule_drag_area_m2: f64,
    /// Deploy trigger (located as an integrator event).
    pub trigger: ParachuteTrigger,
}

impl Parachute {
    /// Total drag area under the chute, m².
    pub fn drag_area_m2(&self) -> f64 {
        self.drag_coefficient * std::f64::consts::FRAC_PI_4 * self.diameter_m * self.diameter_m
            + self.capsule_drag_area_m2
    }
}

/// Event timing after parachute deploy and the separation trigger.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Sequence {
    /// Heat-shield jettison after parachute deploy, s.
    pub heatshield_delay_s: f64,
    /// Mass jettisoned with the heat shield, kg.
    pub heatshield_mass_kg: f64,
    /// Leg deploy after heat-shield jettison, s (an event only: no change in the dynamics).
    pub legs_delay_s: f64,
    /// Lander separation: falling crossing of this height above the landing-site surface, m.
    pub separation_height_m: f64,
    /// Altitude of the landing-site surface above the reference sphere, m.
    pub surface_altitude_m: f64,
}

/// Kinematic powered descent from lander separation to touchdown.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PoweredDescent {
    /// Vertical touchdown speed, m/s.
    pub touchdown_speed_m_s: f64,
    /// Height above the surface at which the constant-velocity final segment begins, m
    /// (0: the braking segment ends at the surface).
    pub constant_velocity_height_m: f64,
}

/// Antenna attitude stand-ins.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AttitudeConfig {
    /// Roll (clock) angle of the backshell about its boresight, deg (uncontrolled; constant).
    pub roll_deg: f64,
    /// Wrist/pendulum tilt amplitude under the parachute, deg.
    pub wrist_amplitude_deg: f64,
    /// Wrist/pendulum period, s.
    pub wrist_period_s: f64,
    /// Wrist/pendulum phase at parachute deploy, deg.
    pub wrist_phase_deg: f64,
}

/// Speed of sound a = √(γ R T) from the atmosphere table's temperature.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SpeedOfSound {
    /// Ratio of specific heats γ (CO₂ atmosphere).
    pub gamma: f64,
    /// Specific gas constant, J/(kg K).
    pub gas_constant_j_kg_k: f64,
    /// Constant speed of sound used when the table has no temperature column, m/s.
    pub fallback_m_s: f64,
}

/// Every input of an EDL trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EdlConfig {
    /// The planet.
    pub body: Body,
    /// Entry interface state (t = 0).
    #[serde(deserialize_with = "entry_over_insight")]
    pub entry: EntryState,
    /// Hypersonic aeroshell.
    pub aeroshell: Aeroshell,
    /// Parachute.
    pub parachute: Parachute,
    /// Event sequence.
    pub sequence: Sequence,
    /// Powered descent.
    pub powered_descent: PoweredDescent,
    /// Antenna attitude.
    pub attitude: AttitudeConfig,
    /// Speed of sound model.
    pub speed_of_sound: SpeedOfSound,
    /// Output sampling step, s.
    pub output_step_s: f64,
    /// Integrator tolerances.
    pub tolerances: Tolerances,
    /// Longest flight searched for each event, s.
    pub max_flight_s: f64,
}

impl EdlConfig {
    /// InSight with the stand-in parameters of the module documentation.
    pub fn insight() -> Self {
        let aeroshell = Aeroshell {
            entry_mass_kg: 608.0,
            diameter_m: 2.64,
            drag_coefficient: 1.65,
            nose_radius_m: INSIGHT_NOSE_RADIUS_M,
        };
        Self {
            body: mars_edl_body(),
            entry: EntryState {
                interface: EntryInterface {
                    lat_deg: 2.4536,
                    lon_deg: 124.1155,
                    altitude_m: INSIGHT_ENTRY_RADIUS_M - mars::INSIGHT_EDL.radius_m,
                    speed_m_s: 5_500.0,
                    fpa_deg: -12.0,
                    heading_deg: 80.0,
                },
                velocity_frame: VelocityFrame::Inertial,
            },
            aeroshell,
            parachute: Parachute {
                diameter_m: 11.8,
                drag_coefficient: 0.6,
                capsule_drag_area_m2: aeroshell.area_m2(),
                trigger: ParachuteTrigger::Mach { mach: 1.7 },
            },
            sequence: Sequence {
                heatshield_delay_s: 15.0,
                heatshield_mass_kg: 75.0,
                legs_delay_s: 10.0,
                separation_height_m: DEFAULT_SEPARATION_HEIGHT_M,
                surface_altitude_m: -2_600.0,
            },
            powered_descent: PoweredDescent {
                touchdown_speed_m_s: 2.4,
                constant_velocity_height_m: 20.0,
            },
            attitude: AttitudeConfig {
                roll_deg: 0.0,
                wrist_amplitude_deg: 11.0,
                wrist_period_s: 10.0,
                wrist_phase_deg: 0.0,
            },
            speed_of_sound: SpeedOfSound {
                gamma: 1.29,
                gas_constant_j_kg_k: 191.8,
                fallback_m_s: 230.0,
            },
            output_step_s: 1.0,
            tolerances: Tolerances {
                max_step_s: 5.0,
                ..Tolerances::default()
            },
            max_flight_s: 3_600.0,
        }
    }

    /// Check that every input is physical.
    ///
    /// # Errors
    /// The first unphysical input, as [`EdlConfigError`] naming its field.
    pub fn validate(&self) -> Result<(), EdlConfigError> {
        self.body.validate()?;
        let value = |field: &'static str, value: f64, ok: bool, allowed: &'static str| {
            if ok {
                Ok(())
            } else {
                Err(EdlConfigError::Value {
                    field,
                    value,
                    allowed,
                })
            }
        };
        let pos = |f, v: f64| value(f, v, v.is_finite() && v > 0.0, "finite and > 0");
        let nonneg = |f, v: f64| value(f, v, v.is_finite() && v >= 0.0, "finite and >= 0");
        let finite = |f, v: f64| value(f, v, v.is_finite(), "finite");
        let order = |field, relation| EdlConfigError::Order { field, relation };
        let e = &self.entry.interface;
        finite("entry.lat_deg", e.lat_deg)?;
        finite("entry.lon_deg", e.lon_deg)?;
        finite("entry.fpa_deg", e.fpa_deg)?;
        finite("entry.heading_deg", e.heading_deg)?;
        pos("entry.speed_m_s", e.speed_m_s)?;
        pos("aeroshell.entry_mass_kg", self.aeroshell.entry_mass_kg)?;
        pos("aeroshell.diameter_m", self.aeroshell.diameter_m)?;
        pos(
            "aeroshell.drag_coefficient",
            self.aeroshell.drag_coefficient,
        )?;
        pos("aeroshell.nose_radius_m", self.aeroshell.nose_radius_m)?;
        pos("parachute.diameter_m", self.parachute.diameter_m)?;
        pos(
            "parachute.drag_coefficient",
            self.parachute.drag_coefficient,
        )?;
        nonneg(
            "parachute.capsule_drag_area_m2",
            self.parachute.capsule_drag_area_m2,
        )?;
        match self.parachute.trigger {
            ParachuteTrigger::Mach { mach } => pos("parachute.trigger.mach", mach)?,
            ParachuteTrigger::PlanetRelativeSpeed { speed_m_s } => {
                pos("parachute.trigger.speed_m_s", speed_m_s)?
            }
            ParachuteTrigger::DynamicPressure {
                dynamic_pressure_pa,
            } => pos("parachute.trigger.dynamic_pressure_pa", dynamic_pressure_pa)?,
        }
        let s = &self.sequence;
        nonneg("sequence.heatshield_delay_s", s.heatshield_delay_s)?;
        nonneg("sequence.legs_delay_s", s.legs_delay_s)?;
        nonneg("sequence.heatshield_mass_kg", s.heatshield_mass_kg)?;
        if s.heatshield_mass_kg >= self.aeroshell.entry_mass_kg {
            return Err(order("sequence.heatshield_mass_kg", "below the entry mass"));
        }
        pos("sequence.separation_height_m", s.separation_height_m)?;
        finite("sequence.surface_altitude_m", s.surface_altitude_m)?;
        if e.altitude_m <= s.surface_altitude_m + s.separation_height_m {
            return Err(order("entry.altitude_m", "above the separation altitude"));
        }
        let p = &self.powered_descent;
        pos("powered_descent.touchdown_speed_m_s", p.touchdown_speed_m_s)?;
        nonneg(
            "powered_descent.constant_velocity_height_m",
            p.constant_velocity_height_m,
        )?;
        if p.constant_velocity_height_m >= s.separation_height_m {
            return Err(order(
                "powered_descent.constant_velocity_height_m",
                "below separation",
            ));
        }
        let a = &self.attitude;
        finite("attitude.roll_deg", a.roll_deg)?;
        finite("attitude.wrist_amplitude_deg", a.wrist_amplitude_deg)?;
        finite("attitude.wrist_phase_deg", a.wrist_phase_deg)?;
        pos("attitude.wrist_period_s", a.wrist_period_s)?;
        pos("speed_of_sound.gamma", self.speed_of_sound.gamma)?;
        pos(
            "speed_of_sound.gas_constant_j_kg_k",
            self.speed_of_sound.gas_constant_j_kg_k,
        )?;
        pos(
            "speed_of_sound.fallback_m_s",
            self.speed_of_sound.fallback_m_s,
        )?;
        pos("output_step_s", self.output_step_s)?;
        pos("max_flight_s", self.max_flight_s)?;
        Ok(())
    }
}

impl Default for EdlConfig {
    fn default() -> Self {
        Self::insight()
    }
}

/// Default separation height above the surface, m: chosen so that, with the default stand-ins,
/// separation → touchdown takes ≈ 41 s in the kinematic powered-descent model.
pub const DEFAULT_SEPARATION_HEIGHT_M: f64 = 1_010.0;

macro_rules! insight_default {
    ($($ty:ident => $field:ident),* $(,)?) => {
        $(impl Default for $ty {
            /// The field of [`EdlConfig::insight`] (so partial scenario tables keep the rest).
            fn default() -> Self {
                EdlConfig::insight().$field
            }
        })*
    };
}

insight_default!(
    Aeroshell => aeroshell,
    Parachute => parachute,
    Sequence => sequence,
    PoweredDescent => powered_descent,
    AttitudeConfig => attitude,
    SpeedOfSound => speed_of_sound,
);
