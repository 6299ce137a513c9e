//! The `target` scenario: what the paper treats as inputs, with units in the key names.
//!
//! Defaults are Albert & Schaub's values (the embedded `cerberus-network` scenario spells them
//! all out). [`TargetScenario::models`] turns the scenario into the dynamics building blocks.

use marsnet_atmosphere::{
    AbovePolicy, Atmosphere, BelowPolicy, DensityTable, Exponential, RangePolicy, TableFormat,
    dispersion,
};
use marsnet_dynamics::body::SECONDS_PER_DAY;
use marsnet_dynamics::entry::EntryInterface;
use marsnet_dynamics::loads::Heating;
use marsnet_dynamics::trajectory::Tolerances;
use marsnet_dynamics::{Body, PlanetRelative, Vehicle};
use marsnet_scenario::{Checks, Invalid, Rule, Validate, check_field, resolve_path};
use serde::{Deserialize, Serialize};

use crate::downrange::DownrangeAxis;
use crate::error::TargetError;

/// Mars constants.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MarsConfig {
    /// Gravitational parameter, m³/s².
    pub mu_m3_s2: f64,
    /// Equatorial (reference-sphere) radius, m.
    pub radius_m: f64,
    /// J2.
    pub j2: f64,
    /// Rotation period, days of 86400 s.
    pub rotation_period_days: f64,
}

impl Default for MarsConfig {
    fn default() -> Self {
        let b = Body::mars_albert_schaub();
        Self {
            mu_m3_s2: b.mu_m3_s2,
            radius_m: b.radius_m,
            j2: b.j2,
            rotation_period_days: b.rotation_period_s / SECONDS_PER_DAY,
        }
    }
}

/// Atmosphere model choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AtmosphereModel {
    /// Tabulated density, log-linear interpolation.
    Table,
    /// ρ0 exp(−(h − h0)/H).
    Exponential,
}

/// The atmosphere.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AtmosphereConfig {
    /// `table` or `exponential`.
    pub model: AtmosphereModel,
    /// Embedded table name (used when `file` is absent).
    pub table: String,
    /// A table file instead of the embedded one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// Format of `file`.
    pub format: TableFormat,
    /// Behaviour above the table top.
    pub above: AbovePolicy,
    /// Behaviour below the table bottom.
    pub below: BelowPolicy,
    /// Exponential model: density at the reference altitude, kg/m³.
    pub rho0_kg_m3: f64,
    /// Exponential model: reference altitude, m.
    pub ref_altitude_m: f64,
    /// Exponential model: scale height, m.
    pub scale_height_m: f64,
    /// Exponential model: zero density above this altitude, m.
    pub top_altitude_m: f64,
}

impl Default for AtmosphereConfig {
    fn default() -> Self {
        Self {
            model: AtmosphereModel::Table,
            table: "marsgram2010-nominal".into(),
            file: None,
            format: TableFormat::Csv,
            above: AbovePolicy::Zero,
            below: BelowPolicy::Clamp,
            rho0_kg_m3: 0.0158,
            ref_altitude_m: 0.0,
            scale_height_m: 11_100.0,
            top_altitude_m: 200_000.0,
        }
    }
}

/// Central entry state, planet-relative, at t = 0: the shared [`EntryInterface`] with this
/// paper's defaults for the keys a scenario leaves out. Validation wants an altitude in
/// (0, 1000] km (the entry interface is near the top of the sensible atmosphere, ~125 km), a
/// latitude in (-90, 90) deg, a descending flight-path angle and a speed of at most 20 km/s
/// (a Mars arrival from an Earth transfer enters at 5-8 km/s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(transparent)]
pub struct EntryConfig(pub EntryInterface);

/// The central entry a scenario's `[entry]` table starts from.
const CENTRAL_ENTRY: EntryInterface = EntryInterface {
    altitude_m: 125_000.0,
    lat_deg: 7.5,
    lon_deg: 151.0,
    speed_m_s: 6000.0,
    fpa_deg: -12.0,
    heading_deg: 80.0,
};

impl Default for EntryConfig {
    fn default() -> Self {
        Self(CENTRAL_ENTRY)
    }
}

impl<'de> Deserialize<'de> for EntryConfig {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        EntryInterface::deserialize_over(d, &CENTRAL_ENTRY).map(Self)
    }
}

impl std::ops::Deref for EntryConfig {
    type Target = EntryInterface;
    fn deref(&self) -> &EntryInterface {
        &self.0
    }
}

impl EntryConfig {
    /// The planet-relative state.
    pub fn state(&self) -> PlanetRelative {
        self.0.planet_relative()
    }
}

/// Aerodynamics of a vehicle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VehicleConfig {
    /// Ballistic coefficient m/(C_D A), kg/m².
    pub beta_kg_m2: f64,
    /// Lift-to-drag ratio.
    pub lift_to_drag: f64,
    /// Bank angle, deg.
    pub bank_deg: f64,
    /// Nose radius for the Sutton–Graves stagnation-point heat rate, m (finite, in (0, 10]).
    pub nose_radius_m: f64,
}

/// STAND-IN probe nose radius, m: the paper gives no probe size. From β = m/(C_D A) = 10
/// kg/m² with the scenario's 12 kg probe (`mc.probe_mass_kg`, itself a stand-in) and C_D ≈ 1
/// (blunt sphere-cone, hypersonic): A = 1.2 m², a 1.24 m aeroshell; the nose radius half the
/// base radius (MSL's 70° sphere-cone: r_n = 1.125 m on 4.5 m) gives 0.31 m.
pub const PROBE_NOSE_RADIUS_M: f64 = 0.31;

impl Default for VehicleConfig {
    fn default() -> Self {
        Self {
            beta_kg_m2: 10.0,
            lift_to_drag: 0.0,
            bank_deg: 0.0,
            nose_radius_m: PROBE_NOSE_RADIUS_M,
        }
    }
}

impl VehicleConfig {
    /// The dynamics vehicle.
    pub fn vehicle(&self) -> Vehicle {
        Vehicle {
            beta_kg_m2: self.beta_kg_m2,
            lift_to_drag: self.lift_to_drag,
            bank_rad: self.bank_deg.to_radians(),
        }
    }
}

/// Dynamics used to back-propagate the carrier from the entry state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Backprop {
    /// The probe's aerodynamics (the paper: probes are back-propagated from the entry state).
    Probe,
    /// No atmosphere.
    Vacuum,
    /// The carrier's own aerodynamics.
    Own,
}

/// The carrier spacecraft.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CarrierConfig {
    /// Back-propagation dynamics.
    pub backprop: Backprop,
    /// Ballistic coefficient, kg/m² (MSL-like).
    pub beta_kg_m2: f64,
    /// Lift-to-drag ratio.
    pub lift_to_drag: f64,
    /// Bank angle, deg.
    pub bank_deg: f64,
}

impl Default for CarrierConfig {
    fn default() -> Self {
        Self {
            backprop: Backprop::Probe,
            beta_kg_m2: 130.0,
            lift_to_drag: 0.25,
            bank_deg: 0.0,
        }
    }
}

/// Integrator settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct IntegratorConfig {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance on position, m.
    pub atol_position_m: f64,
    /// Absolute tolerance on velocity, m/s.
    pub atol_velocity_m_s: f64,
    /// Largest step, s.
    pub max_step_s: f64,
    /// Event time tolerance, s.
    pub event_time_tol_s: f64,
    /// Longest flight searched for impact or periapsis, days (at most 365: separations are at
    /// most 100 days before entry).
    pub max_flight_days: f64,
}

impl Default for IntegratorConfig {
    fn default() -> Self {
        let t = Tolerances::default();
        Self {
            rtol: t.rtol,
            atol_position_m: t.atol_position_m,
            atol_velocity_m_s: t.atol_velocity_m_s,
            max_step_s: t.max_step_s,
            event_time_tol_s: t.event_time_tol_s,
            max_flight_days: 30.0,
        }
    }
}

impl IntegratorConfig {
    /// Dynamics tolerances.
    pub fn tolerances(&self) -> Tolerances {
        Tolerances {
            rtol: self.rtol,
            atol_position_m: self.atol_position_m,
            atol_velocity_m_s: self.atol_velocity_m_s,
            max_step_s: self.max_step_s,
            event_time_tol_s: self.event_time_tol_s,
        }
    }
}

/// `target sweep` inputs (paper Table 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SweepConfig {
    /// Jettison speeds of the speed sweep, cm/s: at most [`MAX_LIST`] of them, each in
    /// (0, 10000] (100 m/s, see `design.jettison_speed_m_s`).
    pub speeds_cm_s: Vec<f64>,
    /// Separation time of the speed sweep, days before entry.
    pub speeds_separation_days: f64,
    /// Separation times of the time sweep, days before entry (at most [`MAX_LIST`]).
    pub separations_days: Vec<f64>,
    /// Jettison speed of the time sweep, cm/s (in (0, 10000]).
    pub separations_speed_cm_s: f64,
}

impl Default for SweepConfig {
    fn default() -> Self {
        Self {
            speeds_cm_s: vec![5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0],
            speeds_separation_days: 1.0,
            separations_days: vec![0.25, 0.5, 1.0, 2.0, 3.0],
            separations_speed_cm_s: 10.0,
        }
    }
}

/// One pair of the network: the `+` probe's target; the `−` probe's is the negation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PairConfig {
    /// Pair name (e.g. `A`; the second probe is `-A`).
    pub name: String,
    /// Downrange distance from the central site, km.
    pub downrange_km: f64,
    /// Crossrange distance from the central site (positive left), km.
    pub crossrange_km: f64,
}

/// The Fig. 3 demonstration: targets on a circle about the central site.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DemoConfig {
    /// Jettison time, days before entry.
    pub separation_days: f64,
    /// Circle radius (central angle), deg.
    pub radius_deg: f64,
    /// Number of targets on the circle.
    pub targets: usize,
    /// Entry headings of the demonstration carriers, deg (90 = due East, 0 = due North); at
    /// most 360 of them.
    pub headings_deg: Vec<f64>,
}

impl Default for DemoConfig {
    fn default() -> Self {
        Self {
            separation_days: 1.0,
            radius_deg: 0.5,
            targets: 16,
            headings_deg: vec![90.0, 0.0],
        }
    }
}

/// The Fig. 4 linearity study: growing downrange and crossrange offsets.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LinearityConfig {
    /// Jettison time, days before entry.
    pub separation_days: f64,
    /// Offset step, deg.
    pub step_deg: f64,
    /// Largest offset, deg.
    pub max_offset_deg: f64,
}

impl Default for LinearityConfig {
    fn default() -> Self {
        Self {
            separation_days: 1.0,
            step_deg: 0.25,
            max_offset_deg: 8.0,
        }
    }
}

/// `target design` inputs (paper Sections IV–V, Figs. 3, 4, 6, Table 2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DesignConfig {
    /// The common jettison speed of every pair, m/s (at most 100 m/s: a faster one is a
    /// propulsive manoeuvre, not a jettison; the paper: 0.1 m/s).
    pub jettison_speed_m_s: f64,
    /// Jettison-time bracket [earliest-to-entry, latest-to-entry], days before entry.
    pub bracket_days: [f64; 2],
    /// Jettison times on each |Vj| curve (Fig. 6).
    pub curve_points: usize,
    /// Jettison-time tolerance of the root solve, s.
    pub root_tol_s: f64,
    /// Finite-difference step of the Jacobian, m/s.
    pub jacobian_step_m_s: f64,
    /// `forward` (the paper) or `central`.
    pub differencing: Differencing,
    /// Downrange axis: `entry-heading` (the paper) or `ground-track`.
    pub downrange: DownrangeAxis,
    /// Relative tolerance of every `target design` propagation. Finite-difference Jacobians
    /// need propagation noise far below the landing shift of a ΔV perturbation (1e-5 m/s over
    /// a day moves a site by ~1 m), hence tighter than the `[integrator]` default.
    pub rtol: f64,
    /// Absolute position tolerance of `target design` propagations, m.
    pub atol_position_m: f64,
    /// Absolute velocity tolerance of `target design` propagations, m/s.
    pub atol_velocity_m_s: f64,
    /// Newton refinement of each network probe on the full propagation.
    pub refine: bool,
    /// Refinement stops when the probe lands this close to its target, m.
    pub refine_tol_m: f64,
    /// Refinement iteration limit.
    pub refine_max_iterations: usize,
    /// The pairs (Table 2 inputs), 1 to 100 of them.
    pub pairs: Vec<PairConfig>,
    /// Fig. 3.
    pub demo: DemoConfig,
    /// Fig. 4.
    pub linearity: LinearityConfig,
}

impl Default for DesignConfig {
    fn default() -> Self {
        let pair = |name: &str, d: f64, c: f64| PairConfig {
            name: name.into(),
            downrange_km: d,
            crossrange_km: c,
        };
        Self {
            jettison_speed_m_s: 0.1,
            bracket_days: [0.25, 5.0],
            curve_points: 60,
            root_tol_s: 1e-3,
            jacobian_step_m_s: 1e-4,
            differencing: Differencing::Forward,
            downrange: DownrangeAxis::EntryHeading,
            rtol: 1e-12,
            atol_position_m: 1e-5,
            atol_velocity_m_s: 1e-8,
            refine: true,
            refine_tol_m: 1.0,
            refine_max_iterations: 20,
            pairs: vec![
                pair("A", 59.292, 0.0),
                pair("B", 14.823, 14.823),
                pair("C", 14.823, -8.558),
            ],
            demo: DemoConfig::default(),
            linearity: LinearityConfig::default(),
        }
    }
}

impl DesignConfig {
    /// The design tolerances (other integrator settings from `base`).
    pub fn tolerances(&self, base: &Tolerances) -> Tolerances {
        Tolerances {
            rtol: self.rtol,
            atol_position_m: self.atol_position_m,
            atol_velocity_m_s: self.atol_velocity_m_s,
            ..*base
        }
    }
}

pub use marsnet_atmosphere::dispersion::AtmosphereDispersion;

/// `target mc` inputs (paper Section VI, Table 3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct McConfig {
    /// Number of trials.
    pub trials: usize,
    /// Random seed (each trial's streams derive from (seed, trial index)).
    pub seed: u64,
    /// Density dispersion: `ensemble`, `kl` or `none`.
    pub atmosphere: AtmosphereDispersion,
    /// Embedded perturbation ensembles pooled for `ensemble`.
    pub ensembles: Vec<String>,
    /// Embedded KL model for `kl`.
    pub kl_model: String,
    /// Entry flight-path angle, Gaussian 3σ, deg (0 disables).
    pub fpa_3sigma_deg: f64,
    /// Entry speed, Gaussian 3σ, m/s (0 disables).
    pub speed_3sigma_m_s: f64,
    /// Probe β, uniform ± this fraction of nominal (0 disables).
    pub beta_uniform_fraction: f64,
    /// Jettison speed, uniform ± this fraction of nominal (0 disables).
    pub vj_uniform_fraction: f64,
    /// Samples per run of the variance decomposition (0: off). Costs 12 × this many extra trials.
    pub decompose_trials: usize,
    /// Carrier recoil from unbalanced pairs (beyond the paper): each jettison changes the
    /// carrier's velocity by −m_p (V_j+ + V_j−)/m_c, felt by every later jettison.
    pub carrier_recoil: bool,
    /// Carrier mass with every probe aboard, before the first jettison, kg (at most 1e5 kg,
    /// 100 t: more than any Mars spacecraft).
    pub carrier_mass_kg: f64,
    /// Mass of one probe, kg (at most 1e5 kg).
    pub probe_mass_kg: f64,
}

impl Default for McConfig {
    fn default() -> Self {
        Self {
            trials: 5000,
            seed: 1,
            atmosphere: AtmosphereDispersion::Ensemble,
            ensembles: vec!["marsgram2010-mc200-lat00n".into()],
            kl_model: "marsgram2010-mc200-kl".into(),
            fpa_3sigma_deg: 0.2,
            speed_3sigma_m_s: 2.0,
            beta_uniform_fraction: 0.05,
            vj_uniform_fraction: 0.10,
            decompose_trials: 0,
            carrier_recoil: false,
            carrier_mass_kg: 3000.0,
            probe_mass_kg: 12.0,
        }
    }
}

/// The whole `target` scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct TargetScenario {
    /// Mars constants.
    pub mars: MarsConfig,
    /// Atmosphere.
    pub atmosphere: AtmosphereConfig,
    /// Central entry state.
    pub entry: EntryConfig,
    /// Probes.
    pub probe: VehicleConfig,
    /// Carrier.
    pub carrier: CarrierConfig,
    /// Integrator.
    pub integrator: IntegratorConfig,
    /// `target sweep`.
    pub sweep: SweepConfig,
    /// `target design`.
    pub design: DesignConfig,
    /// `target mc`.
    pub mc: McConfig,
}

/// Most physical constants, sizes and tolerances.
const POSITIVE: Rule = Rule::positive("finite and > 0");
/// Separation times before entry.
const DAYS: Rule = Rule::left_open(0.0, 100.0, "finite, within (0, 100] days");
/// Relative integration tolerances.
const RTOL: Rule = Rule::open(0.0, 1e-2, "finite, within (0, 1e-2)");
/// Uniform ± fractions of the Monte Carlo.
const FRACTION: Rule = Rule::right_open(0.0, 1.0, "finite, within [0, 1)");
/// Jettison speeds, cm/s: 100 m/s is a propulsive manoeuvre, not a jettison.
const JETTISON_CM_S: Rule = Rule::left_open(0.0, 10_000.0, "finite, within (0, 10000] cm/s");
/// Spacecraft masses: 100 t is more than any Mars spacecraft.
const MASS_KG: Rule = Rule::left_open(0.0, 1e5, "finite, within (0, 1e5] kg");
/// Most entries of a list of sweep values (each is a set of propagations; Table 1 has 8 and 5).
pub const MAX_LIST: usize = 1000;

impl Validate for TargetScenario {
    fn resolve_paths(&mut self, base: &std::path::Path) {
        resolve_path(&mut self.atmosphere.file, base);
    }

    fn validate(&self) -> Vec<Invalid> {
        Checks::collect(|c| {
            self.mars.validate_into(c.section("mars"));
            if self.atmosphere.model == AtmosphereModel::Exponential {
                self.atmosphere.validate_into(c.section("atmosphere"));
            }
            self.entry.validate_into(c.section("entry"));
            let k = &self.carrier;
            let carrier = VehicleConfig {
                beta_kg_m2: k.beta_kg_m2,
                lift_to_drag: k.lift_to_drag,
                bank_deg: k.bank_deg,
                // The carrier never flies to the surface in `target`: no heating input.
                nose_radius_m: PROBE_NOSE_RADIUS_M,
            };
            self.probe.validate_into(c.section("probe"));
            carrier.validate_into(c.section("carrier"));
            self.integrator.validate_into(c.section("integrator"));
            self.sweep.validate_into(c.section("sweep"));
            self.design.validate_into(c.section("design"));
            let model = self.atmosphere.model;
            self.mc.validate_into(c.section("mc"), model);
            let probes_mass = 2.0 * self.design.pairs.len() as f64 * self.mc.probe_mass_kg;
            if self.mc.carrier_recoil && self.mc.carrier_mass_kg <= probes_mass {
                c.push(
                    "mc.carrier_mass_kg",
                    format!("must exceed the mass of all probes ({probes_mass} kg) with carrier_recoil = true"),
                );
            }
        })
    }
}

impl MarsConfig {
    /// Positive μ and radius, a small J2, a non-zero rotation period.
    fn validate_into(&self, mut c: Checks) {
        check_field!(c, self.mu_m3_s2, POSITIVE);
        check_field!(c, self.radius_m, POSITIVE);
        check_field!(c, self.j2, Rule::open(-0.1, 0.1, "finite with |J2| < 0.1"));
        let period = self.rotation_period_days;
        let allowed = "finite and non-zero (negative = retrograde)";
        c.require("rotation_period_days", period, period != 0.0, allowed);
    }
}

impl AtmosphereConfig {
    /// The exponential model's constants: positive density and scale height, a finite
    /// reference altitude below the top.
    fn validate_into(&self, mut c: Checks) {
        check_field!(c, self.rho0_kg_m3, POSITIVE);
        check_field!(c, self.ref_altitude_m, Rule::FINITE);
        check_field!(c, self.scale_height_m, POSITIVE);
        let above_ref = Rule::above(self.ref_altitude_m, "finite and above ref_altitude_m");
        check_field!(c, self.top_altitude_m, above_ref);
    }
}

impl VehicleConfig {
    /// A positive ballistic coefficient, |L/D| < 5, a finite bank angle, a nose radius in
    /// (0, 10] m.
    fn validate_into(&self, mut c: Checks) {
        check_field!(c, self.beta_kg_m2, POSITIVE);
        let lift = Rule::open(-5.0, 5.0, "finite with |L/D| < 5");
        check_field!(c, self.lift_to_drag, lift);
        check_field!(c, self.bank_deg, Rule::FINITE);
        let nose = Rule::left_open(0.0, 10.0, "finite, within (0, 10] m");
        check_field!(c, self.nose_radius_m, nose);
    }
}

impl IntegratorConfig {
    /// Positive tolerances and steps, events to at most 1 ms, flights searched up to a year.
    fn validate_into(&self, mut c: Checks) {
        check_field!(c, self.rtol, RTOL);
        check_field!(c, self.atol_position_m, POSITIVE);
        check_field!(c, self.atol_velocity_m_s, POSITIVE);
        check_field!(c, self.max_step_s, POSITIVE);
        let allowed = "finite, within (0, 1e-3] (events to <= 1 ms)";
        let events = Rule::left_open(0.0, 1e-3, allowed);
        check_field!(c, self.event_time_tol_s, events);
        let flight = Rule::left_open(0.0, 365.0, "finite, within (0, 365] days");
        check_field!(c, self.max_flight_days, flight);
    }
}

impl SweepConfig {
    /// At least one sweep, at most [`MAX_LIST`] values each, jettison speeds up to 100 m/s,
    /// separations within (0, 100] days.
    fn validate_into(&self, mut c: Checks) {
        if self.speeds_cm_s.is_empty() && self.separations_days.is_empty() {
            let message = "speeds_cm_s and separations_days cannot both be empty";
            c.push("speeds_cm_s", message);
        }
        let lists = [
            ("speeds_cm_s", &self.speeds_cm_s, JETTISON_CM_S),
            ("separations_days", &self.separations_days, DAYS),
        ];
        for (name, values, rule) in lists {
            let n = values.len();
            c.require(name, n, n <= MAX_LIST, "a list of at most 1000 values");
            for (k, x) in values.iter().enumerate() {
                c.check(format!("{name}[{k}]"), *x, rule);
            }
        }
        check_field!(c, self.speeds_separation_days, DAYS);
        check_field!(c, self.separations_speed_cm_s, JETTISON_CM_S);
    }
}

impl PairConfig {
    /// An offset from the central site under 5000 km each way, a distinct CSV-safe name
    /// (`earlier`: the pairs before this one).
    fn validate_into(&self, mut c: Checks, earlier: &[PairConfig]) {
        let down = Rule::open(-5000.0, 5000.0, "finite, |d| < 5000 km");
        check_field!(c, self.downrange_km, down);
        let cross = Rule::open(-5000.0, 5000.0, "finite, |c| < 5000 km");
        check_field!(c, self.crossrange_km, cross);
        if self.downrange_km == 0.0 && self.crossrange_km == 0.0 {
            c.push("", "a pair needs a non-zero offset from the central site");
        }
        if self.name.trim().is_empty() || self.name.contains([',', '"']) {
            c.push("name", "must be non-empty, without commas or quotes");
        }
        if earlier.iter().any(|q| q.name == self.name) {
            c.push("name", format!("`{}` is used by another pair", self.name));
        }
    }
}

impl DemoConfig {
    /// Fig. 3: a separation time, a circle of (0, 30) deg, 1 to 3600 targets, 1 to 360 finite
    /// headings.
    fn validate_into(&self, mut c: Checks) {
        check_field!(c, self.separation_days, DAYS);
        let radius = Rule::open(0.0, 30.0, "finite, within (0, 30)");
        check_field!(c, self.radius_deg, radius);
        let targets = (1..=3600).contains(&self.targets);
        c.require("targets", self.targets, targets, "within [1, 3600]");
        if self.headings_deg.is_empty() {
            let message = "needs at least one entry heading (e.g. [90.0, 0.0])";
            c.push("headings_deg", message);
        }
        let n = self.headings_deg.len();
        let allowed = "a list of at most 360 headings";
        c.require("headings_deg", n, n <= 360, allowed);
        for (k, h) in self.headings_deg.iter().enumerate() {
            c.check(format!("headings_deg[{k}]"), *h, Rule::FINITE);
        }
    }
}

impl LinearityConfig {
    /// Fig. 4: a separation time, a positive step, at most 10000 steps up to 90 deg.
    fn validate_into(&self, mut c: Checks) {
        check_field!(c, self.separation_days, DAYS);
        check_field!(c, self.step_deg, POSITIVE);
        let (step, max) = (self.step_deg, self.max_offset_deg);
        let ok = max >= step && max <= 90.0 && max / step <= 10_000.0;
        let allowed = "finite, within [step_deg, 90] and at most 10000 steps";
        c.require("max_offset_deg", max, ok, allowed);
    }
}

impl DesignConfig {
    /// `target design` inputs: a jettison speed up to 100 m/s, positive steps and tolerances, a
    /// jettison bracket within (0, 100] days, 1 to 100 pairs, the Fig. 3 and Fig. 4 studies.
    fn validate_into(&self, mut c: Checks) {
        let jettison = Rule::left_open(0.0, 100.0, "finite, within (0, 100] m/s");
        check_field!(c, self.jettison_speed_m_s, jettison);
        let [lo, hi] = self.bracket_days;
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo && hi <= 100.0) {
            c.push(
                "bracket_days",
                format!("must be [lo, hi] days with 0 < lo < hi <= 100 (got [{lo}, {hi}])"),
            );
        }
        let n = self.curve_points;
        let points = (2..=10_000).contains(&n);
        c.require("curve_points", n, points, "within [2, 10000]");
        check_field!(c, self.root_tol_s, POSITIVE);
        let step = Rule::left_open(0.0, 0.1, "finite, within (0, 0.1]");
        check_field!(c, self.jacobian_step_m_s, step);
        check_field!(c, self.rtol, RTOL);
        check_field!(c, self.atol_position_m, POSITIVE);
        check_field!(c, self.atol_velocity_m_s, POSITIVE);
        check_field!(c, self.refine_tol_m, POSITIVE);
        let n = self.refine_max_iterations;
        let iterations = (1..=1000).contains(&n);
        c.require("refine_max_iterations", n, iterations, "within [1, 1000]");
        if self.pairs.is_empty() {
            c.push(
                "pairs",
                "needs at least one pair ([[design.pairs]] with name, downrange_km, crossrange_km)",
            );
        }
        let n = self.pairs.len();
        c.require("pairs", n, n <= 100, "a list of at most 100 pairs");
        for (k, p) in self.pairs.iter().enumerate() {
            p.validate_into(c.section(format!("pairs[{k}]")), &self.pairs[..k]);
        }
        self.demo.validate_into(c.section("demo"));
        self.linearity.validate_into(c.section("linearity"));
    }
}

impl McConfig {
    /// `target mc` inputs: trial counts, dispersions, the atmosphere dispersion's keys (a
    /// density dispersion needs the tabulated atmosphere `model`), masses up to 100 t.
    fn validate_into(&self, mut c: Checks, model: AtmosphereModel) {
        let trials = (1..=10_000_000).contains(&self.trials);
        c.require("trials", self.trials, trials, "within [1, 10000000]");
        let fpa = Rule::right_open(0.0, 10.0, "finite, within [0, 10)");
        check_field!(c, self.fpa_3sigma_deg, fpa);
        let speed = Rule::right_open(0.0, 1000.0, "finite, within [0, 1000)");
        check_field!(c, self.speed_3sigma_m_s, speed);
        check_field!(c, self.beta_uniform_fraction, FRACTION);
        check_field!(c, self.vj_uniform_fraction, FRACTION);
        let (kind, ensembles, kl_model) = (self.atmosphere, &self.ensembles, &self.kl_model);
        dispersion::validate_into(c.problems(), kind, ensembles, kl_model);
        if self.atmosphere != AtmosphereDispersion::None && model != AtmosphereModel::Table {
            c.push(
                "atmosphere",
                "density dispersions need a tabulated nominal atmosphere (atmosphere.model = \"table\"), or set mc.atmosphere = \"none\"",
            );
        }
        check_field!(c, self.probe_mass_kg, MASS_KG);
        check_field!(c, self.carrier_mass_kg, MASS_KG);
        let n = self.decompose_trials;
        c.require("decompose_trials", n, n <= 1_000_000, "at most 1000000");
    }
}

/// Finite-difference scheme for the Jacobian.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Differencing {
    /// (x(V + ΔV) − x(V))/ΔV: three perturbed propagations (the paper's Eq. 8).
    Forward,
    /// (x(V + ΔV) − x(V − ΔV))/(2ΔV): six perturbed propagations, second-order accurate.
    Central,
}

/// The dynamics building blocks a scenario describes.
#[derive(Debug)]
pub struct Models {
    /// Mars.
    pub body: Body,
    /// The atmosphere (shared: Monte Carlo trials without a density dispersion use it as is).
    pub atmosphere: std::sync::Arc<dyn Atmosphere>,
    /// The nominal density table, when the atmosphere is tabulated (dispersions scale it).
    pub nominal_table: Option<DensityTable>,
    /// Probe aerodynamics.
    pub probe: Vehicle,
    /// Probe stagnation-point heating (Sutton–Graves, Mars, the probe's nose radius).
    pub probe_heating: Heating,
    /// Back-propagation aerodynamics (`None`: vacuum).
    pub backprop: Option<Vehicle>,
    /// Entry state at t = 0.
    pub entry: PlanetRelative,
    /// Integrator tolerances.
    pub tolerances: Tolerances,
    /// Longest flight searched, s.
    pub max_flight_s: f64,
}

impl TargetScenario {
    /// Build the models (reads the atmosphere file if one is named; a relative path is taken
    /// from the working directory — scenario files have theirs made absolute on loading).
    pub fn models(&self) -> Result<Models, TargetError> {
        let body = Body {
            mu_m3_s2: self.mars.mu_m3_s2,
            radius_m: self.mars.radius_m,
            j2: self.mars.j2,
            rotation_period_s: self.mars.rotation_period_days * SECONDS_PER_DAY,
        };
        let a = &self.atmosphere;
        let policy = RangePolicy {
            above: a.above,
            below: a.below,
        };
        let (atmosphere, nominal_table): (std::sync::Arc<dyn Atmosphere>, _) = match a.model {
            AtmosphereModel::Table => {
                let table = match &a.file {
                    Some(path) => {
                        DensityTable::from_path(std::path::Path::new(path), a.format, policy)?
                    }
                    None => DensityTable::embedded(&a.table, policy)?,
                };
                (std::sync::Arc::new(table.clone()), Some(table))
            }
            AtmosphereModel::Exponential => (
                std::sync::Arc::new(Exponential::new(
                    a.rho0_kg_m3,
                    a.ref_altitude_m,
                    a.scale_height_m,
                    Some(a.top_altitude_m),
                )?),
                None,
            ),
        };
        let probe = self.probe.vehicle();
        let backprop = match self.carrier.backprop {
            Backprop::Probe => Some(probe),
            Backprop::Vacuum => None,
            Backprop::Own => Some(Vehicle {
                beta_kg_m2: self.carrier.beta_kg_m2,
                lift_to_drag: self.carrier.lift_to_drag,
                bank_rad: self.carrier.bank_deg.to_radians(),
            }),
        };
        Ok(Models {
            body,
            atmosphere,
            nominal_table,
            probe,
            probe_heating: Heating::mars(self.probe.nose_radius_m),
            backprop,
            entry: self.entry.state(),
            tolerances: self.integrator.tolerances(),
            max_flight_s: self.integrator.max_flight_days * SECONDS_PER_DAY,
        })
    }
}
