//! `target mc` (Section VI, Tables 3–4, Fig. 8) as a [`Study`] with trials.
//!
//! The design step designs the network (with the design tolerances), builds the
//! [`McSetup`], flies the nominal network and — for an unsharded run with
//! `mc.decompose_trials` > 0 — runs the variance decomposition; a trial is
//! [`trial_record`]; the results are the statistics, the network and the decomposition.

use marsnet_dynamics::sphere::LatLon;
use marsnet_engine::{Context, Done, Outputs, Run, Study, StudyError, StudyInfo};

use crate::delivery::Delivery;
use crate::design::{self, DesignResult};
use crate::error::TargetError;
use crate::mc::decompose::{self, Decomposition};
use crate::mc::draws::Draws;
use crate::mc::record::TrialRecord;
use crate::mc::results::{NominalSite, TargetMcResults, results};
use crate::mc::trial::{McSetup, TrialFailure, trial_record};
use crate::scenario::TargetScenario;
use crate::{foxglove_log, plots, tables};

/// `marsnet target mc`.
#[derive(Debug, Clone, Copy, Default)]
pub struct Mc;

/// What every trial of `target mc` shares.
#[derive(Debug)]
pub struct McDesign {
    /// The designed network flown by every trial.
    pub network: DesignResult,
    /// The trial set-up (models, probes, dispersion models).
    pub setup: McSetup,
    /// Probe names in record order.
    pub probes: Vec<String>,
    /// The nominal network (the undispersed trial), sites as recorded (deg).
    pub nominal: Vec<NominalSite>,
    /// The nominal sites the trials' metrics compare against (from the recorded degrees).
    pub nominal_sites: Vec<LatLon>,
    /// The variance decomposition, when `mc.decompose_trials` > 0 (unsharded runs only).
    pub decomposition: Option<Decomposition>,
}

impl McDesign {
    /// Design the network, set up the trials and fly the nominal network (no decomposition).
    ///
    /// # Errors
    /// The models cannot be built (an input error, [`StudyError::Input`]), or the design, the
    /// set-up or the nominal flight fails.
    pub fn new(sc: &TargetScenario) -> Result<Self, StudyError> {
        Self::from_network(sc, Self::network(sc)?)
    }

    /// The designed network of `sc` (it reads everything but `[mc]`: [`network_key`]).
    ///
    /// # Errors
    /// The models cannot be built, or the design fails.
    pub fn network(sc: &TargetScenario) -> Result<DesignResult, StudyError> {
        let models = sc
            .models()
            .map_err(|e| StudyError::input("building the models", e))?;
        let d = Delivery::new(&models).with_tolerances(sc.design.tolerances(&models.tolerances));
        design::run(&d, &sc.design).map_err(|e| StudyError::analysis("designing the network", e))
    }

    /// Set up the trials of `sc` on its designed `network` and fly the nominal network.
    ///
    /// # Errors
    /// As [`McDesign::new`].
    pub fn from_network(sc: &TargetScenario, network: DesignResult) -> Result<Self, StudyError> {
        let models = sc
            .models()
            .map_err(|e| StudyError::input("building the models", e))?;
        let analysis = |what: &'static str| move |e: TargetError| StudyError::analysis(what, e);
        let setup =
            McSetup::new(models, &network, &sc.mc).map_err(analysis("setting up the trials"))?;
        let probes: Vec<String> = setup.probes.iter().map(|p| p.name.clone()).collect();
        let nominal_flights = setup
            .fly_loaded(&Draws::nominal(probes.len()))
            .map_err(|f| match f {
                TrialFailure::Missed { probe } => TargetError::Missed {
                    what: format!("nominal network probe {probe}"),
                    periapsis_altitude_km: f64::NAN,
                },
                TrialFailure::Failed(e) => e,
            })
            .map_err(analysis("flying the nominal network"))?;
        let nominal: Vec<NominalSite> = probes
            .iter()
            .zip(&nominal_flights)
            .map(|(p, (s, loads))| NominalSite {
                probe: p.clone(),
                lat_deg: s.lat_deg(),
                lon_deg: s.lon_deg(),
                loads: *loads,
            })
            .collect();
        // The metrics compare against the nominal sites as recorded (deg).
        let nominal_sites = nominal
            .iter()
            .map(|s| LatLon::from_deg(s.lat_deg, s.lon_deg))
            .collect();
        Ok(Self {
            network,
            setup,
            probes,
            nominal,
            nominal_sites,
            decomposition: None,
        })
    }
}

/// The part of `sc` the network design reads, as a key: everything but `[mc]` (Debug prints
/// every field, f64s in their shortest round-trip form).
fn network_key(sc: &TargetScenario) -> String {
    let mut k = sc.clone();
    k.mc = Default::default();
    format!("target mc network {k:?}")
}

impl Study for Mc {
    type Scenario = TargetScenario;
    type Design = McDesign;
    type Record = TrialRecord;
    type Results = TargetMcResults;

    const INFO: StudyInfo = StudyInfo::monte_carlo("target", "mc", "mc.trials", "mc.seed");
    /// Measured 3.2: 2.35 KB a trial in memory against 740 B encoded.
    const MEMORY_PER_RECORD_BYTE: u64 = 4;

    fn announce(&self, ctx: &Context<'_, TargetScenario>) -> String {
        let sc = ctx.scenario;
        format!(
            "target mc: scenario {}, {} trials{} x {} probes, seed {}, atmosphere dispersion {}",
            ctx.scenario_name,
            sc.mc.trials,
            ctx.shard_suffix(),
            2 * sc.design.pairs.len(),
            sc.mc.seed,
            format!("{:?}", sc.mc.atmosphere).to_lowercase()
        )
    }

    fn design(&self, ctx: &Context<'_, TargetScenario>) -> Result<McDesign, StudyError> {
        let sc = ctx.scenario;
        let n = sc.mc.decompose_trials;
        if n > 0 && ctx.is_sharded() {
            return Err(StudyError::input(
                "checking the scenario",
                TargetError::DecompositionSharded {
                    decompose_trials: n,
                },
            ));
        }
        // A trade's points that differ only in [mc] keys share the network design.
        let network = ctx.shared_or_compute(|| network_key(sc), || McDesign::network(sc))?;
        let mut d = McDesign::from_network(sc, (*network).clone())?;
        if n > 0 {
            d.decomposition = Some(decompose::run(
                &d.setup,
                &d.nominal_sites,
                sc.mc.seed,
                n,
                &ctx.progress("trials"),
            ));
        }
        Ok(d)
    }

    fn check_record(&self, record: &TrialRecord) -> Result<(), String> {
        record.check()
    }

    fn trial(&self, run: Run<'_, Self>, seed: u64, index: u64) -> Result<TrialRecord, StudyError> {
        let d = run.design;
        Ok(trial_record(
            &d.setup,
            &d.nominal_sites,
            &d.setup.draws(seed, index),
            index,
        ))
    }

    fn results(
        &self,
        run: Run<'_, Self>,
        records: &[TrialRecord],
    ) -> Result<TargetMcResults, StudyError> {
        let d = run.design;
        Ok(TargetMcResults {
            stats: results(&d.nominal, records),
            network: d.network.clone(),
            decomposition: d.decomposition.clone(),
        })
    }

    fn report(&self, sc: &TargetScenario, results: &TargetMcResults) -> String {
        tables::mc::text(results, sc.mc.seed, sc.probe.nose_radius_m)
    }

    fn write(&self, done: Done<'_, Self>, out: &mut Outputs<'_>) -> Result<(), StudyError> {
        let (sc, d, results, records) = (done.scenario, done.design, done.results, done.records);
        out.bytes(
            "trials.csv",
            tables::mc::trials_csv(&d.probes, records).as_bytes(),
        )?;
        out.csv("nominal_network.csv", &tables::mc::nominal_csv(&d.nominal))?;
        let models = &d.setup.models;
        let dd = Delivery::new(models).with_tolerances(sc.design.tolerances(&models.tolerances));
        foxglove_log::write_mc(out.mcap(), &dd, &d.network, &d.probes, &d.nominal, records)
            .map_err(StudyError::output)?;
        plots::mc(&out.plots_dir(), &d.probes, &d.nominal, records)?;
        if let Some(dec) = &results.decomposition {
            out.csv("decomposition.csv", &tables::mc::decomposition_csv(dec))?;
        }
        Ok(())
    }
}
