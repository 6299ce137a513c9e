//! Per-trial records, the unit that shards are merged from (serde: the engine keeps a shard's
//! records in `records.msgpack`, bit for bit), and their CSV form (`trials.csv`, every number
//! in Rust's shortest round-trip form).

use std::fmt::Write as _;

use marsnet_dynamics::loads::FlightLoads;
use marsnet_dynamics::sphere::LatLon;
use marsnet_engine::{all_within, within};
use marsnet_output::csv::number_cell;
use serde::{Deserialize, Serialize};

use crate::mc::draws::{AtmosphereDraw, Draws};
use crate::tables::loads as load_columns;

/// How a trial ended.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrialStatus {
    /// Every probe landed.
    Ok,
    /// A probe missed the planet.
    Missed,
    /// A propagation failed.
    Failed,
}

impl TrialStatus {
    fn as_str(&self) -> &'static str {
        match self {
            TrialStatus::Ok => "ok",
            TrialStatus::Missed => "missed",
            TrialStatus::Failed => "failed",
        }
    }
}

/// One trial's results and inputs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrialRecord {
    /// Trial index.
    pub trial: u64,
    /// Outcome.
    pub status: TrialStatus,
    /// ε_c, km (NaN unless ok).
    pub center_error_km: f64,
    /// ε_s, km (NaN unless ok).
    pub shape_error_km: f64,
    /// Smallest pairwise distance, km.
    pub min_separation_km: f64,
    /// Largest pairwise distance, km.
    pub max_separation_km: f64,
    /// Mean pairwise distance, km.
    pub avg_separation_km: f64,
    /// Landing sites (lat, lon) in deg, probe order (empty unless ok).
    pub sites_deg: Vec<[f64; 2]>,
    /// Ensemble profile index (−1 when not drawn from an ensemble).
    pub atm_profile: i64,
    /// Entry flight-path angle offset, deg.
    pub dfpa_deg: f64,
    /// Entry speed offset, m/s.
    pub dspeed_m_s: f64,
    /// β multipliers.
    pub beta_factor: Vec<f64>,
    /// Jettison-speed multipliers.
    pub vj_factor: Vec<f64>,
    /// What went wrong (missed probe or error), empty when ok.
    pub message: String,
    /// Entry loads of each probe's flight, probe order (empty unless ok).
    pub loads: Vec<FlightLoads>,
}

/// The longest distance on Mars's surface (half a great circle of the 3396.19 km sphere,
/// rounded up), km: the bound of every error and separation a record holds.
const MAX_SURFACE_KM: f64 = 10_700.0;

impl TrialRecord {
    /// Whether the record's values are physical (a record read back from a shard): errors and
    /// separations on Mars's surface for a landed trial, latitudes and longitudes in range,
    /// dispersion factors and offsets finite and bounded.
    ///
    /// # Errors
    /// The first field out of range, with its value and the range.
    pub fn check(&self) -> Result<(), String> {
        if self.status == TrialStatus::Ok {
            within("center_error_km", self.center_error_km, 0.0, MAX_SURFACE_KM)?;
            within("shape_error_km", self.shape_error_km, 0.0, MAX_SURFACE_KM)?;
            within(
                "min_separation_km",
                self.min_separation_km,
                0.0,
                MAX_SURFACE_KM,
            )?;
            within(
                "max_separation_km",
                self.max_separation_km,
                0.0,
                MAX_SURFACE_KM,
            )?;
            within(
                "avg_separation_km",
                self.avg_separation_km,
                0.0,
                MAX_SURFACE_KM,
            )?;
            for (i, [lat, lon]) in self.sites_deg.iter().enumerate() {
                within(&format!("sites_deg[{i}].lat"), *lat, -90.0, 90.0)?;
                within(&format!("sites_deg[{i}].lon"), *lon, -360.0, 360.0)?;
            }
            for (i, l) in self.loads.iter().enumerate() {
                check_loads(&format!("loads[{i}]"), l)?;
            }
        }
        within("dfpa_deg", self.dfpa_deg, -90.0, 90.0)?;
        within("dspeed_m_s", self.dspeed_m_s, -1e4, 1e4)?;
        all_within("beta_factor", &self.beta_factor, 0.0, 100.0)?;
        all_within("vj_factor", &self.vj_factor, 0.0, 100.0)
    }

    /// A record for trial `trial` with its inputs.
    pub fn new(trial: u64, draws: &Draws) -> Self {
        Self {
            trial,
            status: TrialStatus::Ok,
            center_error_km: f64::NAN,
            shape_error_km: f64::NAN,
            min_separation_km: f64::NAN,
            max_separation_km: f64::NAN,
            avg_separation_km: f64::NAN,
            sites_deg: Vec::new(),
            atm_profile: match draws.atmosphere {
                AtmosphereDraw::Profile(k) => k as i64,
                _ => -1,
            },
            dfpa_deg: draws.dfpa_rad.to_degrees(),
            dspeed_m_s: draws.dspeed_m_s,
            beta_factor: draws.beta_factor.clone(),
            vj_factor: draws.vj_factor.clone(),
            message: String::new(),
            loads: Vec::new(),
        }
    }

    /// Landing sites as `LatLon`.
    pub fn sites(&self) -> Vec<LatLon> {
        self.sites_deg
            .iter()
            .map(|s| LatLon::from_deg(s[0], s[1]))
            .collect()
    }
}

/// Bounds of a record's entry loads: non-negative and below what any entry reaches (1e6 g,
/// 1e9 Pa, 1e6 W/cm², 1e8 J/cm²); peak altitudes between −100 and 10000 km.
fn check_loads(key: &str, l: &FlightLoads) -> Result<(), String> {
    let bounds = [
        ("peak_deceleration_g", l.peak_deceleration_g, 1e6),
        ("peak_dynamic_pressure_pa", l.peak_dynamic_pressure_pa, 1e9),
        ("peak_heat_rate_w_cm2", l.peak_heat_rate_w_cm2, 1e6),
        ("heat_load_j_cm2", l.heat_load_j_cm2, 1e8),
    ];
    for (name, v, max) in bounds {
        within(&format!("{key}.{name}"), v, 0.0, max)?;
    }
    let altitude = l.peak_deceleration_altitude_km;
    if altitude.is_nan() {
        return Ok(());
    }
    within(
        &format!("{key}.peak_deceleration_altitude_km"),
        altitude,
        -100.0,
        10_000.0,
    )
}

/// The CSV header for `probes`.
pub fn csv_header(probes: &[String]) -> String {
    let mut h = String::from(
        "trial,status,center_error_km,shape_error_km,min_separation_km,max_separation_km,avg_separation_km",
    );
    for p in probes {
        let _ = write!(h, ",lat_{p}_deg,lon_{p}_deg");
    }
    h.push_str(",atm_profile,dfpa_deg,dspeed_m_s");
    for p in probes {
        let _ = write!(h, ",beta_factor_{p}");
    }
    for p in probes {
        let _ = write!(h, ",vj_factor_{p}");
    }
    h.push_str(",message");
    for p in probes {
        for c in load_columns::headers(p) {
            let _ = write!(h, ",{c}");
        }
    }
    h
}

/// Records as CSV text (header first).
pub fn to_csv(probes: &[String], records: &[TrialRecord]) -> String {
    let mut s = csv_header(probes);
    s.push('\n');
    for r in records {
        let mut cells = vec![
            r.trial.to_string(),
            r.status.as_str().to_string(),
            number_cell(r.center_error_km),
            number_cell(r.shape_error_km),
            number_cell(r.min_separation_km),
            number_cell(r.max_separation_km),
            number_cell(r.avg_separation_km),
        ];
        for k in 0..probes.len() {
            match r.sites_deg.get(k) {
                Some(site) => {
                    cells.push(number_cell(site[0]));
                    cells.push(number_cell(site[1]));
                }
                None => {
                    cells.push(String::new());
                    cells.push(String::new());
                }
            }
        }
        cells.push(r.atm_profile.to_string());
        cells.push(number_cell(r.dfpa_deg));
        cells.push(number_cell(r.dspeed_m_s));
        cells.extend(r.beta_factor.iter().map(|v| number_cell(*v)));
        cells.extend(r.vj_factor.iter().map(|v| number_cell(*v)));
        cells.push(format!("\"{}\"", r.message.replace('"', "'")));
        for k in 0..probes.len() {
            match r.loads.get(k) {
                Some(l) => cells.extend(l.values().map(number_cell)),
                None => cells.extend(FlightLoads::COLUMNS.map(|_| String::new())),
            }
        }
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}
