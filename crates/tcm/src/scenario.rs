//! The `tcm` scenario: Raofi's Phoenix 2007 inputs, with units in the key names.
//!
//! Defaults are the PHX Open case (the embedded `phoenix-open` scenario spells them all out);
//! `phoenix-day16` and `phoenix-close` change the dates, the Table 4 injection ellipse and the
//! Table 5 bias. Sources per key are in the embedded TOML files.

use marsnet_dynamics::arrival::EpochMode;
use marsnet_dynamics::time::{SECONDS_PER_DAY, TimeError, parse_utc, tdb_seconds_j2000};
use marsnet_scenario::{Checks, Invalid, Rule, Validate, check_field, resolve_path};
use serde::{Deserialize, Serialize};

use crate::covariance::StateCovariance;
use crate::gates::GatesModel;

/// Which event `trajectory.arrival_utc` names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ArrivalEvent {
    /// Closest approach (periapsis of the Mars-centred hyperbola).
    Tca,
    /// Atmospheric entry (the entry radius on the inbound leg).
    Entry,
}

/// Lambert transfer type of the first guess (`type1`, `type2`).
pub use marsnet_dynamics::lambert::TransferType as Transfer;

/// Launch, arrival and the nominal's numerical set-up.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrajectoryConfig {
    /// Launch (injection, TIP) epoch, UTC.
    pub launch_utc: String,
    /// Arrival epoch, UTC: closest approach or entry (see `arrival_event`).
    pub arrival_utc: String,
    /// `tca` or `entry`.
    pub arrival_event: ArrivalEvent,
    /// `type1` or `type2`.
    pub transfer: Transfer,
    /// Start state distance from the Earth along the departure asymptote, km.
    pub start_distance_km: f64,
    /// B-plane evaluation epoch: this long before entry, h (after the last TCM).
    pub bplane_eval_before_entry_h: f64,
    /// Spacing of the tabulated ephemeris, h: in (0, 48], with at most
    /// [`MAX_EPHEMERIS_NODES`] nodes over [`TcmScenario::ephemeris_span_tdb_s`] (the design's
    /// run time grows with the node count, about 5 ms a node).
    pub ephemeris_step_h: f64,
    /// Convergence of the differential correction: B-plane miss, m (at most 10 km: a larger
    /// miss is not a converged nominal).
    pub tol_b_m: f64,
    /// Convergence of the differential correction: time miss, s (at most 60 s).
    pub tol_t_s: f64,
}

impl Default for TrajectoryConfig {
    fn default() -> Self {
        Self {
            launch_utc: "2007-08-03T00:00:00 UTC".into(),
            // Table 5: unbiased TCA = 05/29/08 04:05:52 ET − ΔTCA 75.6525 h
            // = 2008-05-26 00:26:43 ET (TDB) = 00:25:37.816 UTC (TDB − UTC = 65.184 s).
            arrival_utc: "2008-05-26T00:25:37.816 UTC".into(),
            arrival_event: ArrivalEvent::Tca,
            transfer: Transfer::Type2,
            start_distance_km: 1.0e6,
            bplane_eval_before_entry_h: 2.0,
            ephemeris_step_h: 12.0,
            tol_b_m: 10.0,
            tol_t_s: 0.01,
        }
    }
}

/// Where planetary states come from.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EphemerisConfig {
    /// A JPL SPK kernel (`.bsp`, e.g. DE421/DE440) read with `anise`; absent: the embedded
    /// VSOP87A. A relative path is taken from the scenario file's directory. Never downloaded.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spk_file: Option<String>,
}

/// Gravitational parameters and the Mars radius (spec "Constants").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ConstantsConfig {
    /// Sun, km³/s².
    pub mu_sun_km3_s2: f64,
    /// Earth, km³/s².
    pub mu_earth_km3_s2: f64,
    /// Mars system, km³/s².
    pub mu_mars_km3_s2: f64,
    /// Jupiter system, km³/s² (0 leaves Jupiter out).
    pub mu_jupiter_km3_s2: f64,
    /// Mars radius for the entry and impact radii, km.
    pub mars_radius_km: f64,
}

impl Default for ConstantsConfig {
    fn default() -> Self {
        Self {
            mu_sun_km3_s2: 1.327_124_400_18e11,
            mu_earth_km3_s2: marsnet_dynamics::arrival::approach::GM_EARTH_M3_S2 / 1e9,
            mu_mars_km3_s2: 42_828.37,
            mu_jupiter_km3_s2: marsnet_dynamics::arrival::approach::GM_JUPITER_SYSTEM_M3_S2 / 1e9,
            mars_radius_km: 3397.2,
        }
    }
}

/// The entry aimpoint (spec "B-plane").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AimpointConfig {
    /// Entry altitude above `mars_radius_km`, km (125 → r_E = 3522.2 km).
    pub entry_altitude_km: f64,
    /// Inertial entry flight-path angle, deg.
    pub entry_fpa_deg: f64,
    /// Half width of the entry corridor, deg (Table 11: −12.5 ± 0.27°).
    pub corridor_half_width_deg: f64,
    /// Impact-circle altitude, km (100 → r = 3497.2 km).
    pub impact_altitude_km: f64,
    /// B-plane angle of the aimpoint from T̂ toward R̂, deg (one of the three ways of fixing the
    /// angle, see [`AimpointConfig::angle`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bplane_angle_deg: Option<f64>,
    /// Latitude of the entry point (Mars mean equator of date), deg; the default way of fixing
    /// the angle ([`DEFAULT_ENTRY_LATITUDE_DEG`] when none of the three keys is given). A file
    /// without the key reads as `None` (so that `site` or `bplane_angle_deg` may replace it);
    /// [`AimpointConfig::default`] spells the default out, as the embedded PHX Open does.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub entry_latitude_deg: Option<f64>,
    /// The landing site the scenario's EDL vehicle (`[edl]`) must land on: the angle and the
    /// entry epoch (or the flight-path angle) are solved for it ([`crate::nominal`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub site: Option<SiteConfig>,
    /// With `site`: `free` (default; the entry epoch is solved, γ_E held at `entry_fpa_deg`)
    /// or `fixed` (the entry epoch of `trajectory.arrival_utc` held, γ_E solved).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub site_epoch: Option<EpochMode>,
    /// Which key fixes the angle when several are given: `entry-latitude`, `bplane-angle` or
    /// `site` (the others are then ignored, and the results name the mode). Absent: exactly
    /// one of the three keys may be given. `--set aimpoint.angle_from="site"` switches an
    /// embedded scenario (which gives `entry_latitude_deg`) to a landing site (D1 unless
    /// `aimpoint.site` is set too).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub angle_from: Option<AngleFrom>,
}

/// The key that fixes the aimpoint's B-plane angle (`aimpoint.angle_from`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AngleFrom {
    /// `entry_latitude_deg` (default 70°).
    EntryLatitude,
    /// `bplane_angle_deg` (must be given).
    BplaneAngle,
    /// `site` (default D1).
    Site,
}

/// The entry latitude of the aimpoint when no way of fixing its angle is given, deg (the D1
/// site's latitude, [`SiteConfig::default`]).
pub const DEFAULT_ENTRY_LATITUDE_DEG: f64 = 70.0;

impl Default for AimpointConfig {
    fn default() -> Self {
        Self {
            entry_altitude_km: 125.0,
            entry_fpa_deg: -12.5,
            corridor_half_width_deg: 0.27,
            impact_altitude_km: 100.0,
            bplane_angle_deg: None,
            entry_latitude_deg: Some(DEFAULT_ENTRY_LATITUDE_DEG),
            site: None,
            site_epoch: None,
            angle_from: None,
        }
    }
}

/// A landing site (planetocentric latitude, east longitude in the Mars IAU 2015 body-fixed
/// frame). Keys left out take Phoenix's D1 site, 70° N 230° E (Raofi 2007, "Landing Sites":
/// "landing sites D1 (70° N latitude at 230° E longitude)", the site every trajectory of the
/// paper is targeted to).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SiteConfig {
    /// Latitude, deg, in [-90, 90].
    pub lat_deg: f64,
    /// East longitude, deg, in [-360, 360].
    pub lon_deg: f64,
}

impl Default for SiteConfig {
    fn default() -> Self {
        Self {
            lat_deg: 70.0,
            lon_deg: 230.0,
        }
    }
}

/// How the aimpoint's B-plane angle is fixed (exactly one of the `[aimpoint]` keys).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AngleChoice {
    /// `bplane_angle_deg`, deg.
    Angle(f64),
    /// `entry_latitude_deg` (or its default), deg.
    EntryLatitude(f64),
    /// `site` with `site_epoch`.
    Site(SiteConfig, EpochMode),
}

impl AngleChoice {
    /// The mode's name in the results: `bplane-angle`, `entry-latitude` or `site`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Angle(_) => "bplane-angle",
            Self::EntryLatitude(_) => "entry-latitude",
            Self::Site(..) => "site",
        }
    }
}

impl AimpointConfig {
    /// The way the angle is fixed: the one key of `bplane_angle_deg`, `entry_latitude_deg`,
    /// `site` that is given, or the entry latitude [`DEFAULT_ENTRY_LATITUDE_DEG`] when none is
    /// (validation refuses more than one).
    pub fn angle(&self) -> AngleChoice {
        let epoch = self.site_epoch.unwrap_or(EpochMode::Free);
        let latitude = || {
            AngleChoice::EntryLatitude(
                self.entry_latitude_deg
                    .unwrap_or(DEFAULT_ENTRY_LATITUDE_DEG),
            )
        };
        match self.angle_from {
            Some(AngleFrom::Site) => {
                return AngleChoice::Site(self.site.unwrap_or_default(), epoch);
            }
            Some(AngleFrom::EntryLatitude) => return latitude(),
            Some(AngleFrom::BplaneAngle) => {
                if let Some(a) = self.bplane_angle_deg {
                    return AngleChoice::Angle(a);
                }
            }
            None => {}
        }
        match (self.bplane_angle_deg, self.site) {
            (Some(a), _) => AngleChoice::Angle(a),
            (None, Some(s)) => AngleChoice::Site(s, self.site_epoch.unwrap_or(EpochMode::Free)),
            (None, None) => AngleChoice::EntryLatitude(
                self.entry_latitude_deg
                    .unwrap_or(DEFAULT_ENTRY_LATITUDE_DEG),
            ),
        }
    }
}

/// The entry, descent and landing vehicle the aimpoint is flown to the surface with (the
/// `target` ballistic dynamics: J2 gravity, drag in an atmosphere co-rotating with Mars, impact
/// on the sphere of `constants.mars_radius_km`; Mars turns at the IAU 2015 rate and has the
/// scenario's μ). Values that are not in Raofi (2007) are STAND-INs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EdlConfig {
    /// Ballistic coefficient β = m/(C_D A), kg/m², in [1, 1000]. STAND-IN 68: Phoenix's public
    /// entry mass ~600 kg and 2.65 m aeroshell (A = 5.52 m²) with C_D ≈ 1.6.
    pub ballistic_coefficient_kg_m2: f64,
    /// Mars J2 (unnormalised, referred to `constants.mars_radius_km`), in [0, 0.01]. STAND-IN:
    /// the NASA/NSSDC fact sheet's 1960.45e-6.
    pub j2: f64,
    /// Density profile: an embedded table (`marsgram2010-nominal`: the Mars-GRAM 2010 nominal
    /// profile, a STAND-IN for the 70° N late-spring atmosphere of Phoenix's arrival).
    pub atmosphere: String,
    /// Longest flight from the entry interface, s, in [60, 7200].
    pub max_flight_s: f64,
}

impl Default for EdlConfig {
    fn default() -> Self {
        Self {
            ballistic_coefficient_kg_m2: 68.0,
            j2: marsnet_dynamics::mars::NSSDC_ORBITER.j2,
            atmosphere: marsnet_atmosphere::MARSGRAM2010_NOMINAL.to_string(),
            max_flight_s: 3600.0,
        }
    }
}

/// Launch-vehicle injection error (Table 4), default model of 20-tcm.md.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct InjectionConfig {
    /// 1σ B-plane ellipse semi-major axis, km (at most 5e6 km, about 10 × PHX's 562 070 km:
    /// beyond any launch vehicle's injection accuracy).
    pub smaa_km: f64,
    /// 1σ B-plane ellipse semi-minor axis, km.
    pub smia_km: f64,
    /// Orientation of the semi-major axis from T̂ toward R̂, deg.
    pub theta_deg: f64,
    /// Table 4's σ of the linearized flight time, days (for comparison only).
    pub reference_sigma_ltof_days: f64,
    /// 1σ velocity error along TCM-1's non-critical direction, m/s (at most 100 m/s, beyond
    /// any launch vehicle's injection error).
    pub noncritical_sigma_m_s: f64,
    /// Alternative: a 6 × 6 injection covariance (e.g. the launch provider's ICM) at the start
    /// state, RTN of the Earth-relative start state or EME2000. When given it replaces the
    /// ellipse model: the deviation at encounter is Φ(t_eval, t0) δx0, δx0 ~ N(0, P0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub covariance: Option<StateCovariance>,
    /// Probability of command shutdown of the upper stage, in [0.5, 1] (1: the ICM alone, the
    /// FOM's premise; PHX was loaded for 99.7 %). Below 1 a sample depletes with probability
    /// 1 − PCS and its injection falls short ([`crate::shutdown`], a stand-in model).
    pub pcs: f64,
    /// 1σ of the upper stage's ΔV capability, m/s, in [0, 200] (stand-in for the provider's
    /// deficit tables, [`crate::shutdown`]; 40 m/s, about 1 % of a second stage's ΔV, is a
    /// value for which the paper's two open statements on Table 9 hold — ΔV99 within 56 m/s at
    /// 99 % PCS, well above it at 95 % — not a fit to its withheld numbers).
    pub capability_sigma_m_s: f64,
    /// Perigee altitude of the injection, km, in [100, 2000] (the deficit is a perigee speed).
    pub perigee_altitude_km: f64,
}

impl Default for InjectionConfig {
    fn default() -> Self {
        Self {
            smaa_km: 562_070.0,
            smia_km: 84_970.0,
            theta_deg: 59.0,
            reference_sigma_ltof_days: 4.255,
            noncritical_sigma_m_s: 0.0,
            covariance: None,
            pcs: 1.0,
            capability_sigma_m_s: 40.0,
            perigee_altitude_km: 185.0,
        }
    }
}

/// The planetary-protection biased injection aimpoint (Table 5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BiasConfig {
    /// B·R, km.
    pub b_r_km: f64,
    /// B·T, km.
    pub b_t_km: f64,
    /// Closest-approach time relative to the unbiased trajectory, h (within ±720 h, 30 days;
    /// it pads the ephemeris span; PHX: 32.6 to 75.7 h).
    pub delta_tca_h: f64,
    /// Table 5's spacecraft impact probability (for comparison only).
    pub reference_impact_probability: f64,
    /// Aimpoint selection (the paper's method): impact probability of the contour searched.
    pub selection_probability: f64,
    /// Aimpoint selection: points on the contour (0 switches the search off).
    pub selection_points: usize,
    /// Statistical step of the selection: contour points around the least-deterministic-ΔV one
    /// whose total ΔV99 is computed by the Monte Carlo (0: off).
    pub selection_statistical_points: usize,
    /// Samples per candidate of the statistical step.
    pub selection_statistical_samples: usize,
}

impl Default for BiasConfig {
    fn default() -> Self {
        Self {
            b_r_km: -430_000.0,
            b_t_km: -74_400.0,
            delta_tca_h: 75.6525,
            reference_impact_probability: 0.7994e-4,
            selection_probability: 0.8e-4,
            selection_points: 360,
            selection_statistical_points: 0,
            selection_statistical_samples: 2000,
        }
    }
}

pub use marsnet_dynamics::arrival::nbody::Targets;

/// Orbit-determination knowledge error at a TCM, target space, 1σ (`Default`: no error; a
/// scenario's `[[tcm]]` table must give it, see [`TcmConfig::od`]).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OdConfig {
    /// σ B·R, km (at most 1e6 km, beyond Mars's sphere of influence: no knowledge; TCM-1:
    /// 6841 km).
    pub sigma_b_r_km: f64,
    /// σ B·T, km (at most 1e6 km).
    pub sigma_b_t_km: f64,
    /// Correlation of B·R and B·T.
    pub rho: f64,
    /// σ of the time target, s (at most 1e6 s, 11.6 days; TCM-1: 1965 s).
    pub sigma_ltof_s: f64,
    /// Alternative: a 6 × 6 state-knowledge covariance at the TCM epoch (RTN of the
    /// heliocentric state or EME2000), mapped to target space through M Φ(t_eval, t_k); when
    /// given it replaces the σ's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub covariance: Option<StateCovariance>,
}

/// One trajectory-correction maneuver of the schedule (`Default`: unnamed, untimed, three
/// targets, no OD error, Q(i+1) = 0; a scenario's `[[tcm]]` table must give `od`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TcmConfig {
    /// Name, e.g. `TCM-1`.
    pub name: String,
    /// Epoch relative to launch or entry: `L+10d`, `E-45d`, `E-14h` (units d, h, min, s).
    pub time: String,
    /// `three` (B·R, B·T, time), `two` (time free) or `entry` (γ_E held, B-plane angle, time).
    pub targets: Targets,
    /// OD knowledge error. Required in a `[[tcm]]` table (refused at `tcm[i].od` when left
    /// out, rather than flying the TCM with zero navigation error; every shipped scenario gives
    /// it, with Table 10's σ's); write the σ's as 0 for a TCM without one.
    #[serde(default = "OdConfig::not_given")]
    pub od: OdConfig,
    /// Q(i+1): probability that the next maneuver is not executed (Table 11).
    pub q_next: f64,
}

fn tcm(name: &str, time: &str, targets: Targets, od: [f64; 4], q_next: f64) -> TcmConfig {
    TcmConfig {
        name: name.into(),
        time: time.into(),
        targets,
        od: OdConfig {
            sigma_b_r_km: od[0],
            sigma_b_t_km: od[1],
            rho: od[2],
            sigma_ltof_s: od[3],
            covariance: None,
        },
        q_next,
    }
}

/// The Open schedule of Tables 6/10 with Table 10's σ's and Table 11's Q(i+1): B-plane/time
/// targets for TCM-1 and TCM-2, the entry conditions for the approach TCMs (20-tcm.md,
/// "Guidance at TCM-k").
pub fn default_schedule() -> Vec<TcmConfig> {
    vec![
        tcm(
            "TCM-1",
            "L+10d",
            Targets::Three,
            [6841.0, 3888.0, 0.887, 1965.0],
            3.51e-3,
        ),
        tcm(
            "TCM-2",
            "L+60d",
            Targets::Three,
            [4329.0, 1898.0, 0.765, 1177.0],
            1.34e-2,
        ),
        tcm(
            "TCM-3",
            "E-45d",
            Targets::Entry,
            [159.4, 171.0, -0.241, 45.70],
            2.08e-3,
        ),
        tcm(
            "TCM-4",
            "E-15d",
            Targets::Entry,
            [36.49, 36.71, -0.029, 10.74],
            6.94e-4,
        ),
        tcm(
            "TCM-5",
            "E-5d",
            Targets::Entry,
            [12.50, 12.66, 0.004, 3.676],
            3.06e-4,
        ),
        tcm(
            "TCM-6",
            "E-14h",
            Targets::Entry,
            [1.91, 2.00, -0.164, 0.606],
            1.0,
        ),
    ]
}

/// Monte Carlo and guidance settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct McConfig {
    /// Samples.
    pub samples: usize,
    /// Seed.
    pub seed: u64,
    /// TCM-1/TCM-2 joint optimization of |ΔV1| + |ΔV2|.
    pub joint_tcm12: bool,
    /// Add TCM-3 to the joint optimization (needs `joint_tcm12` and three TCMs): TCM-1 and
    /// TCM-2 minimize |ΔV1| + |ΔV2| + |ΔV3| with TCM-2's aimpoint at least
    /// `tcm2_radial_bias_km` radially away from Mars instead of exactly there
    /// ([`crate::joint3`]; Raofi's Close: "TCMs 1, 2, and 3 optimized together").
    pub joint_tcm3: bool,
    /// Radial (along B̂) bias of TCM-2's aimpoint, km (Close: 500). Within ±20 000 km, about
    /// 2.7 B-plane impact radii of Mars (7452 km for PHX Open): beyond that TCM-2 aims away
    /// from Mars rather than biasing the approach, and removing even 20 000 km at TCM-3
    /// (E−45 d) costs ~5 m/s.
    pub tcm2_radial_bias_km: f64,
    /// Commanded ΔV below this is not executed, m/s (at most 1 m/s: a larger threshold skips
    /// corrections the delivery needs; PHX 0.04 m/s).
    pub min_burn_m_s: f64,
    /// Table 11: Q at launch (probability that injection does not occur as planned).
    pub q_launch: f64,
    /// Table 11: Q after injection (probability that TCM-1 is not executed).
    pub q_injection: f64,
    /// The mission's ΔV allocation for the TCMs, m/s (Raofi Tables 7–8: 56 m/s for PHX):
    /// results give the probability that the total ΔV stays within it.
    pub dv_allocation_m_s: f64,
    /// A landing-site retargeting flown in every sample (`[mc.retarget]`; off when its `tcm`
    /// is empty).
    #[serde(skip_serializing_if = "McRetarget::is_off")]
    pub retarget: McRetarget,
}

/// The landing-site retargeting that `tcm mc` flies (Raofi Figs. 9–11): at TCM `tcm` the
/// aimpoint moves to the site (`lat_deg`, `lon_deg`) + (`delta_lat_deg`, `delta_lon_deg`),
/// where an absent `lat_deg`/`lon_deg` is the nominal's landing site. The deterministic ΔV is
/// [`crate::retarget::retarget`]'s (nonlinear); every sample flies it on top of its
/// statistical corrections ([`crate::chain`]).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct McRetarget {
    /// The TCM that retargets, by name (empty: no retargeting).
    pub tcm: String,
    /// New site latitude, deg, in [-90, 90] (absent: the nominal's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lat_deg: Option<f64>,
    /// New site east longitude, deg, in [-360, 360] (absent: the nominal's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lon_deg: Option<f64>,
    /// Added to the latitude, deg, in [-180, 180] (the sum must be a latitude).
    pub delta_lat_deg: f64,
    /// Added to the longitude, deg, in [-360, 360].
    pub delta_lon_deg: f64,
}

impl McRetarget {
    /// No retargeting (`tcm` empty).
    pub fn is_off(&self) -> bool {
        self.tcm.is_empty()
    }

    /// The new site, deg, from the nominal's landing site (`base_lat_deg`, `base_lon_deg`).
    pub fn site_deg(&self, base_lat_deg: f64, base_lon_deg: f64) -> (f64, f64) {
        (
            self.lat_deg.unwrap_or(base_lat_deg) + self.delta_lat_deg,
            self.lon_deg.unwrap_or(base_lon_deg) + self.delta_lon_deg,
        )
    }

    /// A TCM of the schedule (`names`), values in range; with both absolute keys, the site.
    fn validate_into(&self, mut c: Checks, names: &[&str]) {
        if self.is_off() {
            return;
        }
        if !names.contains(&self.tcm.as_str()) {
            let (allowed, got) = (names.join(", "), &self.tcm);
            let message =
                format!("must name a [[tcm]] ({allowed}), or be \"\" for none (got `{got}`)");
            c.push("tcm", message);
        }
        if let Some(lat) = self.lat_deg {
            c.check(
                "lat_deg",
                lat,
                Rule::closed(-90.0, 90.0, "between -90 and 90 deg"),
            );
        }
        if let Some(lon) = self.lon_deg {
            c.check(
                "lon_deg",
                lon,
                Rule::closed(-360.0, 360.0, "between -360 and 360 deg"),
            );
        }
        check_field!(
            c,
            self.delta_lat_deg,
            Rule::closed(-180.0, 180.0, "between -180 and 180 deg")
        );
        check_field!(
            c,
            self.delta_lon_deg,
            Rule::closed(-360.0, 360.0, "between -360 and 360 deg")
        );
        if let Some(lat) = self.lat_deg {
            let sum = lat + self.delta_lat_deg;
            let ok = (-90.0..=90.0).contains(&sum);
            c.require(
                "delta_lat_deg",
                self.delta_lat_deg,
                ok,
                "lat_deg + delta_lat_deg within [-90, 90]",
            );
        }
    }
}

impl Default for McConfig {
    fn default() -> Self {
        Self {
            samples: 5000,
            seed: 2007,
            joint_tcm12: true,
            joint_tcm3: false,
            tcm2_radial_bias_km: 0.0,
            min_burn_m_s: 0.04,
            q_launch: 1.34e-6,
            q_injection: 7.03e-4,
            dv_allocation_m_s: 56.0,
            retarget: McRetarget::default(),
        }
    }
}

/// The whole `tcm` scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TcmScenario {
    /// Dates and set-up of the nominal.
    pub trajectory: TrajectoryConfig,
    /// Ephemeris source.
    pub ephemeris: EphemerisConfig,
    /// Constants.
    pub constants: ConstantsConfig,
    /// Entry aimpoint.
    pub aimpoint: AimpointConfig,
    /// Injection error.
    pub injection: InjectionConfig,
    /// Planetary-protection bias.
    pub bias: BiasConfig,
    /// TCM schedule (TOML `[[tcm]]` tables).
    #[serde(rename = "tcm")]
    pub tcms: Vec<TcmConfig>,
    /// Gates execution errors (Table 2).
    pub gates: GatesModel,
    /// Monte Carlo.
    pub mc: McConfig,
    /// The EDL vehicle (absent: [`EdlConfig::default`], see [`TcmScenario::edl`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub edl: Option<EdlConfig>,
    /// Landing-site retargeting cases (TOML `[[retarget]]` tables; [`crate::retarget`]).
    #[serde(rename = "retarget", skip_serializing_if = "Vec::is_empty")]
    pub retargets: Vec<RetargetConfig>,
    /// The ΔV budget's line items (`tcm budget`, [`crate::budget`]; Raofi Table 7).
    #[serde(skip_serializing_if = "BudgetConfig::is_default")]
    pub budget: BudgetConfig,
}

/// Most trajectories in one `tcm budget`.
pub const MAX_BUDGET_TRAJECTORIES: usize = 12;

/// The line items of the mission ΔV budget (Raofi Table 7) that `tcm budget` adds to each
/// trajectory's ΔV99 ([`crate::budget`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BudgetConfig {
    /// The trajectories (columns): embedded `tcm` scenarios by name or scenario files (relative
    /// to this file); empty: this scenario alone.
    pub trajectories: Vec<String>,
    /// The landing-site retargeting within the selected region (the "TCM-1 Landing Site
    /// Retargeting" line): flown in every sample of its run; `tcm` a TCM's name, `first` or
    /// `last` of the schedule, or empty to leave the line out. Default: the first TCM, +3.5°
    /// latitude and +10° longitude (the corner of the paper's ±3.5°, ±10° region).
    pub retarget: McRetarget,
    /// The TCM whose delay is budgeted (the "TCM-6 delayed to E−6 h" line): a name, `first`,
    /// `last` (default) or empty for none.
    pub delayed_tcm: String,
    /// Its delayed time (a TCM time, e.g. `E-6h`).
    pub delayed_time: String,
    /// The mission design margin line, m/s, in [0, 1000] (Phoenix: 0, none maintained).
    pub design_margin_m_s: f64,
}

impl Default for BudgetConfig {
    fn default() -> Self {
        Self {
            trajectories: Vec::new(),
            retarget: McRetarget {
                tcm: "first".into(),
                lat_deg: None,
                lon_deg: None,
                delta_lat_deg: 3.5,
                delta_lon_deg: 10.0,
            },
            delayed_tcm: "last".into(),
            delayed_time: "E-6h".into(),
            design_margin_m_s: 0.0,
        }
    }
}

impl BudgetConfig {
    /// The defaults (left out of a resolved scenario).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// The TCM name `word` stands for in `tcms`: `first`/`last` of the schedule, else itself.
    pub fn tcm_name(word: &str, tcms: &[TcmConfig]) -> String {
        let pick = match word {
            "first" => tcms.first(),
            "last" => tcms.last(),
            _ => None,
        };
        pick.map_or_else(|| word.to_string(), |t| t.name.clone())
    }

    /// At most [`MAX_BUDGET_TRAJECTORIES`] non-empty trajectory names; the retargeting and the
    /// delayed TCM valid for `names` (this scenario's schedule; another trajectory's is
    /// checked when it is loaded), a delayed time that parses, a margin from 0 to 1000 m/s.
    fn validate_into(&self, mut c: Checks, names: &[&str]) {
        let n = self.trajectories.len();
        let allowed = "at most 12 trajectories";
        c.require("trajectories", n, n <= MAX_BUDGET_TRAJECTORIES, allowed);
        for (k, t) in self.trajectories.iter().enumerate() {
            if t.trim().is_empty() {
                c.push(
                    format!("trajectories[{k}]"),
                    "must name an embedded tcm scenario or a scenario file (got an empty string)",
                );
            }
        }
        if self.trajectories.is_empty() {
            let mut with_words = names.to_vec();
            with_words.extend(["first", "last"]);
            self.retarget
                .validate_into(c.section("retarget"), &with_words);
            let t = self.delayed_tcm.as_str();
            if !t.is_empty() && !with_words.contains(&t) {
                let message = format!(
                    "must name a [[tcm]] ({}), `first`, `last`, or be \"\" for none (got `{t}`)",
                    names.join(", ")
                );
                c.push("delayed_tcm", message);
            }
        }
        if !self.delayed_tcm.is_empty()
            && let Err(e) = RelativeTime::parse(&self.delayed_time)
        {
            c.push("delayed_time", e.to_string());
        }
        let margin = Rule::closed(0.0, 1000.0, "between 0 and 1000 m/s");
        check_field!(c, self.design_margin_m_s, margin);
    }
}

/// One retargeting case: the deterministic ΔV at a TCM that moves the aimpoint from the
/// nominal's landing site to another.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RetargetConfig {
    /// The TCM of the schedule, by name (e.g. `TCM-3`).
    pub tcm: String,
    /// New site latitude, deg, in [-90, 90].
    pub lat_deg: f64,
    /// New site east longitude, deg, in [-360, 360].
    pub lon_deg: f64,
}

impl Default for RetargetConfig {
    fn default() -> Self {
        let site = SiteConfig::default();
        Self {
            tcm: String::new(),
            lat_deg: site.lat_deg,
            lon_deg: site.lon_deg,
        }
    }
}

impl TcmScenario {
    /// The EDL vehicle: `[edl]`, or its defaults when the section is absent.
    pub fn edl(&self) -> EdlConfig {
        self.edl.clone().unwrap_or_default()
    }
}

impl Default for TcmScenario {
    fn default() -> Self {
        Self {
            trajectory: TrajectoryConfig::default(),
            ephemeris: EphemerisConfig::default(),
            constants: ConstantsConfig::default(),
            aimpoint: AimpointConfig::default(),
            injection: InjectionConfig::default(),
            bias: BiasConfig::default(),
            tcms: default_schedule(),
            gates: GatesModel::default(),
            mc: McConfig::default(),
            edl: None,
            retargets: Vec::new(),
            budget: BudgetConfig::default(),
        }
    }
}

/// A TCM `time` that is not of the form `L+10d`, `E-45d`, `E-14h`, `E-30min`, `L+600s`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{input}` is not a TCM time like L+10d, E-45d, E-14h, E-30min, L+600s")]
pub struct TcmTimeError {
    /// The string as given.
    pub input: String,
}

/// Column prefix of a TCM name: its lower-case letters and digits (`TCM-6X` → `tcm6x`); names
/// the TCM's columns in samples.csv and its MCAP topic and plot files, so the scenario requires
/// it distinct per TCM.
pub fn column_prefix(name: &str) -> String {
    marsnet_output::names::name_key(name)
}

/// A TCM epoch relative to launch or entry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RelativeTime {
    /// Seconds after launch.
    Launch(f64),
    /// Seconds relative to entry (negative before).
    Entry(f64),
}

impl RelativeTime {
    /// Parse `L+10d`, `E-45d`, `E-14h`, `E-30min`, `L+3600s`.
    ///
    /// # Errors
    /// [`TcmTimeError`] for anything else.
    pub fn parse(s: &str) -> Result<Self, TcmTimeError> {
        let bad = || TcmTimeError {
            input: s.to_string(),
        };
        let t = s.trim();
        let mut chars = t.chars();
        let anchor = chars.next().ok_or_else(bad)?;
        let rest = chars.as_str().trim();
        let (sign, rest) = match rest.chars().next() {
            Some('+') => (1.0, &rest[1..]),
            Some('-') => (-1.0, &rest[1..]),
            _ => return Err(bad()),
        };
        let split = rest
            .find(|c: char| c.is_ascii_alphabetic())
            .ok_or_else(bad)?;
        let (num, unit) = rest.split_at(split);
        let value: f64 = num.trim().parse().map_err(|_| bad())?;
        let scale = match unit.trim() {
            "d" => SECONDS_PER_DAY,
            "h" => 3600.0,
            "min" => 60.0,
            "s" => 1.0,
            _ => return Err(bad()),
        };
        if !value.is_finite() {
            return Err(bad());
        }
        let dt = sign * value * scale;
        match anchor {
            'L' | 'l' => Ok(Self::Launch(dt)),
            'E' | 'e' => Ok(Self::Entry(dt)),
            _ => Err(bad()),
        }
    }

    /// The epoch, TDB s past J2000, given the launch and entry epochs.
    pub fn resolve(self, launch_tdb_s: f64, entry_tdb_s: f64) -> f64 {
        match self {
            Self::Launch(dt) => launch_tdb_s + dt,
            Self::Entry(dt) => entry_tdb_s + dt,
        }
    }
}

impl TcmScenario {
    /// The span of the tabulated ephemeris given the launch and arrival epochs (TDB s past
    /// J2000): launch − pad to arrival + pad, the pad being 3 days + |`bias.delta_tca_h`|.
    pub fn ephemeris_span_tdb_s(&self, launch_tdb_s: f64, arrival_tdb_s: f64) -> (f64, f64) {
        let pad = 3.0 * SECONDS_PER_DAY + self.bias.delta_tca_h.abs() * 3600.0;
        (launch_tdb_s - pad, arrival_tdb_s + pad)
    }

    /// The launch epoch, TDB s past J2000.
    ///
    /// # Errors
    /// [`TimeError`] when `trajectory.launch_utc` is not a UTC epoch.
    pub fn launch_tdb_s(&self) -> Result<f64, TimeError> {
        parse_utc(&self.trajectory.launch_utc).map(tdb_seconds_j2000)
    }

    /// The arrival epoch (TCA or entry, per `arrival_event`), TDB s past J2000.
    ///
    /// # Errors
    /// [`TimeError`] when `trajectory.arrival_utc` is not a UTC epoch.
    pub fn arrival_tdb_s(&self) -> Result<f64, TimeError> {
        parse_utc(&self.trajectory.arrival_utc).map(tdb_seconds_j2000)
    }
}

/// Most nodes of the tabulated ephemeris (the design's run time grows with the node count,
/// about 5 ms a node: 20 000 nodes take ~100 s; PHX at 12 h: ~600).
pub const MAX_EPHEMERIS_NODES: f64 = 20_000.0;

/// Most TCMs of a schedule (each adds its K matrix, state-transition maps and Monte Carlo
/// steps; PHX: 6).
pub const MAX_TCMS: usize = 100;

/// Most `[[retarget]]` cases (each a nonlinear retargeting, ~0.1 s).
pub const MAX_RETARGETS: usize = 50;

/// Sizes, tolerances and σ's that must be positive.
const POSITIVE: Rule = Rule::positive("> 0");
/// σ's and values that may be zero.
const NON_NEGATIVE: Rule = Rule::non_negative(">= 0");
/// Probabilities.
const PROBABILITY: Rule = Rule::closed(0.0, 1.0, "between 0 and 1");
/// Angles in the B-plane.
const ANGLE: Rule = Rule::closed(-360.0, 360.0, "between -360 and 360 deg");
/// Ephemeris table steps.
const EPHEMERIS_STEP: Rule = Rule::left_open(0.0, 48.0, "> 0 and <= 48 h");

impl TrajectoryConfig {
    /// The numerical set-up: a start distance from 1e4 to 5e7 km, the B-plane evaluation
    /// 0.05 to 240 h before entry, an ephemeris step up to 48 h, convergence to at most 10 km
    /// and 60 s.
    fn validate_into(&self, mut c: Checks) {
        let allowed =
            "from 1e4 to 5e7 km (outside the Earth's sphere of influence, ~9.2e5 km, is best)";
        check_field!(c, self.start_distance_km, Rule::closed(1e4, 5e7, allowed));
        let eval = Rule::left_open(0.05, 240.0, "from 0.05 to 240 h");
        check_field!(c, self.bplane_eval_before_entry_h, eval);
        check_field!(c, self.ephemeris_step_h, EPHEMERIS_STEP);
        let miss = Rule::left_open(0.0, 10_000.0, "> 0 and <= 10000 m");
        check_field!(c, self.tol_b_m, miss);
        let time_miss = Rule::left_open(0.0, 60.0, "> 0 and <= 60 s");
        check_field!(c, self.tol_t_s, time_miss);
    }
}

impl ConstantsConfig {
    /// Positive gravitational parameters and radius (Jupiter's may be 0).
    fn validate_into(&self, mut c: Checks) {
        check_field!(c, self.mu_sun_km3_s2, POSITIVE);
        check_field!(c, self.mu_earth_km3_s2, POSITIVE);
        check_field!(c, self.mu_mars_km3_s2, POSITIVE);
        check_field!(c, self.mars_radius_km, POSITIVE);
        let jupiter = Rule::non_negative(">= 0 (0 leaves Jupiter out)");
        check_field!(c, self.mu_jupiter_km3_s2, jupiter);
    }
}

impl AimpointConfig {
    /// Entry above the impact circle and below 2000 km, descending, latitude in (-90, 90).
    fn validate_into(&self, mut c: Checks) {
        let allowed = "above aimpoint.impact_altitude_km and below 2000 km";
        let entry = Rule::open(self.impact_altitude_km, 2000.0, allowed);
        check_field!(c, self.entry_altitude_km, entry);
        check_field!(c, self.impact_altitude_km, NON_NEGATIVE);
        let allowed = "between -89 and 0 deg (entry is descending)";
        check_field!(c, self.entry_fpa_deg, Rule::open(-89.0, 0.0, allowed));
        check_field!(c, self.corridor_half_width_deg, POSITIVE);
        if let Some(latitude) = self.entry_latitude_deg {
            let rule = Rule::open(-90.0, 90.0, "between -90 and 90 deg");
            c.check("entry_latitude_deg", latitude, rule);
        }
        if let Some(angle) = self.bplane_angle_deg {
            c.check("bplane_angle_deg", angle, ANGLE);
        }
        if let Some(site) = &self.site {
            site.validate_into(c.section("site"));
        }
        let given: Vec<&str> = [
            ("bplane_angle_deg", self.bplane_angle_deg.is_some()),
            ("entry_latitude_deg", self.entry_latitude_deg.is_some()),
            ("site", self.site.is_some()),
        ]
        .into_iter()
        .filter_map(|(k, on)| on.then_some(k))
        .collect();
        if self.angle_from == Some(AngleFrom::BplaneAngle) && self.bplane_angle_deg.is_none() {
            c.push(
                "angle_from",
                "is \"bplane-angle\" but aimpoint.bplane_angle_deg is not given",
            );
        }
        if given.len() > 1 && self.angle_from.is_none() {
            c.push(
                given[1],
                format!(
                    "fixes the B-plane angle like aimpoint.{}: give exactly one of aimpoint.entry_latitude_deg, aimpoint.bplane_angle_deg, aimpoint.site, or say which with aimpoint.angle_from (got {})",
                    given[0],
                    given
                        .iter()
                        .map(|k| format!("aimpoint.{k}"))
                        .collect::<Vec<_>>()
                        .join(" and ")
                ),
            );
        }
        let site_mode = self.site.is_some() || self.angle_from == Some(AngleFrom::Site);
        if self.site_epoch.is_some() && !site_mode {
            c.push(
                "site_epoch",
                "applies to a landing-site aimpoint only: give aimpoint.site too, or leave site_epoch out",
            );
        }
    }
}

impl SiteConfig {
    /// Latitude in [-90, 90], longitude in [-360, 360] deg.
    fn validate_into(&self, mut c: Checks) {
        let latitude = Rule::closed(-90.0, 90.0, "between -90 and 90 deg");
        check_field!(c, self.lat_deg, latitude);
        let longitude = Rule::closed(-360.0, 360.0, "between -360 and 360 deg (east)");
        check_field!(c, self.lon_deg, longitude);
    }
}

impl EdlConfig {
    /// β in [1, 1000] kg/m², J2 in [0, 0.01], an embedded atmosphere, a flight of 60 to 7200 s.
    fn validate_into(&self, mut c: Checks) {
        let beta = Rule::closed(
            1.0,
            1000.0,
            "between 1 and 1000 kg/m2 (Mars entry vehicles: about 20 to 150)",
        );
        check_field!(c, self.ballistic_coefficient_kg_m2, beta);
        check_field!(c, self.j2, Rule::closed(0.0, 0.01, "between 0 and 0.01"));
        let names = marsnet_atmosphere::embedded_names();
        let known = names.contains(&self.atmosphere.as_str());
        if !known {
            let allowed = names.join(", ");
            let got = &self.atmosphere;
            c.push(
                "atmosphere",
                format!("must be an embedded table: {allowed} (got `{got}`)"),
            );
        }
        let flight = Rule::closed(60.0, 7200.0, "between 60 and 7200 s");
        check_field!(c, self.max_flight_s, flight);
    }
}

impl RetargetConfig {
    /// A TCM of the schedule (`names`), a site in range.
    fn validate_into(&self, mut c: Checks, names: &[&str]) {
        let known = names.contains(&self.tcm.as_str());
        if !known {
            let (allowed, got) = (names.join(", "), &self.tcm);
            c.push(
                "tcm",
                format!("must name a [[tcm]] ({allowed}) (got `{got}`)"),
            );
        }
        SiteConfig {
            lat_deg: self.lat_deg,
            lon_deg: self.lon_deg,
        }
        .validate_into(c);
    }
}

impl InjectionConfig {
    /// A 1σ ellipse up to 5e6 km with SMIA <= SMAA, a valid covariance when given, σ's >= 0
    /// (the non-critical one at most 100 m/s), PCS in [0.5, 1], σ_C up to 200 m/s, perigee
    /// altitude 100 to 2000 km.
    fn validate_into(&self, mut c: Checks) {
        let smaa = Rule::left_open(0.0, 5e6, "> 0 and <= 5e6 km");
        check_field!(c, self.smaa_km, smaa);
        let smia = Rule::left_open(0.0, self.smaa_km, "> 0 and <= injection.smaa_km");
        check_field!(c, self.smia_km, smia);
        check_field!(c, self.theta_deg, ANGLE);
        let velocity = Rule::closed(0.0, 100.0, "between 0 and 100 m/s");
        check_field!(c, self.noncritical_sigma_m_s, velocity);
        if let Some(covariance) = &self.covariance {
            let key = c.key("covariance");
            covariance.validate(&key, c.problems());
        }
        check_field!(c, self.reference_sigma_ltof_days, NON_NEGATIVE);
        check_field!(c, self.pcs, Rule::closed(0.5, 1.0, "between 0.5 and 1"));
        let sigma = Rule::closed(0.0, 200.0, "between 0 and 200 m/s");
        check_field!(c, self.capability_sigma_m_s, sigma);
        let altitude = Rule::closed(100.0, 2000.0, "between 100 and 2000 km");
        check_field!(c, self.perigee_altitude_km, altitude);
    }
}

impl BiasConfig {
    /// A finite aimpoint, a TCA shift within 30 days; the selection's probability in (0, 0.5),
    /// 0 or 2 to 3600 contour
    /// points, at most that many statistical points with 100 to 100000 samples each.
    fn validate_into(&self, mut c: Checks) {
        check_field!(c, self.b_r_km, Rule::FINITE);
        check_field!(c, self.b_t_km, Rule::FINITE);
        let shift = Rule::closed(-720.0, 720.0, "between -720 and 720 h (30 days)");
        check_field!(c, self.delta_tca_h, shift);
        let allowed = "between 0 and 0.5 (exclusive)";
        check_field!(c, self.selection_probability, Rule::open(0.0, 0.5, allowed));
        let (points, n) = (self.selection_points, self.selection_statistical_points);
        let allowed = format!("at most bias.selection_points ({points})");
        c.require("selection_statistical_points", n, n <= points, &allowed);
        let samples = self.selection_statistical_samples;
        let ok = n == 0 || (100..=100_000).contains(&samples);
        let allowed = "from 100 to 100000";
        c.require("selection_statistical_samples", samples, ok, allowed);
        let contour = points != 1 && points <= 3600;
        c.require("selection_points", points, contour, "0 (off) or 2 to 3600");
        check_field!(c, self.reference_impact_probability, PROBABILITY);
    }
}

impl OdConfig {
    /// What a `[[tcm]]` table without `od` reads as: NaN σ's and no covariance, which
    /// validation reports as the missing key (see [`OdConfig::is_given`]).
    fn not_given() -> Self {
        Self {
            sigma_b_r_km: f64::NAN,
            sigma_b_t_km: f64::NAN,
            rho: f64::NAN,
            sigma_ltof_s: f64::NAN,
            covariance: None,
        }
    }

    /// Whether this is not [`OdConfig::not_given`].
    fn is_given(&self) -> bool {
        let sigmas = [
            self.sigma_b_r_km,
            self.sigma_b_t_km,
            self.rho,
            self.sigma_ltof_s,
        ];
        self.covariance.is_some() || !sigmas.iter().all(|v| v.is_nan())
    }

    /// Given; σ's from 0 to 1e6 (km, s), a correlation in (-1, 1).
    fn validate_into(&self, mut c: Checks) {
        if !self.is_given() {
            c.push(
                "",
                "is required: the TCM's orbit-determination knowledge error, e.g. od = { sigma_b_r_km = 1.91, sigma_b_t_km = 2.0, rho = -0.164, sigma_ltof_s = 0.606 } (write the sigmas as 0 for none)",
            );
            return;
        }
        let km = Rule::closed(0.0, 1e6, "between 0 and 1e6 km");
        check_field!(c, self.sigma_b_r_km, km);
        check_field!(c, self.sigma_b_t_km, km);
        let correlation = Rule::open(-1.0, 1.0, "between -1 and 1 (exclusive)");
        check_field!(c, self.rho, correlation);
        let s = Rule::closed(0.0, 1e6, "between 0 and 1e6 s");
        check_field!(c, self.sigma_ltof_s, s);
    }
}

impl TcmConfig {
    /// A name; a time that parses and, given the launch and arrival `epochs` (TDB s), falls
    /// after launch, before the B-plane evaluation `eval_before_entry_h` before arrival and
    /// after the `previous` TCM's (updated); the OD σ's; Q(i+1) in [0, 1].
    fn validate_into(
        &self,
        mut c: Checks,
        epochs: Option<(f64, f64)>,
        eval_before_entry_h: f64,
        previous: &mut Option<f64>,
    ) {
        if self.name.trim().is_empty() {
            c.push("name", "must not be empty");
        }
        match (RelativeTime::parse(&self.time), epochs) {
            (Err(e), _) => c.push("time", e.to_string()),
            (Ok(rt), Some((l, a))) => {
                // Entry is within minutes of TCA; order is checked on the arrival epoch.
                let t = rt.resolve(l, a);
                let eval = a - t_h(eval_before_entry_h);
                if t <= l || t >= eval {
                    c.push(
                        "time",
                        format!(
                            "`{}` must fall after launch and before the B-plane evaluation epoch (entry - {} h)",
                            self.time, eval_before_entry_h
                        ),
                    );
                }
                if previous.is_some_and(|p| t <= p) {
                    let message = format!("`{}` must be later than the previous TCM", self.time);
                    c.push("time", message);
                }
                *previous = Some(t);
            }
            _ => {}
        }
        self.od.validate_into(c.section("od"));
        check_field!(c, self.q_next, PROBABILITY);
    }
}

impl McConfig {
    /// 2 to 10000000 samples, a TCM-2 bias within 20000 km, a minimum burn from 0 to 1 m/s,
    /// probabilities, an allocation from 0 to 10000 m/s.
    fn validate_into(&self, mut c: Checks) {
        let samples = (2..=10_000_000).contains(&self.samples);
        c.require("samples", self.samples, samples, "from 2 to 10000000");
        let bias = Rule::closed(-20_000.0, 20_000.0, "between -20000 and 20000 km");
        check_field!(c, self.tcm2_radial_bias_km, bias);
        let burn = Rule::closed(0.0, 1.0, "between 0 and 1 m/s");
        check_field!(c, self.min_burn_m_s, burn);
        check_field!(c, self.q_launch, PROBABILITY);
        check_field!(c, self.q_injection, PROBABILITY);
        let allocation = Rule::closed(0.0, 10_000.0, "between 0 and 10000 m/s");
        check_field!(c, self.dv_allocation_m_s, allocation);
    }
}

impl TcmScenario {
    /// The SPK file exists; the launch and arrival epochs parse, 30 to 1500 days apart.
    /// Returns both epochs (TDB s) when they parse.
    fn epochs_into(&self, c: &mut Checks) -> Option<(f64, f64)> {
        if let Some(f) = &self.ephemeris.spk_file
            && !std::path::Path::new(f).is_file()
        {
            c.push(
                "ephemeris.spk_file",
                format!("`{f}` is not a file (give a JPL .bsp kernel, or leave the key out for the embedded VSOP87)"),
            );
        }
        let launch = self.launch_tdb_s();
        if let Err(e) = &launch {
            c.push("trajectory.launch_utc", e.to_string());
        }
        let arrival = self.arrival_tdb_s();
        if let Err(e) = &arrival {
            c.push("trajectory.arrival_utc", e.to_string());
        }
        let (l, a) = (launch.ok()?, arrival.ok()?);
        let days = (a - l) / SECONDS_PER_DAY;
        if !(30.0..=1500.0).contains(&days) {
            c.push(
                "trajectory.arrival_utc",
                format!("must be 30 to 1500 days after launch (got {days:.1} days)"),
            );
        }
        Some((l, a))
    }

    /// The ephemeris step must give at most [`MAX_EPHEMERIS_NODES`] nodes over
    /// [`TcmScenario::ephemeris_span_tdb_s`] of the `epochs` (checked for a step and a TCA
    /// shift in range: their own checks report the rest).
    fn ephemeris_nodes_into(&self, c: &mut Checks, (launch, arrival): (f64, f64)) {
        let step_h = self.trajectory.ephemeris_step_h;
        let (t0, t1) = self.ephemeris_span_tdb_s(launch, arrival);
        let span_h = (t1 - t0) / 3600.0;
        let min = span_h / MAX_EPHEMERIS_NODES;
        let shift_ok = self.bias.delta_tca_h.abs() <= 720.0;
        if EPHEMERIS_STEP.holds(step_h) && shift_ok && step_h < min {
            c.push(
                "trajectory.ephemeris_step_h",
                format!(
                    "must be >= {min:.3} h: at most 20000 nodes over the {span_h:.0} h ephemeris span (launch - 3 d - |bias.delta_tca_h| to arrival + the same; the design takes ~5 ms a node) (got {step_h})"
                ),
            );
        }
    }

    /// At least one and at most [`MAX_TCMS`] TCMs, each valid and with a distinct column
    /// prefix; the TCM-1/2 joint optimization needs two TCMs with the same three targets.
    fn schedule_into(&self, c: &mut Checks, epochs: Option<(f64, f64)>) {
        if self.tcms.is_empty() {
            c.push("tcm", "needs at least one [[tcm]] table");
        }
        let n = self.tcms.len();
        c.require("tcm", n, n <= MAX_TCMS, "at most 100 [[tcm]] tables");
        let eval_before_entry_h = self.trajectory.bplane_eval_before_entry_h;
        let mut previous: Option<f64> = None;
        for (k, m) in self.tcms.iter().enumerate() {
            let s = c.section(format!("tcm[{k}]"));
            m.validate_into(s, epochs, eval_before_entry_h, &mut previous);
        }
        let mut keys = std::collections::BTreeSet::new();
        for (k, m) in self.tcms.iter().enumerate() {
            if let Some(problem) = marsnet_output::names::check_name(&m.name, &mut keys) {
                c.push(format!("tcm[{k}].name"), problem);
            }
        }
        if self.mc.joint_tcm3 {
            if !self.mc.joint_tcm12 {
                let message = "adds TCM-3 to the TCM-1/2 joint optimization: needs mc.joint_tcm12 = true (or set it to false)";
                c.push("mc.joint_tcm3", message);
            } else if self.tcms.len() < 3 {
                c.push(
                    "mc.joint_tcm3",
                    "needs at least three TCMs (set it to false)",
                );
            }
        }
        if self.mc.joint_tcm12 {
            if self.tcms.len() < 2 {
                let message = "needs at least two TCMs (set it to false)";
                c.push("mc.joint_tcm12", message);
            } else if self.tcms[..2].iter().any(|m| m.targets == Targets::Two)
                || self.tcms[0].targets != self.tcms[1].targets
            {
                c.push(
                    "mc.joint_tcm12",
                    "needs the first two TCMs with the same three targets (both \"three\" or both \"entry\"), or set it to false",
                );
            }
        }
    }
}

impl Validate for TcmScenario {
    fn resolve_paths(&mut self, base: &std::path::Path) {
        resolve_path(&mut self.ephemeris.spk_file, base);
        for t in &mut self.budget.trajectories {
            if marsnet_scenario::embedded(t).is_err() {
                let mut p = Some(std::mem::take(t));
                resolve_path(&mut p, base);
                *t = p.unwrap_or_default();
            }
        }
    }

    fn validate(&self) -> Vec<Invalid> {
        Checks::collect(|c| {
            let epochs = self.epochs_into(c);
            if let Some(epochs) = epochs {
                self.ephemeris_nodes_into(c, epochs);
            }
            self.trajectory.validate_into(c.section("trajectory"));
            self.constants.validate_into(c.section("constants"));
            self.aimpoint.validate_into(c.section("aimpoint"));
            self.injection.validate_into(c.section("injection"));
            self.bias.validate_into(c.section("bias"));
            self.schedule_into(c, epochs);
            self.gates.validate("gates", c.problems());
            self.mc.validate_into(c.section("mc"));
            if let Some(edl) = &self.edl {
                edl.validate_into(c.section("edl"));
            }
            let names: Vec<&str> = self.tcms.iter().map(|m| m.name.as_str()).collect();
            self.mc
                .retarget
                .validate_into(c.section("mc.retarget"), &names);
            self.budget.validate_into(c.section("budget"), &names);
            c.require(
                "retarget",
                self.retargets.len(),
                self.retargets.len() <= MAX_RETARGETS,
                "at most 50 [[retarget]] tables",
            );
            for (k, r) in self.retargets.iter().enumerate() {
                r.validate_into(c.section(format!("retarget[{k}]")), &names);
            }
        })
    }
}

fn t_h(h: f64) -> f64 {
    h * 3600.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_times_parse() {
        assert_eq!(
            RelativeTime::parse("L+10d"),
            Ok(RelativeTime::Launch(864_000.0))
        );
        assert_eq!(
            RelativeTime::parse("E-14h"),
            Ok(RelativeTime::Entry(-50_400.0))
        );
        assert_eq!(
            RelativeTime::parse("E - 30min"),
            Ok(RelativeTime::Entry(-1800.0))
        );
        for bad in ["", "X+1d", "L10d", "L+d", "L+1y", "E-inf d"] {
            assert!(RelativeTime::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn default_is_valid_and_bad_values_name_their_keys() {
        assert_eq!(TcmScenario::default().validate(), vec![]);
        let mut s = TcmScenario::default();
        s.tcms[2].time = "E-400d".into();
        s.tcms[3].od.rho = 1.5;
        s.trajectory.launch_utc = "yesterday".into();
        let keys: Vec<String> = s.validate().into_iter().map(|i| i.key).collect();
        assert!(keys.contains(&"tcm[3].od.rho".to_string()), "{keys:?}");
        assert!(
            keys.contains(&"trajectory.launch_utc".to_string()),
            "{keys:?}"
        );
        let mut s = TcmScenario::default();
        s.tcms[2].time = "L+5d".into();
        let keys: Vec<String> = s.validate().into_iter().map(|i| i.key).collect();
        assert_eq!(keys, vec!["tcm[2].time".to_string()]);
    }
}
