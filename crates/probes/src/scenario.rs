//! The `target` scenario: what the paper treats as inputs, with units in the key names.
//!
//! Defaults are Albert & Schaub's values (the embedded `cerberus-network` scenario spells them
//! all out). [`TargetScenario::models`] turns the scenario into the dynamics building blocks.

use marsnet_atmosphere::{
    AbovePolicy, Atmosphere, BelowPolicy, DensityTable, Exponential, RangePolicy, TableFormat,
};
use marsnet_dynamics::body::SECONDS_PER_DAY;
use marsnet_dynamics::entry::EntryInterface;
use marsnet_dynamics::trajectory::Tolerances;
use marsnet_dynamics::{Body, PlanetRelative, Vehicle};
use marsnet_scenario::{Invalid, Validate, check};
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
/// paper's defaults for the keys a scenario leaves out.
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
}

impl Default for VehicleConfig {
    fn default() -> Self {
        Self {
            beta_kg_m2: 10.0,
            lift_to_drag: 0.0,
            bank_deg: 0.0,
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
    /// Longest flight searched for impact or periapsis, days.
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
    /// Jettison speeds of the speed sweep, cm/s.
    pub speeds_cm_s: Vec<f64>,
    /// Separation time of the speed sweep, days before entry.
    pub speeds_separation_days: f64,
    /// Separation times of the time sweep, days before entry.
    pub separations_days: Vec<f64>,
    /// Jettison speed of the time sweep, cm/s.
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
    /// Entry headings of the demonstration carriers, deg (90 = due East, 0 = due North).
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
    /// The common jettison speed of every pair, m/s.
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
    /// The pairs (Table 2 inputs).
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
    /// Carrier mass with every probe aboard, before the first jettison, kg.
    pub carrier_mass_kg: f64,
    /// Mass of one probe, kg.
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

impl Validate for TargetScenario {
    fn resolve_paths(&mut self, base: &std::path::Path) {
        if let Some(f) = &self.atmosphere.file
            && std::path::Path::new(f).is_relative()
        {
            self.atmosphere.file = Some(base.join(f).display().to_string());
        }
    }

    fn validate(&self) -> Vec<Invalid> {
        let mut v = Vec::new();
        let m = &self.mars;
        check(
            &mut v,
            "mars.mu_m3_s2",
            m.mu_m3_s2,
            m.mu_m3_s2 > 0.0,
            "finite and > 0",
        );
        check(
            &mut v,
            "mars.radius_m",
            m.radius_m,
            m.radius_m > 0.0,
            "finite and > 0",
        );
        check(
            &mut v,
            "mars.j2",
            m.j2,
            m.j2.abs() < 0.1,
            "finite with |J2| < 0.1",
        );
        check(
            &mut v,
            "mars.rotation_period_days",
            m.rotation_period_days,
            m.rotation_period_days != 0.0,
            "finite and non-zero (negative = retrograde)",
        );
        let a = &self.atmosphere;
        if a.model == AtmosphereModel::Exponential {
            check(
                &mut v,
                "atmosphere.rho0_kg_m3",
                a.rho0_kg_m3,
                a.rho0_kg_m3 > 0.0,
                "finite and > 0",
            );
            check(
                &mut v,
                "atmosphere.ref_altitude_m",
                a.ref_altitude_m,
                true,
                "finite",
            );
            check(
                &mut v,
                "atmosphere.scale_height_m",
                a.scale_height_m,
                a.scale_height_m > 0.0,
                "finite and > 0",
            );
            check(
                &mut v,
                "atmosphere.top_altitude_m",
                a.top_altitude_m,
                a.top_altitude_m > a.ref_altitude_m,
                "finite and above ref_altitude_m",
            );
        }
        let e = &self.entry;
        check(
            &mut v,
            "entry.altitude_m",
            e.altitude_m,
            e.altitude_m > 0.0,
            "finite and > 0",
        );
        check(
            &mut v,
            "entry.lat_deg",
            e.lat_deg,
            e.lat_deg.abs() < 90.0,
            "finite, within (-90, 90)",
        );
        check(&mut v, "entry.lon_deg", e.lon_deg, true, "finite");
        check(
            &mut v,
            "entry.speed_m_s",
            e.speed_m_s,
            e.speed_m_s > 0.0,
            "finite and > 0",
        );
        check(
            &mut v,
            "entry.fpa_deg",
            e.fpa_deg,
            e.fpa_deg > -90.0 && e.fpa_deg < 0.0,
            "finite, within (-90, 0) (descending)",
        );
        check(&mut v, "entry.heading_deg", e.heading_deg, true, "finite");
        for (name, c) in [
            ("probe", &self.probe),
            (
                "carrier",
                &VehicleConfig {
                    beta_kg_m2: self.carrier.beta_kg_m2,
                    lift_to_drag: self.carrier.lift_to_drag,
                    bank_deg: self.carrier.bank_deg,
                },
            ),
        ] {
            check(
                &mut v,
                &format!("{name}.beta_kg_m2"),
                c.beta_kg_m2,
                c.beta_kg_m2 > 0.0,
                "finite and > 0",
            );
            check(
                &mut v,
                &format!("{name}.lift_to_drag"),
                c.lift_to_drag,
                c.lift_to_drag.abs() < 5.0,
                "finite with |L/D| < 5",
            );
            check(
                &mut v,
                &format!("{name}.bank_deg"),
                c.bank_deg,
                true,
                "finite",
            );
        }
        let i = &self.integrator;
        check(
            &mut v,
            "integrator.rtol",
            i.rtol,
            i.rtol > 0.0 && i.rtol < 1e-2,
            "finite, within (0, 1e-2)",
        );
        check(
            &mut v,
            "integrator.atol_position_m",
            i.atol_position_m,
            i.atol_position_m > 0.0,
            "finite and > 0",
        );
        check(
            &mut v,
            "integrator.atol_velocity_m_s",
            i.atol_velocity_m_s,
            i.atol_velocity_m_s > 0.0,
            "finite and > 0",
        );
        check(
            &mut v,
            "integrator.max_step_s",
            i.max_step_s,
            i.max_step_s > 0.0,
            "finite and > 0",
        );
        check(
            &mut v,
            "integrator.event_time_tol_s",
            i.event_time_tol_s,
            i.event_time_tol_s > 0.0 && i.event_time_tol_s <= 1e-3,
            "finite, within (0, 1e-3] (events to <= 1 ms)",
        );
        check(
            &mut v,
            "integrator.max_flight_days",
            i.max_flight_days,
            i.max_flight_days > 0.0,
            "finite and > 0",
        );
        let s = &self.sweep;
        if s.speeds_cm_s.is_empty() && s.separations_days.is_empty() {
            v.push(Invalid::new(
                "sweep.speeds_cm_s",
                "speeds_cm_s and separations_days cannot both be empty",
            ));
        }
        for (k, x) in s.speeds_cm_s.iter().enumerate() {
            check(
                &mut v,
                &format!("sweep.speeds_cm_s[{k}]"),
                *x,
                *x > 0.0,
                "finite and > 0",
            );
        }
        for (k, x) in s.separations_days.iter().enumerate() {
            check(
                &mut v,
                &format!("sweep.separations_days[{k}]"),
                *x,
                *x > 0.0 && *x <= 100.0,
                "finite, within (0, 100] days",
            );
        }
        check(
            &mut v,
            "sweep.speeds_separation_days",
            s.speeds_separation_days,
            s.speeds_separation_days > 0.0 && s.speeds_separation_days <= 100.0,
            "finite, within (0, 100] days",
        );
        check(
            &mut v,
            "sweep.separations_speed_cm_s",
            s.separations_speed_cm_s,
            s.separations_speed_cm_s > 0.0,
            "finite and > 0",
        );
        self.design.validate_into(&mut v);
        self.mc.validate_into(&mut v, self.atmosphere.model);
        let probes_mass = 2.0 * self.design.pairs.len() as f64 * self.mc.probe_mass_kg;
        if self.mc.carrier_recoil && self.mc.carrier_mass_kg <= probes_mass {
            v.push(Invalid::new(
                "mc.carrier_mass_kg",
                format!("must exceed the mass of all probes ({probes_mass} kg) with carrier_recoil = true"),
            ));
        }
        v
    }
}

impl DesignConfig {
    fn validate_into(&self, v: &mut Vec<Invalid>) {
        let d = self;
        check(
            v,
            "design.jettison_speed_m_s",
            d.jettison_speed_m_s,
            d.jettison_speed_m_s > 0.0,
            "finite and > 0",
        );
        let [lo, hi] = d.bracket_days;
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo && hi <= 100.0) {
            v.push(Invalid::new(
                "design.bracket_days",
                format!("must be [lo, hi] days with 0 < lo < hi <= 100 (got [{lo}, {hi}])"),
            ));
        }
        if d.curve_points < 2 || d.curve_points > 10_000 {
            v.push(Invalid::new(
                "design.curve_points",
                format!("must be within [2, 10000] (got {})", d.curve_points),
            ));
        }
        check(
            v,
            "design.root_tol_s",
            d.root_tol_s,
            d.root_tol_s > 0.0,
            "finite and > 0",
        );
        check(
            v,
            "design.jacobian_step_m_s",
            d.jacobian_step_m_s,
            d.jacobian_step_m_s > 0.0 && d.jacobian_step_m_s <= 0.1,
            "finite, within (0, 0.1]",
        );
        check(
            v,
            "design.rtol",
            d.rtol,
            d.rtol > 0.0 && d.rtol < 1e-2,
            "finite, within (0, 1e-2)",
        );
        check(
            v,
            "design.atol_position_m",
            d.atol_position_m,
            d.atol_position_m > 0.0,
            "finite and > 0",
        );
        check(
            v,
            "design.atol_velocity_m_s",
            d.atol_velocity_m_s,
            d.atol_velocity_m_s > 0.0,
            "finite and > 0",
        );
        check(
            v,
            "design.refine_tol_m",
            d.refine_tol_m,
            d.refine_tol_m > 0.0,
            "finite and > 0",
        );
        if d.refine_max_iterations == 0 || d.refine_max_iterations > 1000 {
            v.push(Invalid::new(
                "design.refine_max_iterations",
                format!("must be within [1, 1000] (got {})", d.refine_max_iterations),
            ));
        }
        if d.pairs.is_empty() {
            v.push(Invalid::new(
                "design.pairs",
                "needs at least one pair ([[design.pairs]] with name, downrange_km, crossrange_km)",
            ));
        }
        for (k, p) in d.pairs.iter().enumerate() {
            check(
                v,
                &format!("design.pairs[{k}].downrange_km"),
                p.downrange_km,
                p.downrange_km.abs() < 5000.0,
                "finite, |d| < 5000 km",
            );
            check(
                v,
                &format!("design.pairs[{k}].crossrange_km"),
                p.crossrange_km,
                p.crossrange_km.abs() < 5000.0,
                "finite, |c| < 5000 km",
            );
            if p.downrange_km == 0.0 && p.crossrange_km == 0.0 {
                v.push(Invalid::new(
                    format!("design.pairs[{k}]"),
                    "a pair needs a non-zero offset from the central site",
                ));
            }
            if p.name.trim().is_empty() || p.name.contains([',', '"']) {
                v.push(Invalid::new(
                    format!("design.pairs[{k}].name"),
                    "must be non-empty, without commas or quotes",
                ));
            }
            if d.pairs[..k].iter().any(|q| q.name == p.name) {
                v.push(Invalid::new(
                    format!("design.pairs[{k}].name"),
                    format!("`{}` is used by another pair", p.name),
                ));
            }
        }
        let dm = &d.demo;
        check(
            v,
            "design.demo.separation_days",
            dm.separation_days,
            dm.separation_days > 0.0 && dm.separation_days <= 100.0,
            "finite, within (0, 100] days",
        );
        check(
            v,
            "design.demo.radius_deg",
            dm.radius_deg,
            dm.radius_deg > 0.0 && dm.radius_deg < 30.0,
            "finite, within (0, 30)",
        );
        if dm.targets == 0 || dm.targets > 3600 {
            v.push(Invalid::new(
                "design.demo.targets",
                format!("must be within [1, 3600] (got {})", dm.targets),
            ));
        }
        if dm.headings_deg.is_empty() {
            v.push(Invalid::new(
                "design.demo.headings_deg",
                "needs at least one entry heading (e.g. [90.0, 0.0])",
            ));
        }
        for (k, h) in dm.headings_deg.iter().enumerate() {
            check(
                v,
                &format!("design.demo.headings_deg[{k}]"),
                *h,
                true,
                "finite",
            );
        }
        let l = &d.linearity;
        check(
            v,
            "design.linearity.separation_days",
            l.separation_days,
            l.separation_days > 0.0 && l.separation_days <= 100.0,
            "finite, within (0, 100] days",
        );
        check(
            v,
            "design.linearity.step_deg",
            l.step_deg,
            l.step_deg > 0.0,
            "finite and > 0",
        );
        check(
            v,
            "design.linearity.max_offset_deg",
            l.max_offset_deg,
            l.max_offset_deg >= l.step_deg
                && l.max_offset_deg <= 90.0
                && l.max_offset_deg / l.step_deg <= 10_000.0,
            "finite, within [step_deg, 90] and at most 10000 steps",
        );
    }
}

impl McConfig {
    fn validate_into(&self, v: &mut Vec<Invalid>, model: AtmosphereModel) {
        let m = self;
        if m.trials == 0 || m.trials > 10_000_000 {
            v.push(Invalid::new(
                "mc.trials",
                format!("must be within [1, 10000000] (got {})", m.trials),
            ));
        }
        check(
            v,
            "mc.fpa_3sigma_deg",
            m.fpa_3sigma_deg,
            (0.0..10.0).contains(&m.fpa_3sigma_deg),
            "finite, within [0, 10)",
        );
        check(
            v,
            "mc.speed_3sigma_m_s",
            m.speed_3sigma_m_s,
            (0.0..1000.0).contains(&m.speed_3sigma_m_s),
            "finite, within [0, 1000)",
        );
        check(
            v,
            "mc.beta_uniform_fraction",
            m.beta_uniform_fraction,
            (0.0..1.0).contains(&m.beta_uniform_fraction),
            "finite, within [0, 1)",
        );
        check(
            v,
            "mc.vj_uniform_fraction",
            m.vj_uniform_fraction,
            (0.0..1.0).contains(&m.vj_uniform_fraction),
            "finite, within [0, 1)",
        );
        marsnet_atmosphere::dispersion::validate_into(v, m.atmosphere, &m.ensembles, &m.kl_model);
        if m.atmosphere != AtmosphereDispersion::None && model != AtmosphereModel::Table {
            v.push(Invalid::new(
                "mc.atmosphere",
                "density dispersions need a tabulated nominal atmosphere (atmosphere.model = \"table\"), or set mc.atmosphere = \"none\"",
            ));
        }
        check(
            v,
            "mc.probe_mass_kg",
            m.probe_mass_kg,
            m.probe_mass_kg > 0.0,
            "finite and > 0",
        );
        check(
            v,
            "mc.carrier_mass_kg",
            m.carrier_mass_kg,
            m.carrier_mass_kg > 0.0,
            "finite and > 0",
        );
        if m.decompose_trials > 1_000_000 {
            v.push(Invalid::new(
                "mc.decompose_trials",
                format!("must be at most 1000000 (got {})", m.decompose_trials),
            ));
        }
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
            backprop,
            entry: self.entry.state(),
            tolerances: self.integrator.tolerances(),
            max_flight_s: self.integrator.max_flight_days * SECONDS_PER_DAY,
        })
    }
}
