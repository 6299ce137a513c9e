//! Per-trial records and their CSV form (`trials.csv`), the unit that shards are merged from.
//!
//! Every number is written in Rust's shortest round-trip form and read back exactly, so the
//! statistics of merged shards equal those of the unsharded run bit for bit.

use std::fmt::Write as _;

use marsnet_dynamics::sphere::LatLon;
use serde::Serialize;

use super::draws::{AtmosphereDraw, Draws};

/// How a trial ended.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize)]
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
}

impl TrialRecord {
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

fn num(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else {
        format!("{v}")
    }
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
            num(r.center_error_km),
            num(r.shape_error_km),
            num(r.min_separation_km),
            num(r.max_separation_km),
            num(r.avg_separation_km),
        ];
        for k in 0..probes.len() {
            match r.sites_deg.get(k) {
                Some(site) => {
                    cells.push(num(site[0]));
                    cells.push(num(site[1]));
                }
                None => {
                    cells.push(String::new());
                    cells.push(String::new());
                }
            }
        }
        cells.push(r.atm_profile.to_string());
        cells.push(num(r.dfpa_deg));
        cells.push(num(r.dspeed_m_s));
        cells.extend(r.beta_factor.iter().map(|v| num(*v)));
        cells.extend(r.vj_factor.iter().map(|v| num(*v)));
        cells.push(format!("\"{}\"", r.message.replace('"', "'")));
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

/// Parse `trials.csv` written by [`to_csv`]; `source` names the file in errors.
pub fn from_csv(text: &str, source: &str) -> Result<(Vec<String>, Vec<TrialRecord>), String> {
    let mut lines = text.lines();
    let header = lines
        .next()
        .ok_or_else(|| format!("{source}: empty file"))?;
    let cols: Vec<&str> = header.split(',').collect();
    let probes: Vec<String> = cols
        .iter()
        .filter_map(|c| c.strip_prefix("lat_").and_then(|c| c.strip_suffix("_deg")))
        .map(str::to_string)
        .collect();
    if csv_header(&probes) != header {
        return Err(format!(
            "{source}: not a marsnet target mc trials.csv (unexpected header)"
        ));
    }
    let n = probes.len();
    let mut out = Vec::new();
    for (i, line) in lines.enumerate() {
        let lineno = i + 2;
        let (fields, message) = match line.find(",\"") {
            Some(q) => (&line[..q], line[q + 2..].trim_end_matches('"').to_string()),
            None => return Err(format!("{source}, line {lineno}: missing message column")),
        };
        let f: Vec<&str> = fields.split(',').collect();
        let expected = 7 + 2 * n + 3 + 2 * n;
        if f.len() != expected {
            return Err(format!(
                "{source}, line {lineno}: {} fields, expected {expected}",
                f.len()
            ));
        }
        let p = |k: usize| -> Result<f64, String> {
            if f[k].is_empty() {
                Ok(f64::NAN)
            } else {
                f[k].parse::<f64>().map_err(|e| {
                    format!(
                        "{source}, line {lineno}, column {}: `{}`: {e}",
                        cols[k], f[k]
                    )
                })
            }
        };
        let status = match f[1] {
            "ok" => TrialStatus::Ok,
            "missed" => TrialStatus::Missed,
            "failed" => TrialStatus::Failed,
            other => return Err(format!("{source}, line {lineno}: unknown status `{other}`")),
        };
        let mut sites = Vec::new();
        if status == TrialStatus::Ok {
            for k in 0..n {
                sites.push([p(7 + 2 * k)?, p(8 + 2 * k)?]);
            }
        }
        let base = 7 + 2 * n;
        out.push(TrialRecord {
            trial: f[0]
                .parse()
                .map_err(|e| format!("{source}, line {lineno}: trial index: {e}"))?,
            status,
            center_error_km: p(2)?,
            shape_error_km: p(3)?,
            min_separation_km: p(4)?,
            max_separation_km: p(5)?,
            avg_separation_km: p(6)?,
            sites_deg: sites,
            atm_profile: f[base]
                .parse()
                .map_err(|e| format!("{source}, line {lineno}: atm_profile: {e}"))?,
            dfpa_deg: p(base + 1)?,
            dspeed_m_s: p(base + 2)?,
            beta_factor: (0..n).map(|k| p(base + 3 + k)).collect::<Result<_, _>>()?,
            vj_factor: (0..n)
                .map(|k| p(base + 3 + n + k))
                .collect::<Result<_, _>>()?,
            message,
        });
    }
    Ok((probes, out))
}
