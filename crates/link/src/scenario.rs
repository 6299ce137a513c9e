//! The `link` scenario: InSight 2018 EDL relay inputs (Wallace et al.), units in the key names.
//!
//! Defaults are the embedded `insight-2018` scenario (`configs/scenarios/insight-2018.toml`
//! spells them out with their sources). Most radio numbers of the paper are not public: every
//! such value is a labelled stand-in (see `configs/antennas/README.md` and the TOML comments);
//! real values replace them without code changes.
//!
//! Antenna patterns are CSV files ([`marsnet_linkbudget::pattern`]); a value
//! `builtin:<name>` selects one of the stand-ins compiled into the binary
//! ([`BUILTIN_PATTERNS`]), anything else is a path (relative to the scenario file).

use std::collections::BTreeSet;

use marsnet_atmosphere::dispersion;
use marsnet_dynamics::arrival::EpochMode;
use marsnet_dynamics::lambert::TransferType;
use marsnet_dynamics::time::{SECONDS_PER_DAY, TimeError, parse_utc, tdb_seconds_j2000};
use marsnet_linkbudget::budget::{INSIGHT_UHF_HZ, LinkParams, PlasmaWindow};
use marsnet_linkbudget::pattern::{GainPattern, PatternError};
use marsnet_scenario::{Checks, Invalid, Rule, Validate, check_field};
use serde::{Deserialize, Serialize};

use crate::edl::EdlConfig;

/// Stand-in antenna tables compiled into the binary: (`builtin:` name, CSV text).
pub const BUILTIN_PATTERNS: &[(&str, &str)] = &[
    (
        "wpa-insight-standin",
        include_str!("../../../configs/antennas/wpa_insight_standin.csv"),
    ),
    (
        "lander-helix-standin",
        include_str!("../../../configs/antennas/lander_helix_standin.csv"),
    ),
    (
        "mro-helix-standin",
        include_str!("../../../configs/antennas/mro_helix_standin.csv"),
    ),
    (
        "marco-uhf-standin",
        include_str!("../../../configs/antennas/marco_uhf_standin.csv"),
    ),
    (
        "dish-100m-standin",
        include_str!("../../../configs/antennas/dish_100m_standin.csv"),
    ),
];

/// Why an antenna pattern named by a scenario value could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum PatternLoadError {
    /// `builtin:<name>` names no compiled-in pattern.
    #[error("unknown builtin pattern `{name}`; known: {known}")]
    UnknownBuiltin {
        /// The name asked for.
        name: String,
        /// The compiled-in names, comma-separated.
        known: String,
    },
    /// The pattern reader's error (it names the file or builtin and the line).
    #[error(transparent)]
    Read(#[from] PatternError),
}

/// A scenario UTC epoch that does not parse (`key` names it).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key}")]
pub struct EpochError {
    /// Scenario key.
    pub key: &'static str,
    /// Cause.
    #[source]
    pub source: TimeError,
}

/// Load an antenna pattern named by a scenario value (`builtin:<name>` or a file path).
///
/// # Errors
/// [`PatternLoadError`]: an unknown builtin name (the message lists the known ones) or the
/// pattern reader's error.
pub fn load_pattern(spec: &str) -> Result<GainPattern, PatternLoadError> {
    if let Some(name) = spec.strip_prefix("builtin:") {
        let (_, text) = BUILTIN_PATTERNS
            .iter()
            .find(|(n, _)| *n == name)
            .ok_or_else(|| PatternLoadError::UnknownBuiltin {
                name: name.to_string(),
                known: BUILTIN_PATTERNS
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", "),
            })?;
        Ok(GainPattern::from_csv(text, spec)?)
    } else {
        Ok(GainPattern::from_file(spec)?)
    }
}

/// TDB seconds past J2000 of the UTC epoch `value` of scenario key `key`.
///
/// # Errors
/// [`EpochError`] naming the key.
pub fn utc_tdb_s(key: &'static str, value: &str) -> Result<f64, EpochError> {
    parse_utc(value)
        .map(tdb_seconds_j2000)
        .map_err(|source| EpochError { key, source })
}

/// Epochs and the landing site.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MissionConfig {
    /// Launch epoch, UTC (for the Lambert approach v∞ reported beside the EDL's own): 30 to
    /// 1500 days before `entry_utc` (an Earth–Mars transfer, the `tcm` scenario's range).
    pub launch_utc: String,
    /// Entry interface epoch, UTC, spacecraft event time.
    pub entry_utc: String,
    /// Landing site planetocentric latitude, deg.
    pub site_lat_deg: f64,
    /// Landing site east longitude, deg.
    pub site_lon_deg: f64,
    /// Solve the entry latitude/longitude so that touchdown is at the site
    /// ([`crate::solve_for_landing_site`]); false: fly `edl.entry` as given.
    pub solve_entry_for_site: bool,
}

impl Default for MissionConfig {
    fn default() -> Self {
        Self {
            launch_utc: "2018-05-05T11:05:00 UTC".into(),
            entry_utc: "2018-11-26T19:39:03 UTC".into(),
            site_lat_deg: 4.502,
            site_lon_deg: 135.623,
            solve_entry_for_site: true,
        }
    }
}

/// Where the EDL's entry state comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EntrySource {
    /// The arrival chain ([`crate::arrival`]): the launch date's Lambert approach and the
    /// B-plane aimpoint that lands the EDL on the site at `arrival.entry_fpa_deg`.
    Chain,
    /// The `[edl.entry]` table as given (the stand-in entry state; its latitude/longitude are
    /// solved for the site when `mission.solve_entry_for_site`).
    Scenario,
}

/// The heliocentric approach of the arrival chain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ApproachModel {
    /// The Lambert arc (patched conics), re-solved for each entry epoch.
    Lambert,
    /// The n-body differential correction of `tcm` ([`marsnet_dynamics::arrival::nbody`]):
    /// Sun, Earth, Mars, Jupiter from a pseudo-injection 10⁶ km from the Earth, converged to the
    /// aimpoint of the site at each Newton iterate (about 1 s per launch date).
    NBody,
}

/// The arrival chain of the scenario (`[arrival]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ArrivalConfig {
    /// Where the EDL's entry state comes from.
    pub entry_state: EntrySource,
    /// The heliocentric approach: `lambert` or `n-body`.
    pub approach: ApproachModel,
    /// Lambert transfer type of the approach (or of the n-body first guess; `type1`: transfer
    /// angle below 180°).
    pub transfer: TransferType,
    /// Target inertial entry flight-path angle, deg (InSight: −12.0°).
    pub entry_fpa_deg: f64,
    /// `fixed`: the entry epochs of the scenario are held and the flight-path angle is solved;
    /// `free`: they are first guesses, the flight-path angle is held.
    pub entry_epoch: EpochMode,
}

impl Default for ArrivalConfig {
    fn default() -> Self {
        Self {
            entry_state: EntrySource::Chain,
            approach: ApproachModel::Lambert,
            transfer: TransferType::Type1,
            entry_fpa_deg: -12.0,
            entry_epoch: EpochMode::Fixed,
        }
    }
}

impl ArrivalConfig {
    /// A descending flight-path angle steep enough to enter and shallower than 45°.
    fn validate_into(&self, mut c: Checks) {
        let fpa = Rule::open(-45.0, -1.0, "a descending entry within (-45, -1) deg");
        check_field!(c, self.entry_fpa_deg, fpa);
    }
}

/// The common time grid, s relative to entry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TimelineConfig {
    /// First time, s since entry (InSight: cruise-stage separation and carrier at E−7 min);
    /// within 12 h before entry (the run's ephemeris covers the entry epochs ± 1 day).
    pub start_s: f64,
    /// Last time after touchdown, s (at most 12 h, as `start_s`).
    pub after_touchdown_s: f64,
    /// Grid step, s: in (0, 60], and at most [`MAX_GRID_SAMPLES`] samples over the timeline's
    /// longest span ([`LinkScenario::latest_touchdown_s`]).
    pub step_s: f64,
    /// Start of the 8 kb/s relay (requirement window), s since entry.
    pub relay_start_s: f64,
}

impl Default for TimelineConfig {
    fn default() -> Self {
        Self {
            start_s: -420.0,
            after_touchdown_s: 300.0,
            step_s: 1.0,
            relay_start_s: -120.0,
        }
    }
}

/// The lander's transmitter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TransmitterConfig {
    /// Carrier frequency, Hz: from 30 MHz (VHF, above the ionospheric cut-offs of Earth and
    /// Mars) to 40 GHz (Ka band, the highest deep-space allocation); InSight's UHF is 401.6 MHz.
    pub frequency_hz: f64,
    /// RF output power, dBm (stand-in): from -30 dBm (1 µW) to 60 dBm (1 kW, above any
    /// spacecraft transmitter; deep-space TWTAs give at most a few hundred W).
    pub tx_power_dbm: f64,
    /// Transmit circuit loss, dB (stand-in).
    pub tx_circuit_loss_db: f64,
    /// Backshell wrap-around patch antenna pattern (cone from the backshell apex).
    pub wpa_pattern: String,
    /// Lander deck helix pattern (cone from local vertical after separation).
    pub helix_pattern: String,
    /// Entry-plasma attenuation window (attenuation 0 disables it).
    pub plasma: PlasmaWindow,
}

impl Default for TransmitterConfig {
    fn default() -> Self {
        let p = LinkParams::default();
        Self {
            frequency_hz: INSIGHT_UHF_HZ,
            tx_power_dbm: p.tx_power_dbm,
            tx_circuit_loss_db: p.tx_circuit_loss_db,
            wpa_pattern: "builtin:wpa-insight-standin".into(),
            helix_pattern: "builtin:lander-helix-standin".into(),
            plasma: PlasmaWindow::default(),
        }
    }
}

/// Receive side of one asset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ReceiverConfig {
    /// Receive antenna pattern.
    pub pattern: String,
    /// Receive circuit loss, dB.
    pub rx_circuit_loss_db: f64,
    /// Polarisation loss, dB.
    pub polarization_loss_db: f64,
    /// Other losses, dB.
    pub other_loss_db: f64,
    /// Threshold, dBm.
    pub threshold_dbm: f64,
}

impl Default for ReceiverConfig {
    fn default() -> Self {
        let p = LinkParams::default();
        Self {
            pattern: "builtin:mro-helix-standin".into(),
            rx_circuit_loss_db: p.rx_circuit_loss_db,
            polarization_loss_db: p.polarization_loss_db,
            other_loss_db: p.other_loss_db,
            threshold_dbm: p.threshold_dbm,
        }
    }
}

/// An orbiter on a sun-synchronous frozen orbit from mean elements (MRO stand-in).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OrbiterConfig {
    /// Name (unique among the assets).
    pub name: String,
    /// Periapsis altitude above the mean radius 3389.5 km, km.
    pub periapsis_altitude_km: f64,
    /// Apoapsis altitude, km.
    pub apoapsis_altitude_km: f64,
    /// Argument of periapsis, deg (MRO: 270, periapsis over the south pole; held frozen).
    pub argp_deg: f64,
    /// Local solar time of the ascending node, h.
    pub ltan_h: f64,
    /// `ltan_h` is local *mean* solar time (MRO's convention); false: local true solar time.
    pub ltan_is_mean_solar_time: bool,
    /// Mean anomaly at the entry epoch, deg (the phasing variable).
    pub mean_anomaly_at_entry_deg: f64,
    /// Receiver (pattern cone measured from nadir).
    pub receiver: ReceiverConfig,
}

impl Default for OrbiterConfig {
    fn default() -> Self {
        Self {
            name: "MRO".into(),
            periapsis_altitude_km: 255.0,
            apoapsis_altitude_km: 320.0,
            argp_deg: 270.0,
            ltan_h: 14.0 + 47.0 / 60.0,
            ltan_is_mean_solar_time: true,
            mean_anomaly_at_entry_deg: 69.65,
            receiver: ReceiverConfig::default(),
        }
    }
}

/// A flyby spacecraft on a Mars hyperbola (MarCO).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FlybyConfig {
    /// Name.
    pub name: String,
    /// B·R, km (B-plane of the lander's incoming asymptote, T̂ ⟂ Mars pole).
    pub b_r_km: f64,
    /// B·T, km.
    pub b_t_km: f64,
    /// Periapsis epoch, s after entry.
    pub periapsis_after_entry_s: f64,
    /// The UHF boresight is held fixed in inertial space, pointed at the nominal lander
    /// position at this time (s after entry): a stand-in for MarCO's Earth-pointed attitude.
    pub boresight_reference_s: f64,
    /// Receiver.
    pub receiver: ReceiverConfig,
}

impl Default for FlybyConfig {
    fn default() -> Self {
        Self {
            name: "MarCO".into(),
            b_r_km: 0.0,
            b_t_km: 8000.0,
            periapsis_after_entry_s: 450.0,
            boresight_reference_s: 200.0,
            receiver: ReceiverConfig {
                pattern: "builtin:marco-uhf-standin".into(),
                ..ReceiverConfig::default()
            },
        }
    }
}

/// An Earth radio telescope.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StationConfig {
    /// Name.
    pub name: String,
    /// WGS84 geodetic latitude, deg.
    pub lat_deg: f64,
    /// East longitude, deg.
    pub lon_deg: f64,
    /// Height above the ellipsoid, m.
    pub height_m: f64,
    /// Lowest Mars elevation at the station for a link, deg.
    pub elevation_mask_deg: f64,
    /// Receiver (the dish tracks Mars's centre).
    pub receiver: ReceiverConfig,
}

impl Default for StationConfig {
    fn default() -> Self {
        Self {
            name: "Green Bank".into(),
            lat_deg: 38.4331,
            lon_deg: -79.8398,
            height_m: 824.0,
            elevation_mask_deg: 0.0,
            receiver: ReceiverConfig {
                pattern: "builtin:dish-100m-standin".into(),
                threshold_dbm: -170.0,
                ..ReceiverConfig::default()
            },
        }
    }
}

/// One launch date of the DTE geometry table and its entry epoch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DteCase {
    /// Launch date, `YYYY-MM-DD`.
    pub launch_date: String,
    /// Entry epoch, UTC.
    pub entry_utc: String,
}

/// DTE geometry table (paper Table 1 columns).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DteConfig {
    /// Launch dates with their entry epochs: at most [`MAX_DTE_CASES`], each entry within
    /// [`MAX_DTE_ENTRY_OFFSET_DAYS`] of `mission.entry_utc` (the run tabulates the ephemeris
    /// hourly over every entry epoch).
    pub cases: Vec<DteCase>,
    /// "Earth set" elevation, deg (Table 1: time to 0° elevation).
    pub set_elevation_deg: f64,
    /// Longest search for Earth set after landing, h (at most 48).
    pub set_search_h: f64,
    /// Sub-Mars point series step, s: in (0, 3600], and at most [`MAX_GRID_SAMPLES`] samples
    /// over the timeline's longest span.
    pub sub_mars_step_s: f64,
}

/// The paper's entry times (UTC) on 2018-11-26 for launches 2018-05-05 … 2018-06-08
/// (arrival-fixed strategy; issue 8).
fn paper_dte_cases() -> Vec<DteCase> {
    let times: [(&str, &str); 35] = [
        ("05-05", "19:39"),
        ("05-06", "19:41"),
        ("05-07", "19:43"),
        ("05-08", "19:45"),
        ("05-09", "19:46"),
        ("05-10", "19:48"),
        ("05-11", "19:49"),
        ("05-12", "19:50"),
        ("05-13", "19:52"),
        ("05-14", "19:53"),
        ("05-15", "19:54"),
        ("05-16", "19:55"),
        ("05-17", "19:56"),
        ("05-18", "19:56"),
        ("05-19", "19:57"),
        ("05-20", "19:58"),
        ("05-21", "19:58"),
        ("05-22", "19:59"),
        ("05-23", "19:59"),
        ("05-24", "19:59"),
        ("05-25", "20:00"),
        ("05-26", "20:00"),
        ("05-27", "20:00"),
        ("05-28", "20:00"),
        ("05-29", "20:00"),
        ("05-30", "20:00"),
        ("05-31", "20:00"),
        ("06-01", "20:00"),
        ("06-02", "20:00"),
        ("06-03", "19:59"),
        ("06-04", "19:59"),
        ("06-05", "19:59"),
        ("06-06", "19:58"),
        ("06-07", "19:58"),
        ("06-08", "19:57"),
    ];
    times
        .iter()
        .map(|(d, t)| DteCase {
            launch_date: format!("2018-{d}"),
            entry_utc: format!("2018-11-26T{t}:00 UTC"),
        })
        .collect()
}

impl Default for DteConfig {
    fn default() -> Self {
        Self {
            cases: paper_dte_cases(),
            set_elevation_deg: 0.0,
            set_search_h: 12.0,
            sub_mars_step_s: 60.0,
        }
    }
}

/// MRO phasing map (paper Fig. 6) and window.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PhasingConfig {
    /// The orbiter phased (an `[[orbiter]]` name).
    pub orbiter: String,
    /// Lowest mean anomaly at entry of the map, deg.
    pub mean_anomaly_min_deg: f64,
    /// Highest, deg.
    pub mean_anomaly_max_deg: f64,
    /// Rows (mean anomalies), 2 to 4000, with rows × columns at most [`MAX_PHASING_CELLS`].
    pub rows: usize,
    /// Columns (times from the timeline start to its end), 2 to 4000.
    pub columns: usize,
    /// Elevation mask after landing, deg.
    pub elevation_mask_deg: f64,
    /// The mask must hold from touchdown through touchdown + this, s.
    pub elevation_through_s: f64,
    /// WPA field of view at entry (antenna angle from the backshell apex), deg.
    pub field_of_view_deg: f64,
    /// Cone of the WPA panel-edge/mismatch lows, deg.
    pub mismatch_cone_deg: f64,
    /// Half-width in cone of the mismatch-null risk band, deg.
    pub mismatch_half_width_deg: f64,
    /// Orbiter timing commitment (±), s: the targeting margin inside the window edges.
    pub timing_margin_s: f64,
    /// Elevation band edges after landing, deg (classes between them).
    pub elevation_bands_deg: Vec<f64>,
    /// The uncertainty band of the orbiter's ascending-node local time (same time scale as
    /// its `ltan_h`), hours: none or two values; Table 2 gives the window width at both.
    pub node_band_h: Vec<f64>,
}

impl Default for PhasingConfig {
    fn default() -> Self {
        Self {
            orbiter: "MRO".into(),
            mean_anomaly_min_deg: 40.0,
            mean_anomaly_max_deg: 100.0,
            rows: 121,
            columns: 151,
            elevation_mask_deg: 10.0,
            elevation_through_s: 60.0,
            field_of_view_deg: 135.0,
            mismatch_cone_deg: 45.0,
            mismatch_half_width_deg: 10.0,
            timing_margin_s: 30.0,
            elevation_bands_deg: vec![0.0, 10.0, 20.0, 40.0],
            node_band_h: vec![14.0 + 40.0 / 60.0, 15.0],
        }
    }
}

/// MarCO B-plane target map (paper Fig. 7).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MarcoMapConfig {
    /// The flyby whose receiver, periapsis epoch and boresight rule the map uses.
    pub flyby: String,
    /// B·R range, km.
    pub b_r_min_km: f64,
    /// B·R max, km.
    pub b_r_max_km: f64,
    /// B·T range, km.
    pub b_t_min_km: f64,
    /// B·T max, km.
    pub b_t_max_km: f64,
    /// Grid points along each axis, 2 to 1000, with points² × map samples at most
    /// [`MAX_MAP_EVALUATIONS`].
    pub points: usize,
    /// Transmit gain at a cone: this percentile over clock (the roll is unknown), %.
    pub clock_percentile: f64,
    /// Under the parachute: the worst gain within ± the wrist amplitude of the cone.
    pub wrist_worst_case: bool,
    /// Map evaluation step, s: in (0, 60], and at most [`MAX_GRID_SAMPLES`] samples from
    /// `timeline.relay_start_s` over the timeline's longest span.
    pub step_s: f64,
}

impl Default for MarcoMapConfig {
    fn default() -> Self {
        Self {
            flyby: "MarCO-A".into(),
            b_r_min_km: -20_000.0,
            b_r_max_km: 20_000.0,
            b_t_min_km: -20_000.0,
            b_t_max_km: 20_000.0,
            points: 41,
            clock_percentile: 10.0,
            wrist_worst_case: true,
            step_s: 2.0,
        }
    }
}

pub use marsnet_atmosphere::dispersion::AtmosphereDispersion;

/// InSight's UHF carrier for the Doppler predicts, Hz: 401.586 MHz (Wallace et al.; the link
/// budget's `transmitter.frequency_hz` is the channel's nominal 401.6 MHz, 14 kHz away, which
/// changes the free-space loss by 3e-4 dB but the Doppler shift by 35 ppm).
pub const INSIGHT_DOPPLER_CARRIER_HZ: f64 = 401_586_000.0;

/// The Doppler predicts of the lander's carrier ([`crate::doppler`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DopplerConfig {
    /// Transmitted carrier frequency, Hz: from 30 MHz to 40 GHz (the `transmitter.frequency_hz`
    /// band); InSight 401.586 MHz.
    pub carrier_hz: f64,
    /// Half-width of the window across parachute deploy over which the jump of the nominal −
    /// no-chute difference is taken, s: in (0, 60] (the chute slows the vehicle within ~10 s).
    pub jump_window_s: f64,
    /// `link mc`: cases drawn in the Figs. 17–19 plots (the first by index; the paper draws
    /// 100): 0 to [`MAX_DOPPLER_CASES_DRAWN`] (0: the references only).
    pub cases_drawn: usize,
}

/// Most cases drawn in the `link mc` Doppler figures (each is a line of ~500 points in three
/// SVGs per station).
pub const MAX_DOPPLER_CASES_DRAWN: usize = 1000;

impl Default for DopplerConfig {
    fn default() -> Self {
        Self {
            carrier_hz: INSIGHT_DOPPLER_CARRIER_HZ,
            jump_window_s: 10.0,
            cases_drawn: 100,
        }
    }
}

impl DopplerConfig {
    /// A carrier in the radio band of `transmitter.frequency_hz`; a window in (0, 60] s; at
    /// most [`MAX_DOPPLER_CASES_DRAWN`] cases drawn.
    fn validate_into(&self, mut c: Checks) {
        let band = Rule::closed(
            30e6,
            40e9,
            "in [3e7, 4e10] Hz (30 MHz VHF to 40 GHz Ka band)",
        );
        check_field!(c, self.carrier_hz, band);
        let window = Rule::left_open(0.0, 60.0, "in (0, 60] s");
        check_field!(c, self.jump_window_s, window);
        let drawn = self.cases_drawn <= MAX_DOPPLER_CASES_DRAWN;
        c.require("cases_drawn", self.cases_drawn, drawn, "in 0..=1000");
    }
}

/// `link mc`: dispersions (each with its distribution in the key name) and the trace set-up.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct McConfig {
    /// Number of cases (paper: 900): 1 to 1000000, with cases × assets × timeline samples at
    /// most [`MAX_TRACE_VALUES`] (the case traces are held in memory).
    pub cases: usize,
    /// Seed: case i draws from streams derived from (seed, i).
    pub seed: u64,
    /// "Minimum received power in the previous window_s seconds" at each trace time, s.
    pub window_s: f64,
    /// Beard subtracted from the 1st percentile while the WPA is active, dB (paper 5.3; at
    /// most 30 dB, beyond any multipath fading allowance).
    pub beard_wpa_db: f64,
    /// Beard while the helix is active, dB (paper 3.7; at most 30 dB).
    pub beard_helix_db: f64,
    /// Atmosphere model: "none", "ensemble" or "kl".
    pub atmosphere: AtmosphereDispersion,
    /// Embedded Mars-GRAM perturbation ensembles pooled for "ensemble".
    pub ensembles: Vec<String>,
    /// Embedded KL model for "kl".
    pub kl_model: String,
    /// Entry flight-path angle, 3σ (normal), deg (InSight requirement ±0.21°); below 10° (the
    /// `target` Monte Carlo's range: wider flies entries far outside any corridor).
    pub entry_fpa_3sigma_deg: f64,
    /// Entry heading (azimuth), 3σ (normal), deg (stand-in); below 10°.
    pub entry_heading_3sigma_deg: f64,
    /// Entry speed, 3σ (normal), m/s (stand-in); below 1000 m/s (the `target` range).
    pub entry_speed_3sigma_m_s: f64,
    /// Entry time, 3σ (normal), s (stand-in): shifts the assets' epochs against the EDL. At
    /// most 600 s (it pads the Monte Carlo's station grid; InSight: 3 s).
    pub entry_time_3sigma_s: f64,
    /// Hypersonic C_D (β), uniform ± this fraction (stand-in).
    pub aeroshell_cd_uniform_fraction: f64,
    /// Parachute C_D, uniform ± this fraction (stand-in).
    pub parachute_cd_uniform_fraction: f64,
    /// Deploy trigger threshold (Mach, speed or dynamic pressure), 3σ (normal) as a fraction
    /// of the nominal threshold (stand-in).
    pub trigger_3sigma_fraction: f64,
    /// Roll angle uniform over [0, 360) deg (uncontrolled); false: the scenario's roll.
    pub roll_uniform: bool,
    /// Wrist amplitude uniform over [0, this], deg (paper: up to 11°; at most 90°).
    pub wrist_amplitude_max_deg: f64,
    /// Wrist phase uniform over [0, 360) deg; false: the scenario's phase.
    pub wrist_phase_uniform: bool,
    /// Orbiter along-track timing, 3σ (normal), s (MRO's commitment ±30 s; at most 600 s).
    pub orbiter_timing_3sigma_s: f64,
    /// Flyby B·R and B·T, each 3σ (normal), km (stand-in; at most 10000 km, beyond any
    /// flyby delivery — MarCO's B-plane aimpoints are ~9500 km from Mars's centre).
    pub flyby_b_3sigma_km: f64,
    /// Flyby periapsis time, 3σ (normal), s (stand-in; at most 600 s).
    pub flyby_time_3sigma_s: f64,
}

impl Default for McConfig {
    fn default() -> Self {
        Self {
            cases: 900,
            seed: 2018,
            window_s: 10.0,
            beard_wpa_db: 5.3,
            beard_helix_db: 3.7,
            atmosphere: AtmosphereDispersion::Ensemble,
            ensembles: vec!["marsgram2010-mc200-lat00n".into()],
            kl_model: "marsgram2010-mc200-kl".into(),
            entry_fpa_3sigma_deg: 0.21,
            entry_heading_3sigma_deg: 0.15,
            entry_speed_3sigma_m_s: 3.0,
            entry_time_3sigma_s: 3.0,
            aeroshell_cd_uniform_fraction: 0.05,
            parachute_cd_uniform_fraction: 0.10,
            trigger_3sigma_fraction: 0.03,
            roll_uniform: true,
            wrist_amplitude_max_deg: 11.0,
            wrist_phase_uniform: true,
            orbiter_timing_3sigma_s: 30.0,
            flyby_b_3sigma_km: 100.0,
            flyby_time_3sigma_s: 10.0,
        }
    }
}

/// Every input of `marsnet link design`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LinkScenario {
    /// Epochs and landing site.
    pub mission: MissionConfig,
    /// The arrival chain (where the entry state comes from).
    pub arrival: ArrivalConfig,
    /// Time grid.
    pub timeline: TimelineConfig,
    /// EDL trajectory and attitude model.
    pub edl: EdlConfig,
    /// Lander transmitter.
    pub transmitter: TransmitterConfig,
    /// The Mars constants set of the orbiters' secular-J2 model (a
    /// [`marsnet_dynamics::mars::set`] name; its μ, J2 and J2 radius are used).
    pub orbiter_gravity: String,
    /// Orbiters (TOML `[[orbiter]]`).
    #[serde(rename = "orbiter")]
    pub orbiters: Vec<OrbiterConfig>,
    /// Flyby spacecraft (`[[flyby]]`).
    #[serde(rename = "flyby")]
    pub flybys: Vec<FlybyConfig>,
    /// Earth stations (`[[station]]`).
    #[serde(rename = "station")]
    pub stations: Vec<StationConfig>,
    /// DTE geometry table.
    pub dte: DteConfig,
    /// MRO phasing map.
    pub phasing: PhasingConfig,
    /// MarCO target map.
    pub marco_map: MarcoMapConfig,
    /// Doppler predicts.
    pub doppler: DopplerConfig,
    /// `link mc`.
    pub mc: McConfig,
}

impl Default for LinkScenario {
    fn default() -> Self {
        let marco = FlybyConfig::default();
        Self {
            mission: MissionConfig::default(),
            arrival: ArrivalConfig::default(),
            timeline: TimelineConfig::default(),
            edl: EdlConfig::insight(),
            transmitter: TransmitterConfig::default(),
            orbiter_gravity: marsnet_dynamics::mars::NSSDC_ORBITER.name.into(),
            orbiters: vec![OrbiterConfig::default()],
            flybys: vec![
                FlybyConfig {
                    name: "MarCO-A".into(),
                    b_r_km: -2000.0,
                    b_t_km: 8000.0,
                    ..marco.clone()
                },
                FlybyConfig {
                    name: "MarCO-B".into(),
                    b_r_km: 3000.0,
                    b_t_km: 8000.0,
                    ..marco
                },
            ],
            stations: vec![
                StationConfig::default(),
                StationConfig {
                    name: "Effelsberg".into(),
                    lat_deg: 50.5248,
                    lon_deg: 6.8836,
                    height_m: 417.0,
                    receiver: ReceiverConfig {
                        pattern: "builtin:dish-100m-standin".into(),
                        threshold_dbm: -160.0,
                        ..ReceiverConfig::default()
                    },
                    ..StationConfig::default()
                },
            ],
            dte: DteConfig::default(),
            phasing: PhasingConfig::default(),
            marco_map: MarcoMapConfig::default(),
            doppler: DopplerConfig::default(),
            mc: McConfig::default(),
        }
    }
}

impl LinkScenario {
    /// Entry epoch, TDB seconds past J2000.
    ///
    /// # Errors
    /// [`EpochError`]: the epoch does not parse.
    pub fn entry_tdb_s(&self) -> Result<f64, EpochError> {
        utc_tdb_s("mission.entry_utc", &self.mission.entry_utc)
    }

    /// Launch epoch, TDB seconds past J2000.
    ///
    /// # Errors
    /// [`EpochError`]: the epoch does not parse.
    pub fn launch_tdb_s(&self) -> Result<f64, EpochError> {
        utc_tdb_s("mission.launch_utc", &self.mission.launch_utc)
    }

    /// The link parameters of the lander → `receiver` link.
    pub fn link_params(&self, receiver: &ReceiverConfig) -> LinkParams {
        let t = &self.transmitter;
        LinkParams {
            frequency_hz: t.frequency_hz,
            tx_power_dbm: t.tx_power_dbm,
            tx_circuit_loss_db: t.tx_circuit_loss_db,
            rx_circuit_loss_db: receiver.rx_circuit_loss_db,
            polarization_loss_db: receiver.polarization_loss_db,
            other_loss_db: receiver.other_loss_db,
            threshold_dbm: receiver.threshold_dbm,
            plasma: Some(t.plasma),
        }
    }

    /// Asset names in report order: orbiters, flybys, stations.
    pub fn asset_names(&self) -> Vec<String> {
        self.orbiters
            .iter()
            .map(|o| o.name.clone())
            .chain(self.flybys.iter().map(|f| f.name.clone()))
            .chain(self.stations.iter().map(|s| s.name.clone()))
            .collect()
    }
}

/// Most samples of one time grid of a run (timeline, sub-Mars series, MarCO map, EDL output),
/// counted over the grid's longest span before the EDL is flown: the design holds about 8 KB
/// per timeline sample, so this stays below ~2 GB.
pub const MAX_GRID_SAMPLES: f64 = 200_000.0;
/// Most link evaluations of the MarCO map (points² × map samples, about 1 µs each).
pub const MAX_MAP_EVALUATIONS: f64 = 5e8;
/// Most cells of the phasing map (rows × columns, about 15 µs and 600 bytes each).
pub const MAX_PHASING_CELLS: usize = 1_000_000;
/// Most values of the `link mc` case traces (cases × assets × timeline samples), held in
/// memory as `f32`: 4 GB.
pub const MAX_TRACE_VALUES: f64 = 1e9;
/// Most assets of each kind (`[[orbiter]]`, `[[flyby]]`, `[[station]]`): every asset is
/// evaluated on every grid, and the Monte Carlo's case traces grow with their count.
pub const MAX_ASSETS_PER_KIND: usize = 100;
/// Most launch dates of the DTE table (each scans up to `dte.set_search_h` for Earth set).
pub const MAX_DTE_CASES: usize = 1000;
/// Largest distance of a DTE case's entry epoch from `mission.entry_utc`, days.
pub const MAX_DTE_ENTRY_OFFSET_DAYS: f64 = 366.0;

/// Losses of the link budget.
const LOSS_DB: Rule = Rule::non_negative("finite and >= 0 dB");
/// Elevations (masks, Earth set).
const ELEVATION: Rule = Rule::open(-90.0, 90.0, "in (-90, 90) deg");
/// Evaluation steps.
const STEP_S: Rule = Rule::left_open(0.0, 60.0, "in (0, 60] s");
/// Uniform ± fractions of the Monte Carlo.
const FRACTION: Rule = Rule::right_open(0.0, 0.5, "in [0, 0.5)");
/// How far the timeline reaches before entry and after touchdown: the run's ephemeris table
/// covers the entry epochs ± 1 day.
const BEFORE_ENTRY: Rule = Rule::closed(
    -43_200.0,
    0.0,
    "in [-43200, 0] s (at most 12 h before entry)",
);
/// See [`BEFORE_ENTRY`].
const HALF_DAY: Rule = Rule::closed(0.0, 43_200.0, "in [0, 43200] s (at most 12 h)");
/// Angle 3σ's of the Monte Carlo (the `target` range: wider flies far outside any corridor).
const ANGLE_3SIGMA: Rule = Rule::right_open(0.0, 10.0, "in [0, 10) deg");
/// Timing 3σ's of the Monte Carlo: 10 min is far beyond any delivery or orbiter commitment.
const TIME_3SIGMA: Rule = Rule::closed(0.0, 600.0, "in [0, 600] s");
/// Beards of the Monte Carlo percentiles: beyond any multipath fading allowance above 30 dB.
const BEARD_DB: Rule = Rule::closed(0.0, 30.0, "in [0, 30] dB");

/// The longest span of a time grid of a run, known before the EDL is flown.
struct Span {
    /// Seconds.
    s: f64,
    /// What the span is, for messages.
    what: String,
}

impl Span {
    /// Samples of a grid over the span every `step_s`.
    fn samples(&self, step_s: f64) -> f64 {
        self.s / step_s + 1.0
    }
}

/// The grid step `step_s` at `name` must give at most [`MAX_GRID_SAMPLES`] samples over
/// `span` (checked only for a positive step and a finite span: other checks report the rest).
fn grid_key(c: &mut Checks, name: &str, step_s: f64, span: &Span) {
    let min = span.s / (MAX_GRID_SAMPLES - 1.0);
    if span.s.is_finite() && step_s > 0.0 && step_s < min {
        let message = format!(
            "must be >= {min:.3e} s: at most 200000 samples over {} (got {step_s})",
            span.what
        );
        c.push(name, message);
    }
}

/// `spec` (a `builtin:` name or a file path) must load as an antenna pattern.
fn pattern_key(c: &mut Checks, name: &str, spec: &str) {
    if let Err(e) = load_pattern(spec) {
        c.push(name, e.to_string());
    }
}

/// `utc` must parse as a UTC epoch; the message starts with `label`.
fn utc_key(c: &mut Checks, name: impl std::fmt::Display, label: &str, utc: &str) {
    if let Err(e) = parse_utc(utc) {
        c.push(name, format!("{label}: {e}"));
    }
}

/// The upper end `hi` of a range must be finite and above its finite lower end `lo`.
fn range_key(c: &mut Checks, name: &str, (lo, hi): (f64, f64), allowed: &str) {
    c.require(name, hi, lo.is_finite() && hi > lo, allowed);
}

impl MissionConfig {
    /// Epochs that parse, a launch 30 to 1500 days before entry, a site latitude in (-90, 90)
    /// deg.
    fn validate_into(&self, mut c: Checks) {
        for (name, utc) in [
            ("entry_utc", &self.entry_utc),
            ("launch_utc", &self.launch_utc),
        ] {
            let label = c.key(name);
            utc_key(&mut c, name, &label, utc);
        }
        let launch = utc_tdb_s("mission.launch_utc", &self.launch_utc);
        let entry = utc_tdb_s("mission.entry_utc", &self.entry_utc);
        if let (Ok(l), Ok(e)) = (launch, entry) {
            let days = (e - l) / SECONDS_PER_DAY;
            if !(30.0..=1500.0).contains(&days) {
                let message = format!(
                    "must be 30 to 1500 days before mission.entry_utc (an Earth-Mars transfer; got {days:.1} days)"
                );
                c.push("launch_utc", message);
            }
        }
        let latitude = Rule::open(-90.0, 90.0, "a latitude in (-90, 90) deg");
        check_field!(c, self.site_lat_deg, latitude);
        check_field!(c, self.site_lon_deg, Rule::FINITE);
    }
}

impl TimelineConfig {
    /// A start within 12 h before entry, an end within 12 h after touchdown, a step in (0, 60]
    /// s giving at most [`MAX_GRID_SAMPLES`] samples over the timeline's longest `span` (see
    /// [`TimelineConfig::span`]), the relay after the start.
    fn validate_into(&self, mut c: Checks, span: &Span) {
        check_field!(c, self.start_s, BEFORE_ENTRY);
        check_field!(c, self.after_touchdown_s, HALF_DAY);
        check_field!(c, self.step_s, STEP_S);
        grid_key(&mut c, "step_s", self.step_s, span);
        let after_start = Rule::at_least(self.start_s, "finite and >= timeline.start_s");
        check_field!(c, self.relay_start_s, after_start);
    }

    /// The longest span of a grid from `from_s` (s since entry, the key `from`) to the
    /// timeline's end: `latest_touchdown_s` + `after_touchdown_s` (NaN when the start or the
    /// end is out of its range: their checks report).
    fn span(&self, from_s: f64, latest_touchdown_s: f64, from: &str) -> Span {
        let in_range = BEFORE_ENTRY.holds(self.start_s) && HALF_DAY.holds(self.after_touchdown_s);
        let s = if in_range {
            latest_touchdown_s + self.after_touchdown_s - from_s
        } else {
            f64::NAN
        };
        let what = format!(
            "the {s:.0} s from {from} to the latest touchdown ({latest_touchdown_s:.0} s after entry: twice edl.max_flight_s, the heat-shield delay and the slowest powered descent) + timeline.after_touchdown_s"
        );
        Span { s, what }
    }
}

impl TransmitterConfig {
    /// A radio frequency from VHF to Ka band, a spacecraft's output power, non-negative losses,
    /// patterns that load, an ordered plasma window.
    fn validate_into(&self, mut c: Checks) {
        let band = Rule::closed(
            30e6,
            40e9,
            "in [3e7, 4e10] Hz (30 MHz VHF to 40 GHz Ka band)",
        );
        check_field!(c, self.frequency_hz, band);
        let power = Rule::closed(-30.0, 60.0, "in [-30, 60] dBm (1 uW to 1 kW)");
        check_field!(c, self.tx_power_dbm, power);
        check_field!(c, self.tx_circuit_loss_db, LOSS_DB);
        pattern_key(&mut c, "wpa_pattern", &self.wpa_pattern);
        pattern_key(&mut c, "helix_pattern", &self.helix_pattern);
        let p = &self.plasma;
        let mut s = c.section("plasma");
        let ordered = p.start_s.is_finite() && p.end_s >= p.start_s;
        s.require("end_s", p.end_s, ordered, "finite and >= plasma.start_s");
        check_field!(s, p.attenuation_db, LOSS_DB);
    }
}

impl ReceiverConfig {
    /// A pattern that loads, non-negative losses, a finite threshold.
    fn validate_into(&self, mut c: Checks) {
        pattern_key(&mut c, "pattern", &self.pattern);
        check_field!(c, self.rx_circuit_loss_db, LOSS_DB);
        check_field!(c, self.polarization_loss_db, LOSS_DB);
        check_field!(c, self.other_loss_db, LOSS_DB);
        check_field!(c, self.threshold_dbm, Rule::FINITE);
    }
}

/// The checks every asset shares: its receiver, and a name that can enter file, column and
/// topic names and is distinct from every earlier asset's ([`marsnet_output::names`]; `names`
/// holds their keys).
fn asset_into(c: &mut Checks, names: &mut BTreeSet<String>, name: &str, receiver: &ReceiverConfig) {
    receiver.validate_into(c.section("receiver"));
    if let Some(problem) = marsnet_output::names::check_name(name, names) {
        c.push("name", problem);
    }
}

impl OrbiterConfig {
    /// Periapsis above 50 km, apoapsis not below it, LTAN in [0, 24) h (`names`: see
    /// [`asset_into`]).
    fn validate_into(&self, mut c: Checks, names: &mut BTreeSet<String>) {
        let above_50 = Rule::above(50.0, "finite and > 50 km");
        check_field!(c, self.periapsis_altitude_km, above_50);
        let rp = self.periapsis_altitude_km;
        let above_rp = Rule::at_least(rp, "finite and >= periapsis_altitude_km");
        check_field!(c, self.apoapsis_altitude_km, above_rp);
        check_field!(c, self.ltan_h, Rule::right_open(0.0, 24.0, "in [0, 24) h"));
        check_field!(c, self.argp_deg, Rule::FINITE);
        check_field!(c, self.mean_anomaly_at_entry_deg, Rule::FINITE);
        asset_into(&mut c, names, &self.name, &self.receiver);
    }
}

impl FlybyConfig {
    /// A B-plane aimpoint off the centre, finite epochs (`names`: see [`asset_into`]).
    fn validate_into(&self, mut c: Checks, names: &mut BTreeSet<String>) {
        let b = self.b_r_km.hypot(self.b_t_km);
        c.require("b_r_km", self.b_r_km, b > 0.0, "finite, with |B| > 0");
        check_field!(c, self.b_t_km, Rule::FINITE);
        check_field!(c, self.periapsis_after_entry_s, Rule::FINITE);
        check_field!(c, self.boresight_reference_s, Rule::FINITE);
        asset_into(&mut c, names, &self.name, &self.receiver);
    }
}

impl StationConfig {
    /// A latitude in [-90, 90] deg, an elevation mask in (-90, 90) deg (`names`: see
    /// [`asset_into`]).
    fn validate_into(&self, mut c: Checks, names: &mut BTreeSet<String>) {
        let latitude = Rule::closed(-90.0, 90.0, "a latitude in [-90, 90] deg");
        check_field!(c, self.lat_deg, latitude);
        check_field!(c, self.lon_deg, Rule::FINITE);
        check_field!(c, self.height_m, Rule::FINITE);
        check_field!(c, self.elevation_mask_deg, ELEVATION);
        asset_into(&mut c, names, &self.name, &self.receiver);
    }
}

impl DteConfig {
    /// At most [`MAX_DTE_CASES`] entry epochs that parse, each within
    /// [`MAX_DTE_ENTRY_OFFSET_DAYS`] of the mission's `entry_tdb_s` (when it parses) and 30 to
    /// 1500 days after its launch date (`YYYY-MM-DD`), a set
    /// elevation, a search up to 48 h, a step in (0, 3600] s with at most [`MAX_GRID_SAMPLES`]
    /// samples over the timeline's `span`.
    fn validate_into(&self, mut c: Checks, entry_tdb_s: Option<f64>, span: &Span) {
        let n = self.cases.len();
        c.require("cases", n, n <= MAX_DTE_CASES, "at most 1000 launch dates");
        for (i, case) in self.cases.iter().enumerate() {
            let name = format!("cases[{i}].entry_utc");
            utc_key(&mut c, &name, "entry_utc", &case.entry_utc);
            let t = parse_utc(&case.entry_utc).map(tdb_seconds_j2000).ok();
            if let (Some(t), Some(entry)) = (t, entry_tdb_s) {
                let days = (t - entry) / SECONDS_PER_DAY;
                if days.abs() > MAX_DTE_ENTRY_OFFSET_DAYS {
                    let message = format!(
                        "must be within 366 days of mission.entry_utc (the run tabulates the ephemeris hourly over every entry epoch; got {days:.1} days)"
                    );
                    c.push(name, message);
                }
            }
            // The date's launch must start an Earth-Mars transfer to its entry (the arrival
            // chain's Lambert arc, the n-body approach's ephemeris span).
            let launch = parse_utc(&format!("{}T00:00:00 UTC", case.launch_date));
            let name = format!("cases[{i}].launch_date");
            match (launch.map(tdb_seconds_j2000), t) {
                (Err(e), _) => c.push(name, format!("a date YYYY-MM-DD: {e}")),
                (Ok(l), Some(t)) => {
                    let days = (t - l) / SECONDS_PER_DAY;
                    if !(30.0..=1500.0).contains(&days) {
                        let message = format!(
                            "must be 30 to 1500 days before its entry_utc (an Earth-Mars transfer; got {days:.1} days)"
                        );
                        c.push(name, message);
                    }
                }
                (Ok(_), None) => {}
            }
        }
        check_field!(c, self.set_elevation_deg, ELEVATION);
        let search = Rule::left_open(0.0, 48.0, "in (0, 48] h");
        check_field!(c, self.set_search_h, search);
        let step = Rule::left_open(0.0, 3600.0, "in (0, 3600] s");
        check_field!(c, self.sub_mars_step_s, step);
        grid_key(&mut c, "sub_mars_step_s", self.sub_mars_step_s, span);
    }
}

impl PhasingConfig {
    /// The map's row mean anomalies, deg: `rows` points from `mean_anomaly_min_deg` to
    /// `mean_anomaly_max_deg`.
    pub fn rows_deg(&self) -> Vec<f64> {
        let (m0, m1, n) = (
            self.mean_anomaly_min_deg,
            self.mean_anomaly_max_deg,
            self.rows,
        );
        (0..n)
            .map(|i| m0 + (m1 - m0) * i as f64 / (n.max(2) - 1) as f64)
            .collect()
    }

    /// The map and its window in `scenario`: `orbiter` must name one of its orbiters, the
    /// elevation must hold for at most its timeline's `after_touchdown_s`.
    fn validate_into(&self, mut c: Checks, scenario: &LinkScenario) {
        if !scenario.orbiters.iter().any(|o| o.name == self.orbiter) {
            let message = format!("must name an [[orbiter]] (got `{}`)", self.orbiter);
            c.push("orbiter", message);
        }
        let anomalies = (self.mean_anomaly_min_deg, self.mean_anomaly_max_deg);
        let allowed = "finite and > mean_anomaly_min_deg";
        range_key(&mut c, "mean_anomaly_max_deg", anomalies, allowed);
        let sides = [("rows", self.rows), ("columns", self.columns)];
        for (name, n) in sides {
            c.require(name, n, (2..=4000).contains(&n), "in 2..=4000");
        }
        let sized = sides.iter().all(|(_, n)| (2..=4000).contains(n));
        if sized && self.rows * self.columns > MAX_PHASING_CELLS {
            let allowed = format!(
                "at most {} with {} phasing.columns (at most 1000000 map cells)",
                MAX_PHASING_CELLS / self.columns,
                self.columns
            );
            c.require("rows", self.rows, false, &allowed);
        }
        let allowed = "finite, >= 0 and <= timeline.after_touchdown_s";
        let through = Rule::closed(0.0, scenario.timeline.after_touchdown_s, allowed);
        check_field!(c, self.elevation_through_s, through);
        let fov = Rule::left_open(0.0, 180.0, "in (0, 180] deg");
        check_field!(c, self.field_of_view_deg, fov);
        let half = self.mismatch_half_width_deg;
        let band_ok = half >= 0.0 && self.mismatch_cone_deg.is_finite();
        let allowed = "finite and >= 0 (with a finite mismatch_cone_deg)";
        c.require("mismatch_half_width_deg", half, band_ok, allowed);
        let margin = Rule::non_negative("finite and >= 0 s");
        check_field!(c, self.timing_margin_s, margin);
        check_field!(c, self.elevation_mask_deg, ELEVATION);
        let bands = &self.elevation_bands_deg;
        if bands.windows(2).any(|w| w[1] <= w[0]) || bands.iter().any(|v| !v.is_finite()) {
            let message = "must be finite and strictly increasing";
            c.push("elevation_bands_deg", message);
        }
        let node = &self.node_band_h;
        let node_ok = node.is_empty()
            || (node.len() == 2
                && node.iter().all(|h| (0.0..24.0).contains(h))
                && node[0] < node[1]);
        if !node_ok {
            let message = "must be empty or two increasing local times in [0, 24) h";
            c.push("node_band_h", message);
        }
    }
}

impl MarcoMapConfig {
    /// The map of a flyby among `flybys`: increasing B·R and B·T ranges, 2 to 1000 points, a
    /// step in (0, 60] s with at most [`MAX_GRID_SAMPLES`] samples over `span` (from the relay
    /// start) and at most [`MAX_MAP_EVALUATIONS`] evaluations.
    fn validate_into(&self, mut c: Checks, flybys: &[FlybyConfig], span: &Span) {
        if !flybys.iter().any(|f| f.name == self.flyby) {
            let message = format!("must name a [[flyby]] (got `{}`)", self.flyby);
            c.push("flyby", message);
        }
        let b_r = (self.b_r_min_km, self.b_r_max_km);
        range_key(&mut c, "b_r_max_km", b_r, "finite and > b_r_min_km");
        let b_t = (self.b_t_min_km, self.b_t_max_km);
        range_key(&mut c, "b_t_max_km", b_t, "finite and > b_t_min_km");
        let points = (2..=1000).contains(&self.points);
        c.require("points", self.points, points, "in 2..=1000");
        let percentile = Rule::closed(0.0, 100.0, "in [0, 100] %");
        check_field!(c, self.clock_percentile, percentile);
        check_field!(c, self.step_s, STEP_S);
        grid_key(&mut c, "step_s", self.step_s, span);
        let samples = span.samples(self.step_s);
        let nodes = (self.points * self.points) as f64;
        let sampled = STEP_S.holds(self.step_s) && samples <= MAX_GRID_SAMPLES;
        if points && sampled && nodes * samples > MAX_MAP_EVALUATIONS {
            let most = (MAX_MAP_EVALUATIONS / samples).sqrt().floor();
            let allowed = format!(
                "at most {most} with {samples:.0} map samples (points² × samples at most 5e8 link evaluations)"
            );
            c.require("points", self.points, false, &allowed);
        }
    }
}

impl McConfig {
    /// Case count (with `traces_per_case` case-trace values each, at most
    /// [`MAX_TRACE_VALUES`] in all), a window of at least the timeline's `step_s`, bounded
    /// 3σ's, beards and amplitudes, uniform fractions in [0, 0.5), the atmosphere dispersion's
    /// keys.
    fn validate_into(&self, mut c: Checks, step_s: f64, traces_per_case: f64) {
        let cases = (1..=1_000_000).contains(&self.cases);
        c.require("cases", self.cases, cases, "in 1..=1000000");
        let per_case = traces_per_case > 0.0;
        if cases && per_case && self.cases as f64 * traces_per_case > MAX_TRACE_VALUES {
            let allowed = format!(
                "at most {:.0} with {traces_per_case:.0} case-trace values per case (assets × timeline samples; at most 1e9 values, 4 GB)",
                (MAX_TRACE_VALUES / traces_per_case).floor()
            );
            c.require("cases", self.cases, false, &allowed);
        }
        let window = Rule::at_least(step_s, "finite and >= timeline.step_s");
        check_field!(c, self.window_s, window);
        check_field!(c, self.beard_wpa_db, BEARD_DB);
        check_field!(c, self.beard_helix_db, BEARD_DB);
        check_field!(c, self.entry_fpa_3sigma_deg, ANGLE_3SIGMA);
        check_field!(c, self.entry_heading_3sigma_deg, ANGLE_3SIGMA);
        let speed = Rule::right_open(0.0, 1000.0, "in [0, 1000) m/s");
        check_field!(c, self.entry_speed_3sigma_m_s, speed);
        check_field!(c, self.entry_time_3sigma_s, TIME_3SIGMA);
        let wrist = Rule::closed(0.0, 90.0, "in [0, 90] deg");
        check_field!(c, self.wrist_amplitude_max_deg, wrist);
        check_field!(c, self.orbiter_timing_3sigma_s, TIME_3SIGMA);
        let b = Rule::closed(0.0, 10_000.0, "in [0, 10000] km");
        check_field!(c, self.flyby_b_3sigma_km, b);
        check_field!(c, self.flyby_time_3sigma_s, TIME_3SIGMA);
        check_field!(c, self.aeroshell_cd_uniform_fraction, FRACTION);
        check_field!(c, self.parachute_cd_uniform_fraction, FRACTION);
        check_field!(c, self.trigger_3sigma_fraction, FRACTION);
        let (kind, ensembles, kl_model) = (self.atmosphere, &self.ensembles, &self.kl_model);
        dispersion::validate_into(c.problems(), kind, ensembles, kl_model);
    }
}

/// Flight searched per EDL phase (entry to the parachute trigger, heat-shield jettison to
/// separation): a Mars EDL phase lasts minutes (InSight: ~3.5 min to the parachute).
const MAX_FLIGHT: Rule = Rule::left_open(0.0, 3600.0, "in (0, 3600] s");
/// Heat-shield jettison after the parachute (InSight: 15 s).
const HEATSHIELD_DELAY: Rule = Rule::closed(0.0, 600.0, "in [0, 600] s");
/// Lander separation height above the surface (InSight: 1010 m).
const SEPARATION_HEIGHT: Rule = Rule::left_open(0.0, 20_000.0, "in (0, 20000] m");
/// Touchdown speeds: slower than 0.1 m/s is no landing system (MSL: 0.75 m/s, InSight 2.4 m/s);
/// it also sets the longest powered descent.
const TOUCHDOWN_SPEED: Rule = Rule::closed(0.1, 100.0, "in [0.1, 100] m/s");
/// The EDL integrator's tolerances, with the integrator's own requirements and the `target`
/// scenario's ranges: rtol in (0, 1e-2), positive absolute tolerances and largest step,
/// events located to at most 1 ms.
fn tolerances_into(mut c: Checks, t: &marsnet_dynamics::trajectory::Tolerances) {
    check_field!(c, t.rtol, Rule::open(0.0, 1e-2, "finite, within (0, 1e-2)"));
    check_field!(c, t.atol_position_m, Rule::positive("finite and > 0 m"));
    check_field!(c, t.atol_velocity_m_s, Rule::positive("finite and > 0 m/s"));
    check_field!(c, t.max_step_s, Rule::positive("finite and > 0 s"));
    let events = Rule::left_open(0.0, 1e-3, "finite, within (0, 1e-3] s (events to <= 1 ms)");
    check_field!(c, t.event_time_tol_s, events);
}

/// What the scenario adds to [`EdlConfig::validate`] for `edl`: the entry interface, the
/// integrator tolerances, a flight search of at most 1 h per phase, an output step in (0, 60]
/// s with at most [`MAX_GRID_SAMPLES`] samples up to `latest_touchdown_s`, a touchdown speed
/// of at least 0.1 m/s (it sets the longest powered descent), a nose radius in (0, 100] m.
fn edl_into(mut c: Checks, edl: &EdlConfig, latest_touchdown_s: f64) {
    edl.entry.interface.validate_into(c.section("entry"));
    tolerances_into(c.section("tolerances"), &edl.tolerances);
    check_field!(c, edl.max_flight_s, MAX_FLIGHT);
    check_field!(c, edl.output_step_s, STEP_S);
    let span = Span {
        s: latest_touchdown_s,
        what: format!("the {latest_touchdown_s:.0} s from entry to the latest touchdown"),
    };
    grid_key(&mut c, "output_step_s", edl.output_step_s, &span);
    let seq = &edl.sequence;
    let mut s = c.section("sequence");
    check_field!(s, seq.heatshield_delay_s, HEATSHIELD_DELAY);
    check_field!(s, seq.separation_height_m, SEPARATION_HEIGHT);
    let pd = &edl.powered_descent;
    let mut p = c.section("powered_descent");
    check_field!(p, pd.touchdown_speed_m_s, TOUCHDOWN_SPEED);
    let shell = &edl.aeroshell;
    let mut a = c.section("aeroshell");
    check_field!(a, shell.nose_radius_m, NOSE_RADIUS);
}

/// A heat shield's nose radius (the Sutton–Graves heating): a spherical nose, from a sharp
/// cone's millimetres to a blunt capsule's metres (Apollo 4.7 m; InSight 0.66 m).
const NOSE_RADIUS: Rule = Rule::left_open(0.0, 100.0, "in (0, 100] m");

impl LinkScenario {
    /// The latest touchdown the EDL allows, s after entry: the grids' span before the EDL is
    /// flown. Entry to the parachute trigger and heat-shield jettison to separation each search
    /// at most `edl.max_flight_s`, the heat-shield delay is fixed, and the kinematic powered
    /// descent from the separation height takes at most 2 × height / touchdown speed.
    pub fn latest_touchdown_s(&self) -> f64 {
        let e = &self.edl;
        let descent = 2.0 * e.sequence.separation_height_m / e.powered_descent.touchdown_speed_m_s;
        2.0 * e.max_flight_s + e.sequence.heatshield_delay_s + descent
    }

    /// [`LinkScenario::latest_touchdown_s`] when the keys it depends on are in their ranges,
    /// else NaN (the grids' sample counts then go unchecked: those keys' checks report).
    fn checked_latest_touchdown_s(&self) -> f64 {
        let (e, seq) = (&self.edl, &self.edl.sequence);
        let in_range = MAX_FLIGHT.holds(e.max_flight_s)
            && HEATSHIELD_DELAY.holds(seq.heatshield_delay_s)
            && SEPARATION_HEIGHT.holds(seq.separation_height_m)
            && TOUCHDOWN_SPEED.holds(e.powered_descent.touchdown_speed_m_s);
        if in_range {
            self.latest_touchdown_s()
        } else {
            f64::NAN
        }
    }

    /// Case-trace values of one `link mc` case: assets × `timeline` samples (NaN unless the
    /// timeline's step and sample count are in range: their checks report).
    fn traces_per_case(&self, timeline: &Span) -> f64 {
        let assets = self.orbiters.len() + self.flybys.len() + self.stations.len();
        let samples = timeline.samples(self.timeline.step_s);
        if STEP_S.holds(self.timeline.step_s) && samples <= MAX_GRID_SAMPLES {
            assets as f64 * samples
        } else {
            f64::NAN
        }
    }

    /// At most [`MAX_ASSETS_PER_KIND`] orbiters, flybys and stations each.
    fn asset_counts_into(&self, c: &mut Checks) {
        let lists = [
            ("orbiter", self.orbiters.len()),
            ("flyby", self.flybys.len()),
            ("station", self.stations.len()),
        ];
        for (name, n) in lists {
            let allowed = format!("at most 100 [[{name}]] tables");
            c.require(name, n, n <= MAX_ASSETS_PER_KIND, &allowed);
        }
    }

    /// `orbiter_gravity` must name a Mars constants set.
    fn gravity_into(&self, c: &mut Checks) {
        if marsnet_dynamics::mars::set(&self.orbiter_gravity).is_none() {
            let known: Vec<_> = marsnet_dynamics::mars::SETS
                .iter()
                .map(|s| s.name)
                .collect();
            let message = format!(
                "unknown Mars constants set `{}`; known: {}",
                self.orbiter_gravity,
                known.join(", ")
            );
            c.push("orbiter_gravity", message);
        }
    }
}

impl Validate for LinkScenario {
    fn validate(&self) -> Vec<Invalid> {
        Checks::collect(|c| {
            self.mission.validate_into(c.section("mission"));
            self.arrival.validate_into(c.section("arrival"));
            let touchdown = self.checked_latest_touchdown_s();
            let t = &self.timeline;
            let timeline = t.span(t.start_s, touchdown, "timeline.start_s");
            t.validate_into(c.section("timeline"), &timeline);
            if let Err(e) = self.edl.validate() {
                c.section("edl").push(e.field(), e.to_string());
            }
            edl_into(c.section("edl"), &self.edl, touchdown);
            self.transmitter.validate_into(c.section("transmitter"));
            self.gravity_into(c);
            let mut names = BTreeSet::new();
            for (i, o) in self.orbiters.iter().enumerate() {
                o.validate_into(c.section(format!("orbiter[{i}]")), &mut names);
            }
            for (i, f) in self.flybys.iter().enumerate() {
                f.validate_into(c.section(format!("flyby[{i}]")), &mut names);
            }
            for (i, s) in self.stations.iter().enumerate() {
                s.validate_into(c.section(format!("station[{i}]")), &mut names);
            }
            self.asset_counts_into(c);
            let entry = self.entry_tdb_s().ok();
            self.dte.validate_into(c.section("dte"), entry, &timeline);
            self.phasing.validate_into(c.section("phasing"), self);
            let relay = t.span(t.relay_start_s, touchdown, "timeline.relay_start_s");
            self.marco_map
                .validate_into(c.section("marco_map"), &self.flybys, &relay);
            self.doppler.validate_into(c.section("doppler"));
            let traces = self.traces_per_case(&timeline);
            self.mc.validate_into(c.section("mc"), t.step_s, traces);
        })
    }

    fn resolve_paths(&mut self, base: &std::path::Path) {
        let fix = |s: &mut String| {
            if !s.starts_with("builtin:") && std::path::Path::new(s.as_str()).is_relative() {
                *s = base.join(&*s).to_string_lossy().into_owned();
            }
        };
        fix(&mut self.transmitter.wpa_pattern);
        fix(&mut self.transmitter.helix_pattern);
        for o in &mut self.orbiters {
            fix(&mut o.receiver.pattern);
        }
        for f in &mut self.flybys {
            fix(&mut f.receiver.pattern);
        }
        for s in &mut self.stations {
            fix(&mut s.receiver.pattern);
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    /// The embedded `insight-2018` file spells out the defaults (truth: `Default`).
    #[test]
    fn embedded_insight_equals_default() {
        let text = include_str!("../../../configs/scenarios/insight-2018.toml");
        let sc: LinkScenario = toml::from_str(text).unwrap();
        assert_eq!(sc, LinkScenario::default());
        assert!(sc.validate().is_empty(), "{:?}", sc.validate());
    }

    /// Every builtin pattern loads; an unknown one lists the known names.
    #[test]
    fn builtin_patterns() {
        for (n, _) in BUILTIN_PATTERNS {
            load_pattern(&format!("builtin:{n}")).unwrap();
        }
        let e = load_pattern("builtin:nope").unwrap_err();
        assert!(e.to_string().contains("wpa-insight-standin"), "{e}");
    }

    /// Bad values name their keys.
    #[test]
    fn invalid_values_are_located() {
        let mut sc = LinkScenario::default();
        sc.timeline.step_s = 0.0;
        sc.orbiters[0].ltan_h = 25.0;
        sc.phasing.orbiter = "ODY".into();
        sc.flybys[1].receiver.pattern = "builtin:x".into();
        sc.dte.cases[0].launch_date = "2014-01-01".into();
        sc.dte.cases[1].launch_date = "May 6".into();
        sc.arrival.entry_fpa_deg = 0.0;
        let keys: Vec<String> = sc.validate().into_iter().map(|i| i.key).collect();
        for k in [
            "dte.cases[0].launch_date",
            "dte.cases[1].launch_date",
            "arrival.entry_fpa_deg",
            "timeline.step_s",
            "orbiter[0].ltan_h",
            "phasing.orbiter",
            "flyby[1].receiver.pattern",
        ] {
            assert!(keys.iter().any(|x| x == k), "{k} not in {keys:?}");
        }
    }
}
