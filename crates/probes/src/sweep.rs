//! `target sweep`: landing sites of four probes jettisoned along ±θ̂ and ±ĥ (Albert & Schaub
//! Section III, Table 1, Figs. 1–2).
//!
//! For each case (jettison speed V_j, separation time t_sep before entry) the carrier is
//! back-propagated from the central entry state to t = −t_sep; four probes receive
//! V_j·(+θ̂), V_j·(−θ̂), V_j·(+ĥ), V_j·(−ĥ) in the carrier's RTN frame and fly to impact.
//! Reported: the landing sites and the minimum and maximum of the six pairwise great-circle
//! distances. Cases are the speed list at the fixed separation plus the separation list at the
//! fixed speed, merged and ordered by speed then separation time as in Table 1.

use marsnet_dynamics::body::SECONDS_PER_DAY;
use marsnet_dynamics::loads::FlightLoads;
use marsnet_dynamics::sphere::LatLon;
use nalgebra::Vector3;
use rayon::prelude::*;
use serde::Serialize;

use crate::central::SiteSummary;
use crate::delivery::{Carrier, Delivery, Outcome};
use crate::error::TargetError;
use crate::network::extreme_pairs;
use crate::scenario::{Models, SweepConfig};

/// The probes of a sweep case: name and unit jettison direction in RTN components.
pub const SWEEP_PROBES: [(&str, [f64; 3]); 4] = [
    ("+theta", [0.0, 1.0, 0.0]),
    ("-theta", [0.0, -1.0, 0.0]),
    ("+h", [0.0, 0.0, 1.0]),
    ("-h", [0.0, 0.0, -1.0]),
];

/// One sweep case.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SweepCase {
    /// Jettison speed, cm/s.
    pub vj_cm_s: f64,
    /// Separation time before entry, days.
    pub separation_days: f64,
}

/// A landing site of one probe.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProbeSite {
    /// Probe name (`+theta`, `-theta`, `+h`, `-h`, `nominal`).
    pub probe: String,
    /// Latitude, deg.
    pub lat_deg: f64,
    /// East longitude, deg.
    pub lon_deg: f64,
    /// Impact time, s after the central entry.
    pub impact_s: f64,
    /// Entry loads of the flight.
    pub loads: FlightLoads,
}

/// The result of one case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepRow {
    /// The case.
    #[serde(flatten)]
    pub case: SweepCase,
    /// Minimum pairwise distance, km.
    pub min_distance_km: f64,
    /// Maximum pairwise distance, km.
    pub max_distance_km: f64,
    /// Probes of the closest pair.
    pub min_pair: [String; 2],
    /// Probes of the farthest pair.
    pub max_pair: [String; 2],
    /// Landing sites in [`SWEEP_PROBES`] order.
    pub sites: Vec<ProbeSite>,
}

/// The sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepResult {
    /// Landing site of the central trajectory (entry state flown forward).
    pub nominal: ProbeSite,
    /// Rows in Table 1 order.
    pub rows: Vec<SweepRow>,
}

/// The cases of a sweep configuration, Table 1 order, duplicates removed.
pub fn cases(cfg: &SweepConfig) -> Vec<SweepCase> {
    let mut c: Vec<SweepCase> = cfg
        .speeds_cm_s
        .iter()
        .map(|&v| SweepCase {
            vj_cm_s: v,
            separation_days: cfg.speeds_separation_days,
        })
        .chain(cfg.separations_days.iter().map(|&d| SweepCase {
            vj_cm_s: cfg.separations_speed_cm_s,
            separation_days: d,
        }))
        .collect();
    c.sort_by(|a, b| {
        a.vj_cm_s
            .total_cmp(&b.vj_cm_s)
            .then(a.separation_days.total_cmp(&b.separation_days))
    });
    c.dedup();
    c
}

fn site(probe: &str, t_s: f64, s: LatLon, loads: FlightLoads) -> ProbeSite {
    ProbeSite {
        probe: probe.to_string(),
        lat_deg: s.lat_deg(),
        lon_deg: s.lon_deg(),
        impact_s: t_s,
        loads,
    }
}

/// Run the sweep (trajectories in parallel on the current rayon pool).
pub fn run(models: &Models, cfg: &SweepConfig) -> Result<SweepResult, TargetError> {
    let d = Delivery::new(models);
    let nominal = match d.fly(0.0, d.entry_state())? {
        Outcome::Landed {
            t_s,
            site: s,
            loads,
            ..
        } => site("nominal", t_s, s, loads),
        Outcome::Missed {
            periapsis_altitude_m,
        } => {
            return Err(TargetError::Missed {
                what: "the central entry trajectory".into(),
                periapsis_altitude_km: periapsis_altitude_m / 1000.0,
            });
        }
    };
    let cases = cases(cfg);
    // One back-propagation per distinct separation time.
    let mut seps: Vec<f64> = cases.iter().map(|c| c.separation_days).collect();
    seps.sort_by(f64::total_cmp);
    seps.dedup();
    let carriers: Vec<Carrier> = seps
        .par_iter()
        .map(|&days| d.carrier(-days * SECONDS_PER_DAY))
        .collect::<Result<_, _>>()?;
    let carrier_of = |days: f64| {
        let k = seps.partition_point(|&s| s < days);
        &carriers[k]
    };
    let jobs: Vec<(usize, usize)> = (0..cases.len())
        .flat_map(|c| (0..SWEEP_PROBES.len()).map(move |p| (c, p)))
        .collect();
    let landed: Vec<(f64, LatLon, FlightLoads)> = jobs
        .par_iter()
        .map(|&(c, p)| {
            let case = cases[c];
            let (name, dir) = SWEEP_PROBES[p];
            let vj = Vector3::from(dir) * (case.vj_cm_s / 100.0);
            let carrier = carrier_of(case.separation_days);
            let what = format!(
                "probe {name} at {} cm/s, E-{} days",
                case.vj_cm_s, case.separation_days
            );
            match d.jettison_rtn(carrier, &vj)? {
                Outcome::Landed {
                    t_s, site, loads, ..
                } => Ok((t_s, site, loads)),
                Outcome::Missed {
                    periapsis_altitude_m,
                } => Err(TargetError::Missed {
                    what,
                    periapsis_altitude_km: periapsis_altitude_m / 1000.0,
                }),
            }
        })
        .collect::<Result<_, TargetError>>()?;
    let radius = models.body.radius_m;
    let rows = cases
        .iter()
        .enumerate()
        .map(|(c, case)| {
            let chunk = &landed[c * SWEEP_PROBES.len()..(c + 1) * SWEEP_PROBES.len()];
            let sites: Vec<LatLon> = chunk.iter().map(|(_, s, _)| *s).collect();
            // SWEEP_PROBES has four entries, so there are always six pairs.
            let (min, max) = extreme_pairs(&sites, radius).expect("four sites have pairs");
            SweepRow {
                case: *case,
                min_distance_km: min.distance_m / 1000.0,
                max_distance_km: max.distance_m / 1000.0,
                min_pair: [SWEEP_PROBES[min.i].0.into(), SWEEP_PROBES[min.j].0.into()],
                max_pair: [SWEEP_PROBES[max.i].0.into(), SWEEP_PROBES[max.j].0.into()],
                sites: chunk
                    .iter()
                    .zip(SWEEP_PROBES.iter())
                    .map(|((t, s, l), (name, _))| site(name, *t, *s, *l))
                    .collect(),
            }
        })
        .collect();
    Ok(SweepResult { nominal, rows })
}

/// One row of `target sweep` in `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepRowSummary {
    /// Jettison speed, cm/s.
    pub vj_cm_s: f64,
    /// Separation time before entry, days.
    pub separation_days: f64,
    /// Smallest pairwise distance, km.
    pub min_distance_km: f64,
    /// Largest pairwise distance, km.
    pub max_distance_km: f64,
    /// The closest pair.
    pub min_pair: [String; 2],
    /// The farthest pair.
    pub max_pair: [String; 2],
    /// Landing sites (lat, lon), deg, in [`SWEEP_PROBES`] order.
    pub sites: Vec<[f64; 2]>,
    /// Impact times, s after entry, in [`SWEEP_PROBES`] order.
    pub impact_s: Vec<f64>,
    /// Entry loads of each flight, in [`SWEEP_PROBES`] order.
    pub loads: Vec<FlightLoads>,
}

/// The `results` of `summary.json` for `target sweep` (10-target.md contract:
/// `rows: [{vj_cm_s, separation_days, min_distance_km, max_distance_km, sites: [[lat_deg,
/// lon_deg], ...]}]`, plus the probe order, closest/farthest pairs and the nominal site).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepSummary {
    /// Probe names in site order.
    pub probes: Vec<&'static str>,
    /// The central landing site (no jettison).
    pub nominal_site: SiteSummary,
    /// One row per case.
    pub rows: Vec<SweepRowSummary>,
}

impl SweepSummary {
    /// The summary of a sweep.
    pub fn of(r: &SweepResult) -> Self {
        Self {
            probes: SWEEP_PROBES.iter().map(|(n, _)| *n).collect(),
            nominal_site: SiteSummary {
                lat_deg: r.nominal.lat_deg,
                lon_deg: r.nominal.lon_deg,
                impact_s: r.nominal.impact_s,
                loads: r.nominal.loads,
            },
            rows: r
                .rows
                .iter()
                .map(|row| SweepRowSummary {
                    vj_cm_s: row.case.vj_cm_s,
                    separation_days: row.case.separation_days,
                    min_distance_km: row.min_distance_km,
                    max_distance_km: row.max_distance_km,
                    min_pair: row.min_pair.clone(),
                    max_pair: row.max_pair.clone(),
                    sites: row.sites.iter().map(|s| [s.lat_deg, s.lon_deg]).collect(),
                    impact_s: row.sites.iter().map(|s| s.impact_s).collect(),
                    loads: row.sites.iter().map(|s| s.loads).collect(),
                })
                .collect(),
        }
    }
}
