//! `target mc`: Monte Carlo of the delivered network (Albert & Schaub Section VI, Tables 3–4,
//! Figs. 7–8).
//!
//! Each trial draws (Table 3), from its own random streams derived from (seed, trial index):
//!
//! * once per trial, shared by every probe: the atmospheric density profile (a Mars-GRAM
//!   Monte Carlo perturbation applied to the nominal table, a Karhunen–Loève synthesis, or
//!   none), the entry flight-path angle γ0 ~ N(γ0, (0.2°/3)²) and entry speed
//!   V0 ~ N(V0, (2 m/s / 3)²);
//! * per probe: β ~ U(β(1 − 5 %), β(1 + 5 %)) and jettison speed ~ U(V_j(1 − 10 %),
//!   V_j(1 + 10 %)).
//!
//! The dispersed entry state is back-propagated to each pair's jettison time; each probe is
//! jettisoned along the design's unit vector expressed in the *dispersed* carrier's RTN frame
//! (direction nominal, as in the paper) and flown to impact. The network metrics of
//! [`crate::network::network_errors`] (Eqs. 9–10) compare the trial's sites with the nominal
//! network: the same trial function run with every dispersion switched off, so an undispersed
//! trial has ε_c = ε_s = 0 exactly.
//!
//! Trials whose probes miss the planet, or whose propagation fails, are recorded with that
//! status, counted and excluded from the statistics — never dropped silently.
//!
//! Beyond the paper, `mc.carrier_recoil` makes the jettisons happen in time order on one
//! carrier whose velocity each unbalanced pair changes by −m_p (V_j+ + V_j−)/m_c (see
//! [`trial::McSetup`]).

pub mod decompose;
pub mod draws;
pub mod record;
pub mod results;
pub mod trial;

pub use draws::{Draws, Source};
pub use record::{TrialRecord, TrialStatus};
pub use results::{McResults, results};
pub use trial::{McSetup, NetworkProbe};

use marsnet_dynamics::sphere::LatLon;
use marsnet_stats::{ProgressOptions, Shard, run_trials};

use crate::delivery::Delivery;
use crate::design::{self, DesignResult};
use crate::error::TargetError;
use crate::network::network_errors;
use crate::scenario::{Models, TargetScenario};
use results::NominalSite;
use trial::TrialFailure;

/// A Monte Carlo run (or one shard of it).
#[derive(Debug, Clone)]
pub struct McRun {
    /// The designed network flown by every trial.
    pub design: DesignResult,
    /// Probe names in record order.
    pub probes: Vec<String>,
    /// The nominal network (undispersed trial).
    pub nominal: Vec<NominalSite>,
    /// Per-trial records, in trial order.
    pub records: Vec<TrialRecord>,
    /// The variance decomposition, when `mc.decompose_trials` > 0 (unsharded runs only).
    pub decomposition: Option<decompose::Decomposition>,
}

/// Evaluate one trial into its record.
pub fn trial_record(
    setup: &McSetup<'_>,
    nominal: &[LatLon],
    draws: &Draws,
    trial: u64,
) -> TrialRecord {
    let mut rec = TrialRecord::new(trial, draws);
    match setup.fly(draws) {
        // Metrics from the sites as recorded (deg), so they are reproducible from trials.csv
        // and an undispersed trial matches the nominal network bit for bit.
        Ok(sites) => match network_errors(
            nominal,
            &sites
                .iter()
                .map(|s| LatLon::from_deg(s.lat_deg(), s.lon_deg()))
                .collect::<Vec<_>>(),
            setup.models.body.radius_m,
        ) {
            Some(e) => {
                rec.center_error_km = e.center_error_m / 1000.0;
                rec.shape_error_km = e.shape_error_m / 1000.0;
                rec.min_separation_km = e.min_separation_m / 1000.0;
                rec.max_separation_km = e.max_separation_m / 1000.0;
                rec.avg_separation_km = e.avg_separation_m / 1000.0;
                rec.sites_deg = sites.iter().map(|s| [s.lat_deg(), s.lon_deg()]).collect();
            }
            None => {
                rec.status = TrialStatus::Failed;
                rec.message = "network has fewer than two probes".into();
            }
        },
        Err(TrialFailure::Missed { probe }) => {
            rec.status = TrialStatus::Missed;
            rec.message = format!("probe {probe} missed the planet");
        }
        Err(TrialFailure::Failed(e)) => {
            rec.status = TrialStatus::Failed;
            let mut m = e.to_string();
            let mut src = std::error::Error::source(&e);
            while let Some(s) = src {
                m.push_str(": ");
                m.push_str(&s.to_string());
                src = s.source();
            }
            rec.message = m;
        }
    }
    rec
}

/// Design the network (with the design tolerances), fly the nominal network, then the trials
/// of `shard`.
pub fn run(
    models: &Models,
    sc: &TargetScenario,
    shard: Shard,
    progress: &ProgressOptions,
) -> Result<McRun, TargetError> {
    let d = Delivery::new(models).with_tolerances(sc.design.tolerances(&models.tolerances));
    let design = design::run(&d, &sc.design)?;
    let setup = McSetup::new(models, &design, &sc.mc)?;
    let probes: Vec<String> = setup.probes.iter().map(|p| p.name.clone()).collect();
    let nominal_sites = setup
        .fly(&Draws::nominal(probes.len()))
        .map_err(|f| match f {
            TrialFailure::Missed { probe } => TargetError::Missed {
                what: format!("nominal network probe {probe}"),
                periapsis_altitude_km: f64::NAN,
            },
            TrialFailure::Failed(e) => e,
        })?;
    let nominal: Vec<NominalSite> = probes
        .iter()
        .zip(&nominal_sites)
        .map(|(p, s)| NominalSite {
            probe: p.clone(),
            lat_deg: s.lat_deg(),
            lon_deg: s.lon_deg(),
        })
        .collect();
    // The metrics compare against the nominal sites as recorded (deg), exactly as a merge
    // re-reads them.
    let nominal_ll: Vec<LatLon> = nominal
        .iter()
        .map(|s| LatLon::from_deg(s.lat_deg, s.lon_deg))
        .collect();
    let trials = shard.trials(sc.mc.trials as u64);
    let seed = sc.mc.seed;
    let records = run_trials(&trials, progress, |i| {
        Ok::<_, std::convert::Infallible>(trial_record(
            &setup,
            &nominal_ll,
            &setup.draws(seed, i),
            i,
        ))
    })
    .unwrap_or_else(|e| match e {});
    let decomposition = (sc.mc.decompose_trials > 0 && shard == Shard::whole())
        .then(|| decompose::run(&setup, &nominal_ll, seed, sc.mc.decompose_trials, progress));
    Ok(McRun {
        design,
        probes,
        nominal,
        records,
        decomposition,
    })
}
