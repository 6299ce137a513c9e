//! One Monte Carlo trial: dispersed atmosphere and entry, the designed jettisons, six flights.

use std::sync::Arc;

use marsnet_atmosphere::Atmosphere;
use marsnet_atmosphere::dispersion::DispersionModel;
use marsnet_dynamics::Vehicle;
use marsnet_dynamics::body::SECONDS_PER_DAY;
use marsnet_dynamics::loads::FlightLoads;
use marsnet_dynamics::sphere::LatLon;
use nalgebra::Vector3;
use serde::Serialize;

use crate::delivery::{Carrier, Delivery, Outcome};
use crate::design::DesignResult;
use crate::error::TargetError;
use crate::mc::draws::{AtmosphereDraw, Draws};
use crate::mc::record::{TrialRecord, TrialStatus};
use crate::network::network_errors;
use crate::scenario::{McConfig, Models};

/// One probe of the network as the Monte Carlo flies it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NetworkProbe {
    /// Probe name (`A`, `-A`, ...).
    pub name: String,
    /// Index of its pair (probes of a pair share the carrier state).
    pub pair: usize,
    /// Jettison time, days before entry.
    pub jettison_days: f64,
    /// Nominal jettison velocity in the carrier's RTN frame (r, θ, h), m/s.
    pub vj_rtn_m_s: [f64; 3],
}

/// Everything the trials share.
#[derive(Debug)]
pub struct McSetup {
    /// Nominal models (the scenario's), owned so that the setup can be held by a study's
    /// design.
    pub models: Models,
    /// The network, probe by probe, pairs adjacent.
    pub probes: Vec<NetworkProbe>,
    /// The density dispersion (pooled ensembles or KL model).
    pub dispersion: DispersionModel,
    /// The configuration.
    pub cfg: McConfig,
}

/// How a trial ended before producing a network.
#[derive(Debug)]
pub enum TrialFailure {
    /// A probe missed the planet.
    Missed {
        /// Probe name.
        probe: String,
    },
    /// Something failed (propagation, atmosphere).
    Failed(TargetError),
}

impl McSetup {
    /// Set up from the scenario's models, the designed network and the configuration (loads
    /// the embedded ensembles or KL model the configuration names).
    pub fn new(models: Models, design: &DesignResult, cfg: &McConfig) -> Result<Self, TargetError> {
        let mut probes = Vec::new();
        for (k, p) in design.pairs.iter().enumerate() {
            for (s, name) in [(1.0, p.name.clone()), (-1.0, format!("-{}", p.name))] {
                probes.push(NetworkProbe {
                    name,
                    pair: k,
                    jettison_days: p.jettison_days,
                    vj_rtn_m_s: [
                        s * p.vj_m_s * p.vj_hat_rtn[0],
                        s * p.vj_m_s * p.vj_hat_rtn[1],
                        s * p.vj_m_s * p.vj_hat_rtn[2],
                    ],
                });
            }
        }
        let dispersion = DispersionModel::load(cfg.atmosphere, &cfg.ensembles, &cfg.kl_model)?;
        Ok(Self {
            models,
            probes,
            dispersion,
            cfg: cfg.clone(),
        })
    }

    /// Draw the inputs of `trial` under `seed`.
    pub fn draws(&self, seed: u64, trial: u64) -> Draws {
        Draws::draw(&self.cfg, seed, trial, self.probes.len(), &self.dispersion)
    }

    fn atmosphere(&self, draw: &AtmosphereDraw) -> Result<Arc<dyn Atmosphere>, TargetError> {
        if self.dispersion.is_nominal(draw) {
            return Ok(self.models.atmosphere.clone());
        }
        let nominal = self
            .models
            .nominal_table
            .as_ref()
            .ok_or(TargetError::NoNominalTable)?;
        Ok(match self.dispersion.apply(draw, nominal)? {
            Some(table) => Arc::new(table),
            None => self.models.atmosphere.clone(),
        })
    }

    /// The carrier at each pair's jettison (indexed by pair). Without recoil each is the
    /// (dispersed) entry state back-propagated to that time. With `carrier_recoil`, jettisons
    /// happen in time order: the first pair's carrier is back-propagated, and after each pair
    /// the carrier's velocity changes by −m_p (V_j+ + V_j−)/m_c (momentum conservation, m_c the
    /// carrier's mass after the pair left) before it coasts to the next jettison.
    fn carriers(
        &self,
        d: &Delivery<'_>,
        vj_rtn: &dyn Fn(usize) -> Vector3<f64>,
    ) -> Result<Vec<Carrier>, TargetError> {
        let pairs = self
            .probes
            .iter()
            .map(|p| p.pair)
            .max()
            .map_or(0, |k| k + 1);
        let days = |pair: usize| {
            self.probes
                .iter()
                .find(|p| p.pair == pair)
                .map_or(0.0, |p| p.jettison_days)
        };
        if !self.cfg.carrier_recoil {
            return (0..pairs)
                .map(|k| d.carrier(-days(k) * SECONDS_PER_DAY))
                .collect();
        }
        let mut order: Vec<usize> = (0..pairs).collect();
        order.sort_by(|a, b| days(*b).total_cmp(&days(*a)).then(a.cmp(b)));
        let mut out: Vec<(usize, Carrier)> = Vec::with_capacity(pairs);
        let mut mass = self.cfg.carrier_mass_kg;
        let mut previous: Option<(Carrier, Vector3<f64>)> = None;
        for &pair in &order {
            let t = -days(pair) * SECONDS_PER_DAY;
            let c = match &previous {
                None => d.carrier(t)?,
                Some((c, dv)) => d.coast_carrier(c, dv, t)?,
            };
            // Both probes of the pair leave: recoil from the sum of their inertial V_j.
            let sum: Vector3<f64> = self
                .probes
                .iter()
                .enumerate()
                .filter(|(_, p)| p.pair == pair)
                .map(|(k, _)| c.rtn.to_inertial(&vj_rtn(k)))
                .sum();
            let leaving = self.probes.iter().filter(|p| p.pair == pair).count() as f64
                * self.cfg.probe_mass_kg;
            mass -= leaving;
            previous = Some((c, -sum * (self.cfg.probe_mass_kg / mass)));
            out.push((pair, c));
        }
        out.sort_by_key(|(pair, _)| *pair);
        Ok(out.into_iter().map(|(_, c)| c).collect())
    }

    /// Fly the network with these inputs; landing sites in probe order (entry loads not
    /// measured).
    pub fn fly(&self, draws: &Draws) -> Result<Vec<LatLon>, TrialFailure> {
        let landed = self.fly_with(draws, false)?;
        Ok(landed.into_iter().map(|(s, _)| s).collect())
    }

    /// Fly the network with these inputs; landing sites and entry loads in probe order.
    pub fn fly_loaded(&self, draws: &Draws) -> Result<Vec<(LatLon, FlightLoads)>, TrialFailure> {
        self.fly_with(draws, true)
    }

    fn fly_with(
        &self,
        draws: &Draws,
        measure_loads: bool,
    ) -> Result<Vec<(LatLon, FlightLoads)>, TrialFailure> {
        let m = &self.models;
        let atmosphere = self
            .atmosphere(&draws.atmosphere)
            .map_err(TrialFailure::Failed)?;
        let mut entry = m.entry;
        entry.fpa_rad += draws.dfpa_rad;
        entry.speed_m_s += draws.dspeed_m_s;
        let trial_models = Models {
            body: m.body,
            atmosphere,
            nominal_table: None,
            probe: m.probe,
            probe_heating: m.probe_heating,
            backprop: m.backprop,
            entry,
            tolerances: m.tolerances,
            max_flight_s: m.max_flight_s,
        };
        let d = match measure_loads {
            true => Delivery::new(&trial_models),
            false => Delivery::new(&trial_models).without_loads(),
        };
        let vj_rtn = |k: usize| Vector3::from(self.probes[k].vj_rtn_m_s) * draws.vj_factor[k];
        let carriers = self.carriers(&d, &vj_rtn).map_err(TrialFailure::Failed)?;
        let mut sites = Vec::with_capacity(self.probes.len());
        for (k, p) in self.probes.iter().enumerate() {
            let vehicle = Vehicle {
                beta_kg_m2: m.probe.beta_kg_m2 * draws.beta_factor[k],
                ..m.probe
            };
            match d
                .with_probe(vehicle)
                .jettison_rtn(&carriers[p.pair], &vj_rtn(k))
                .map_err(TrialFailure::Failed)?
            {
                Outcome::Landed { site, loads, .. } => sites.push((site, loads)),
                Outcome::Missed { .. } => {
                    return Err(TrialFailure::Missed {
                        probe: p.name.clone(),
                    });
                }
            }
        }
        Ok(sites)
    }
}

/// Evaluate one trial into its record.
pub fn trial_record(setup: &McSetup, nominal: &[LatLon], draws: &Draws, trial: u64) -> TrialRecord {
    let mut rec = TrialRecord::new(trial, draws);
    match setup.fly_loaded(draws) {
        // Metrics from the sites as recorded (deg), so they are reproducible from trials.csv
        // and an undispersed trial matches the nominal network bit for bit.
        Ok(landed) => match network_errors(
            nominal,
            &landed
                .iter()
                .map(|(s, _)| LatLon::from_deg(s.lat_deg(), s.lon_deg()))
                .collect::<Vec<_>>(),
            setup.models.body.radius_m,
        ) {
            Some(e) => {
                rec.center_error_km = e.center_error_m / 1000.0;
                rec.shape_error_km = e.shape_error_m / 1000.0;
                rec.min_separation_km = e.min_separation_m / 1000.0;
                rec.max_separation_km = e.max_separation_m / 1000.0;
                rec.avg_separation_km = e.avg_separation_m / 1000.0;
                rec.sites_deg = landed
                    .iter()
                    .map(|(s, _)| [s.lat_deg(), s.lon_deg()])
                    .collect();
                rec.loads = landed.iter().map(|(_, l)| *l).collect();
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
