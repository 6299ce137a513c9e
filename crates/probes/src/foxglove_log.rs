//! The `target` topics of `run.mcap` (00-product.md "MCAP / Foxglove", issue 5):
//!
//! * `/target/scene` (`foxglove.SceneUpdate`, at t = 0): frame `mars_fixed` (planet-fixed,
//!   km): a Mars sphere of radius R, the nominal probe trajectories as line strips (planet-fixed
//!   positions from jettison to impact), the nominal landing sites as small spheres.
//! * `/target/landing_site` (`foxglove.LocationFix`): one per probe per trial (or sweep case);
//!   log_time = index × 1 s; frame `mars`; the probe name in `metadata`.
//! * `/target/trial` (marsnet's own `TrialMessage`): center and shape error and separations per
//!   trial (or case), log_time = index × 1 s.
//! * `/log` (`foxglove.Log`): the run's notes (summary line, missed or failed trials).

use foxglove::Encode;
use foxglove::messages::{KeyValuePair, LocationFix, SceneUpdate};
use marsnet_dynamics::sphere::LatLon;
use marsnet_output::{McapError, McapLog};

/// A named polyline of planet-fixed positions, km.
pub type Trajectory = (String, Vec<[f64; 3]>);

pub use marsnet_output::scene::{NS_PER_S, log_message};
use marsnet_output::scene::{
    line_strip_entity, metadata, rgba as color, sphere_entity, timestamp as ts,
};

/// marsnet's per-trial record on `/target/trial`.
#[derive(Debug, Clone, PartialEq, Encode)]
pub struct TrialMessage {
    /// Trial index (or sweep case index).
    pub trial: u64,
    /// `ok`, `missed` or `failed`.
    pub status: String,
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
}

const PROBE_COLORS: [(f64, f64, f64); 6] = [
    (0.90, 0.30, 0.10),
    (0.95, 0.60, 0.10),
    (0.20, 0.50, 0.90),
    (0.30, 0.75, 0.95),
    (0.20, 0.70, 0.30),
    (0.55, 0.85, 0.40),
];

/// The 3-D scene: Mars (radius `radius_km`), trajectories and landing sites in `mars_fixed`.
pub fn scene(
    radius_km: f64,
    trajectories: &[Trajectory],
    sites: &[(String, LatLon)],
) -> SceneUpdate {
    let mut entities = vec![sphere_entity(
        "mars_fixed",
        "mars",
        [0.0, 0.0, 0.0],
        2.0 * radius_km,
        color(0.76, 0.38, 0.22, 1.0),
        Vec::new(),
    )];
    for (k, (name, pts)) in trajectories.iter().enumerate() {
        let (r, g, b) = PROBE_COLORS[k % PROBE_COLORS.len()];
        entities.push(line_strip_entity(
            "mars_fixed",
            format!("trajectory/{name}"),
            pts,
            color(r, g, b, 1.0),
            metadata(&[("probe", name.clone())]),
        ));
    }
    for (k, (name, s)) in sites.iter().enumerate() {
        let (r, g, b) = PROBE_COLORS[k % PROBE_COLORS.len()];
        let (sl, cl) = s.lon_rad.sin_cos();
        let (sp, cp) = s.lat_rad.sin_cos();
        let p = [radius_km * cp * cl, radius_km * cp * sl, radius_km * sp];
        entities.push(sphere_entity(
            "mars_fixed",
            format!("site/{name}"),
            p,
            4.0,
            color(r, g, b, 1.0),
            metadata(&[("probe", name.clone())]),
        ));
    }
    SceneUpdate {
        deletions: Vec::new(),
        entities,
    }
}

/// A landing site (deg, as recorded) as a `LocationFix` at `index` seconds.
pub fn location_fix(index: u64, probe: &str, lat_deg: f64, lon_deg: f64) -> LocationFix {
    LocationFix {
        timestamp: ts(index * NS_PER_S),
        frame_id: "mars".into(),
        latitude: lat_deg,
        longitude: lon_deg,
        altitude: 0.0,
        metadata: vec![
            KeyValuePair {
                key: "probe".into(),
                value: probe.to_string(),
            },
            KeyValuePair {
                key: "trial".into(),
                value: index.to_string(),
            },
        ],
        ..Default::default()
    }
}

/// Write the scene at t = 0.
pub fn write_scene(log: &mut McapLog, scene: &SceneUpdate) -> Result<(), McapError> {
    log.write("/target/scene", 0, scene)
}

use marsnet_dynamics::body::SECONDS_PER_DAY;
use nalgebra::Vector3 as V3;

use crate::delivery::Delivery;
use crate::design::DesignResult;
use crate::error::TargetError;
use crate::mc::TrialRecord;
use crate::mc::results::NominalSite;
use crate::scenario::Models;
use crate::sweep::{SWEEP_PROBES, SweepResult};

/// Failure writing the target topics.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    /// The MCAP writer failed.
    #[error(transparent)]
    Mcap(#[from] McapError),
    /// Sampling a trajectory failed.
    #[error(transparent)]
    Target(#[from] TargetError),
}

/// Nominal trajectories of a designed network (probe `+` and `−` of every pair).
pub fn network_trajectories(
    d: &Delivery<'_>,
    design: &DesignResult,
) -> Result<Vec<Trajectory>, TargetError> {
    let mut out = Vec::new();
    for p in &design.pairs {
        let carrier = d.carrier(-p.jettison_days * SECONDS_PER_DAY)?;
        for (s, name) in [(1.0, p.name.clone()), (-1.0, format!("-{}", p.name))] {
            let rtn = V3::from(p.vj_hat_rtn) * (s * p.vj_m_s);
            out.push((
                name,
                d.trajectory_fixed_km(&carrier, &carrier.rtn.to_inertial(&rtn))?,
            ));
        }
    }
    Ok(out)
}

fn network_sites(design: &DesignResult) -> Vec<(String, LatLon)> {
    design
        .pairs
        .iter()
        .flat_map(|p| {
            p.probes
                .iter()
                .map(|pr| (pr.name.clone(), LatLon::from_deg(pr.lat_deg, pr.lon_deg)))
        })
        .collect()
}

/// `target sweep`: the scene (the central trajectory and the four probes of the first case),
/// every case's four landing sites at case index × 1 s, a summary on `/log`.
pub fn write_sweep(
    log: &mut McapLog,
    models: &Models,
    r: &SweepResult,
    first_case_days: f64,
    first_case_cm_s: f64,
) -> Result<(), LogError> {
    let d = Delivery::new(models);
    let carrier = d.carrier(-first_case_days * SECONDS_PER_DAY)?;
    let mut trajectories = vec![(
        "nominal".to_string(),
        d.trajectory_fixed_km(&carrier, &V3::zeros())?,
    )];
    for (name, dir) in SWEEP_PROBES {
        let vj = carrier
            .rtn
            .to_inertial(&(V3::from(dir) * (first_case_cm_s / 100.0)));
        trajectories.push((name.to_string(), d.trajectory_fixed_km(&carrier, &vj)?));
    }
    let sites: Vec<(String, LatLon)> = r
        .rows
        .first()
        .map(|row| {
            row.sites
                .iter()
                .map(|s| (s.probe.clone(), LatLon::from_deg(s.lat_deg, s.lon_deg)))
                .collect()
        })
        .unwrap_or_default();
    write_scene(
        log,
        &scene(models.body.radius_m / 1000.0, &trajectories, &sites),
    )?;
    log.write(
        "/log",
        0,
        &log_message(0, true, format!("target sweep: {} cases x 4 probes; scene shows the {first_case_cm_s} cm/s E-{first_case_days} d case", r.rows.len())),
    )?;
    for (k, row) in r.rows.iter().enumerate() {
        for s in &row.sites {
            log.write(
                "/target/landing_site",
                k as u64 * NS_PER_S,
                &location_fix(k as u64, &s.probe, s.lat_deg, s.lon_deg),
            )?;
        }
    }
    Ok(())
}

/// The opening of a run's log at t = 0: the scene (Mars of `radius_m`, the trajectories and
/// sites) and the `/log` line `text`.
fn write_opening(
    log: &mut McapLog,
    radius_m: f64,
    trajectories: &[Trajectory],
    sites: &[(String, LatLon)],
    text: String,
) -> Result<(), LogError> {
    write_scene(log, &scene(radius_m / 1000.0, trajectories, sites))?;
    log.write("/log", 0, &log_message(0, true, text))?;
    Ok(())
}

/// `target design`: the scene of the designed network and its landing sites.
pub fn write_design(
    log: &mut McapLog,
    d: &Delivery<'_>,
    design: &DesignResult,
) -> Result<(), LogError> {
    let trajectories = network_trajectories(d, design)?;
    let sites = network_sites(design);
    write_opening(
        log,
        d.models().body.radius_m,
        &trajectories,
        &sites,
        format!(
            "target design: {} pairs at {} m/s",
            design.pairs.len(),
            design.vj_m_s
        ),
    )?;
    for p in design.pairs.iter().flat_map(|p| p.probes.iter()) {
        log.write(
            "/target/landing_site",
            0,
            &location_fix(0, &p.name, p.lat_deg, p.lon_deg),
        )?;
    }
    Ok(())
}

/// `target mc`: the scene of the nominal network, then per trial (log_time = trial × 1 s) the
/// landing site of every probe, the trial record, and a `/log` warning for a trial that did not
/// land.
pub fn write_mc(
    log: &mut McapLog,
    design_delivery: &Delivery<'_>,
    network: &DesignResult,
    probes: &[String],
    nominal: &[NominalSite],
    records: &[TrialRecord],
) -> Result<(), LogError> {
    let models = design_delivery.models();
    let trajectories = network_trajectories(design_delivery, network)?;
    let sites: Vec<(String, LatLon)> = nominal
        .iter()
        .map(|s| (s.probe.clone(), LatLon::from_deg(s.lat_deg, s.lon_deg)))
        .collect();
    write_opening(
        log,
        models.body.radius_m,
        &trajectories,
        &sites,
        format!(
            "target mc: {} trials x {} probes",
            records.len(),
            probes.len()
        ),
    )?;
    for r in records {
        let t = r.trial * NS_PER_S;
        for (name, s) in probes.iter().zip(&r.sites_deg) {
            log.write(
                "/target/landing_site",
                t,
                &location_fix(r.trial, name, s[0], s[1]),
            )?;
        }
        log.write(
            "/target/trial",
            t,
            &TrialMessage {
                trial: r.trial,
                status: format!("{:?}", r.status).to_lowercase(),
                center_error_km: r.center_error_km,
                shape_error_km: r.shape_error_km,
                min_separation_km: r.min_separation_km,
                max_separation_km: r.max_separation_km,
                avg_separation_km: r.avg_separation_km,
            },
        )?;
        if !r.message.is_empty() {
            log.write(
                "/log",
                t,
                &log_message(t, false, format!("trial {}: {}", r.trial, r.message)),
            )?;
        }
    }
    Ok(())
}
