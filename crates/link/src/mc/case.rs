//! One Monte Carlo case: dispersed EDL, attitude and assets; the link to every asset on the
//! common time grid (as the minimum in the previous window) and at the case's own events.
//!
//! # Model
//!
//! * EDL: the nominal entry state (entry point solved for the site by `link design`'s
//!   nominal) with the drawn FPA, heading and speed offsets; hypersonic and parachute C_D and
//!   the deploy-trigger threshold scaled by their factors; the drawn atmosphere
//!   ([`marsnet_atmosphere::PerturbationEnsemble::apply`] / [`marsnet_atmosphere::KlModel::apply`]
//!   on the nominal table, temperatures kept for the Mach trigger); roll, wrist amplitude and
//!   phase as drawn.
//! * Entry time: the EDL relative to the surface is unchanged; the assets are evaluated at the
//!   epoch t_E + Δt_E + t (Mars's rotation over Δt_E, ≤ 1 km for seconds, is neglected).
//! * Orbiter: late by Δt_o along track, i.e. its mean anomaly at entry is M₀ − n Δt_o.
//! * Flyby: the B-plane target and periapsis epoch offset; the receive boresight is the nominal
//!   one (the attitude is planned before the event).
//! * Earth stations: the asset side is tabulated once on a 1 s grid covering the timeline ±
//!   6σ of the entry time and interpolated linearly (the station moves ~0.5 km/s, so the error
//!   is below a metre over 1 s at ~1.5e11 m).
//! * Series: received power at every grid time (no line of sight: [`NO_SIGNAL_DBM`]), then the
//!   minimum over the previous `window_s` ([`trailing_min`]).
//! * Events: the link at the case's own entry, parachute deploy, lander separation,
//!   touchdown + 1 min and + 5 min; the minimum elevation over [TD, TD + 1 min] and
//!   [TD, TD + 5 min] at 1 s.
//! * Doppler: the case's one-way Doppler at each Earth station on the grid and at its events
//!   ([`super::doppler`], the case's EDL entering at t_E + Δt_E).
//! * Loads: the entry loads its EDL flight measured ([`crate::loads`]).

use marsnet_atmosphere::dispersion::{DispersionError, DispersionModel};
use marsnet_atmosphere::{AtmosphereError, DensityTable};
use marsnet_dynamics::ephemeris::TabulatedEphemeris;
use marsnet_dynamics::loads::FlightLoads;
use marsnet_linkbudget::assets::flyby::Flyby;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::doppler::{McDoppler, References, StationCaseDoppler};
use super::draws::{AtmosphereDraw, CaseDraws};
use super::traces::{NO_SIGNAL_DBM, trailing_min};
use crate::design::LinkDesign;
use crate::doppler::DopplerError;
use crate::edl::{EdlConfig, EdlError, EdlEvents, EdlTrajectory, ParachuteTrigger, fly_edl};
use crate::relay::{
    AssetGeometry, AssetPoint, Epoch, LinkSample, RelayAsset, RelayError, Transmitter, evaluate,
};
use crate::scenario::{LinkScenario, McConfig};
use crate::track::LanderTrack;

/// Failure of one case.
#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    /// EDL.
    #[error("case {case}: EDL")]
    Edl {
        /// Case index.
        case: u64,
        /// Cause.
        #[source]
        source: EdlError,
    },
    /// Geometry.
    #[error("case {case}: relay geometry")]
    Relay {
        /// Case index.
        case: u64,
        /// Cause.
        #[source]
        source: RelayError,
    },
    /// Doppler predicts.
    #[error("case {case}: Doppler predicts")]
    Doppler {
        /// Case index.
        case: u64,
        /// Cause.
        #[source]
        source: DopplerError,
    },
    /// Atmosphere draw.
    #[error("case {case}: atmosphere draw")]
    Atmosphere {
        /// Case index.
        case: u64,
        /// Cause.
        #[source]
        source: AtmosphereError,
    },
}

/// Failure of the set-up shared by the cases.
#[derive(Debug, thiserror::Error)]
pub enum SetupError {
    /// The nominal density table.
    #[error("atmosphere: nominal table")]
    NominalTable(#[source] AtmosphereError),
    /// The density dispersion's ensembles or KL model.
    #[error("atmosphere dispersion")]
    Dispersion(#[from] DispersionError),
    /// Antenna patterns or the tabulated station geometry.
    #[error("relay geometry")]
    Relay(#[from] RelayError),
    /// The tabulated Earth stations of the Doppler predicts.
    #[error("Doppler predicts")]
    Doppler(#[from] DopplerError),
}

/// The outcome of one case: the record a shard stores and `merge` concatenates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseResult {
    /// Case index.
    pub case: u64,
    /// Its draws.
    pub draws: CaseDraws,
    /// Its event times, s since entry.
    pub events: EdlEvents,
    /// Per asset: minimum received power in the previous window at each grid time, dBm, as
    /// `f32` (what case_traces.f32 stores).
    pub min_rx_dbm: Vec<Vec<f32>>,
    /// Per asset: received power at the five events (None: no line of sight).
    pub at_events_dbm: Vec<[Option<f64>; 5]>,
    /// Per asset: minimum elevation over [TD, TD + 1 min], deg.
    pub min_elevation_1min_deg: Vec<f64>,
    /// Per asset: minimum elevation over [TD, TD + 5 min], deg.
    pub min_elevation_5min_deg: Vec<f64>,
    /// Per Earth station (design order): the Doppler predicts ([`super::doppler`]).
    pub doppler: Vec<StationCaseDoppler>,
    /// Entry loads of the case's flight ([`crate::loads`]).
    pub loads: FlightLoads,
}

/// Everything the cases share: the nominal design with its ephemeris, the patterns, the
/// atmosphere models and the tabulated station geometry. Owns what it uses, so it is the
/// design step of the `link mc` study.
#[derive(Debug)]
pub struct McSetup {
    mc: McConfig,
    orbiters: usize,
    flybys: usize,
    design: LinkDesign,
    eph: TabulatedEphemeris,
    entry_tdb_s: f64,
    tx: Transmitter,
    nominal_table: DensityTable,
    dispersion: DispersionModel,
    /// Station asset points on a 1 s grid from `station_t0_s` (index by asset).
    station_points: Vec<Option<Vec<AssetPoint>>>,
    station_t0_s: f64,
    /// The Doppler predicts' station tables and references.
    doppler: McDoppler,
}

impl McSetup {
    /// The shared set-up from the nominal `design`, computed on `eph` with the entry epoch
    /// `entry_tdb_s` (TDB s past J2000).
    ///
    /// # Errors
    /// [`SetupError`]: atmosphere models, patterns, station geometry.
    pub fn new(
        sc: &LinkScenario,
        design: LinkDesign,
        eph: TabulatedEphemeris,
        entry_tdb_s: f64,
    ) -> Result<Self, SetupError> {
        let mc = &sc.mc;
        let dispersion = DispersionModel::load(mc.atmosphere, &mc.ensembles, &mc.kl_model)?;
        let nominal_table = crate::edl::nominal_atmosphere().map_err(SetupError::NominalTable)?;
        let pad = 2.0 * mc.entry_time_3sigma_s + 2.0;
        let t0 = design.times_s.first().copied().unwrap_or(0.0) - pad;
        let t1 = design.times_s.last().copied().unwrap_or(0.0) + pad + 600.0;
        let n = ((t1 - t0).ceil() as usize) + 1;
        let grid: Vec<f64> = (0..n).map(|k| t0 + k as f64).collect();
        let ep = Epoch {
            eph: &eph,
            entry_tdb_s,
        };
        let station_points = design
            .assets
            .iter()
            .map(|a| match a.asset.geometry {
                AssetGeometry::Station { .. } => a.asset.points(ep, &grid).map(Some),
                _ => Ok(None),
            })
            .collect::<Result<Vec<_>, _>>()?;
        let doppler = McDoppler::new(&design, &eph, 4.0 * mc.entry_time_3sigma_s + 60.0)?;
        Ok(Self {
            doppler,
            mc: mc.clone(),
            orbiters: sc.orbiters.len(),
            flybys: sc.flybys.len(),
            tx: Transmitter::from_scenario(sc)?,
            design,
            eph,
            entry_tdb_s,
            nominal_table,
            dispersion,
            station_points,
            station_t0_s: t0,
        })
    }

    /// The nominal design the cases disperse.
    pub fn design(&self) -> &LinkDesign {
        &self.design
    }

    /// The Doppler set-up: station tables and the nominal and no-chute references.
    pub fn doppler(&self) -> &McDoppler {
        &self.doppler
    }

    /// The ephemeris and entry epoch of the run.
    pub fn epoch(&self) -> Epoch<'_> {
        Epoch {
            eph: &self.eph,
            entry_tdb_s: self.entry_tdb_s,
        }
    }

    /// Profiles in the pooled ensemble (1 without).
    pub fn profiles(&self) -> usize {
        self.dispersion.profiles()
    }

    /// KL modes (0 without).
    pub fn kl_modes(&self) -> usize {
        self.dispersion.kl_modes()
    }

    /// The draws of `case`.
    pub fn draws(&self, case: u64) -> CaseDraws {
        CaseDraws::draw(
            &self.mc,
            self.mc.seed,
            case,
            self.orbiters,
            self.flybys,
            &self.dispersion,
        )
    }

    fn table(&self, case: u64, d: &AtmosphereDraw) -> Result<DensityTable, CaseError> {
        Ok(self
            .dispersion
            .apply(d, &self.nominal_table)
            .map_err(|source| CaseError::Atmosphere { case, source })?
            .unwrap_or_else(|| self.nominal_table.clone()))
    }

    /// The dispersed EDL configuration.
    pub fn edl_config(&self, d: &CaseDraws) -> EdlConfig {
        let mut c = self.design.track.edl.config;
        c.entry.interface.fpa_deg += d.dfpa_deg;
        c.entry.interface.heading_deg += d.dheading_deg;
        c.entry.interface.speed_m_s += d.dspeed_m_s;
        c.aeroshell.drag_coefficient *= d.aeroshell_cd_factor;
        c.parachute.drag_coefficient *= d.parachute_cd_factor;
        c.parachute.trigger = match c.parachute.trigger {
            ParachuteTrigger::Mach { mach } => ParachuteTrigger::Mach {
                mach: mach * d.trigger_factor,
            },
            ParachuteTrigger::PlanetRelativeSpeed { speed_m_s } => {
                ParachuteTrigger::PlanetRelativeSpeed {
                    speed_m_s: speed_m_s * d.trigger_factor,
                }
            }
            ParachuteTrigger::DynamicPressure {
                dynamic_pressure_pa,
            } => ParachuteTrigger::DynamicPressure {
                dynamic_pressure_pa: dynamic_pressure_pa * d.trigger_factor,
            },
        };
        if let Some(r) = d.roll_deg {
            c.attitude.roll_deg = r;
        }
        c.attitude.wrist_amplitude_deg = d.wrist_amplitude_deg;
        if let Some(p) = d.wrist_phase_deg {
            c.attitude.wrist_phase_deg = p;
        }
        c
    }

    /// The dispersed assets of a case (orbiter timing, flyby targeting).
    fn assets(&self, d: &CaseDraws) -> Result<Vec<RelayAsset>, RelayError> {
        let (mut io, mut ifl) = (0, 0);
        self.design
            .assets
            .iter()
            .map(|a| {
                let asset = &a.asset;
                Ok(match &asset.geometry {
                    AssetGeometry::Orbiter(o) => {
                        let dt = d.orbiter_dt_s.get(io).copied().unwrap_or(0.0);
                        io += 1;
                        let el = o.mean_elements_at(self.entry_tdb_s);
                        let n = o.secular_rates().mean_anomaly_rad_s;
                        let o2 = o
                            .phased_at(el.mean_anomaly_rad - n * dt, self.entry_tdb_s)
                            .map_err(|source| RelayError::Orbiter {
                                name: asset.name.clone(),
                                source,
                            })?;
                        RelayAsset {
                            geometry: AssetGeometry::Orbiter(o2),
                            ..asset.clone()
                        }
                    }
                    AssetGeometry::Flyby {
                        flyby,
                        boresight_icrf,
                        ..
                    } => {
                        let fd = d.flyby.get(ifl).copied();
                        ifl += 1;
                        let f2 = fd.map_or(*flyby, |fd| Flyby {
                            b_r_m: flyby.b_r_m + fd.db_r_km * 1e3,
                            b_t_m: flyby.b_t_m + fd.db_t_km * 1e3,
                            periapsis_tdb_s: flyby.periapsis_tdb_s + fd.dt_s,
                            ..*flyby
                        });
                        let conic = f2.conic().map_err(|source| RelayError::Flyby {
                            name: asset.name.clone(),
                            source,
                        })?;
                        RelayAsset {
                            geometry: AssetGeometry::Flyby {
                                conic,
                                flyby: f2,
                                boresight_icrf: *boresight_icrf,
                            },
                            ..asset.clone()
                        }
                    }
                    AssetGeometry::Station { .. } => asset.clone(),
                })
            })
            .collect()
    }

    /// The asset side of asset `k` at lander time `t` (asset epoch t + Δt_E).
    fn point(
        &self,
        k: usize,
        asset: &RelayAsset,
        t_asset_s: f64,
    ) -> Result<AssetPoint, RelayError> {
        match &self.station_points[k] {
            Some(tab) => {
                let x = (t_asset_s - self.station_t0_s).clamp(0.0, (tab.len() - 1) as f64);
                let i = (x.floor() as usize).min(tab.len().saturating_sub(2));
                let f = x - i as f64;
                let (a, b) = (&tab[i], &tab[(i + 1).min(tab.len() - 1)]);
                let lerp = |u: &Vector3<f64>, v: &Vector3<f64>| u + (v - u) * f;
                Ok(AssetPoint {
                    t_s: t_asset_s,
                    r_fixed_m: lerp(&a.r_fixed_m, &b.r_fixed_m),
                    rx_boresight: lerp(&a.rx_boresight, &b.rx_boresight).normalize(),
                    station_elevation_deg: a.station_elevation_deg
                        + (b.station_elevation_deg - a.station_elevation_deg) * f,
                    below_mask: a.below_mask || b.below_mask,
                })
            }
            None => asset.point_at(self.epoch(), t_asset_s),
        }
    }

    /// The dispersed EDL of case `case` with its draws `d`.
    ///
    /// # Errors
    /// [`CaseError`]: the atmosphere draw, the EDL.
    pub fn fly(&self, case: u64, d: &CaseDraws) -> Result<EdlTrajectory, CaseError> {
        let table = self.table(case, &d.atmosphere)?;
        fly_edl(&self.edl_config(d), &table).map_err(|source| CaseError::Edl { case, source })
    }

    /// Run case `case`.
    ///
    /// # Errors
    /// [`CaseError`] naming the case.
    pub fn run_case(&self, case: u64) -> Result<CaseResult, CaseError> {
        let d = self.draws(case);
        let track = LanderTrack::new(self.fly(case, &d)?);
        let rel = |source| CaseError::Relay { case, source };
        let assets = self.assets(&d).map_err(rel)?;
        let times = &self.design.times_s;
        let step = times.get(1).map_or(1.0, |t1| t1 - times[0]);
        let window = ((self.mc.window_s / step).round() as usize).max(1);
        let ev = track.edl.events;
        let td = ev.touchdown_s;
        let event_t = [
            0.0,
            ev.parachute_s,
            ev.lander_separation_s,
            td + 60.0,
            td + 300.0,
        ];
        let lander = track.states(times).map_err(|e| rel(RelayError::Track(e)))?;
        let event_states = event_t
            .iter()
            .map(|&t| track.state_at(t))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| rel(RelayError::Track(e)))?;
        let surface = (0..=300)
            .map(|k| track.state_at(td + k as f64))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| rel(RelayError::Track(e)))?;
        let mut out = CaseResult {
            case,
            draws: d.clone(),
            events: ev,
            min_rx_dbm: Vec::with_capacity(assets.len()),
            at_events_dbm: Vec::with_capacity(assets.len()),
            min_elevation_1min_deg: Vec::with_capacity(assets.len()),
            min_elevation_5min_deg: Vec::with_capacity(assets.len()),
            loads: track.edl.loads,
            doppler: self
                .doppler
                .case(
                    &self.eph,
                    References::of(&self.design),
                    &track.edl,
                    self.entry_tdb_s + d.dt_entry_s,
                )
                .map_err(|source| CaseError::Doppler { case, source })?,
        };
        let mut rx = vec![0.0; times.len()];
        for (k, a) in assets.iter().enumerate() {
            let sample = |l: &crate::track::LanderState| -> Result<LinkSample, CaseError> {
                let p = self.point(k, a, l.t_s + d.dt_entry_s).map_err(rel)?;
                Ok(evaluate(a, &self.tx, l, &p))
            };
            for (r, l) in rx.iter_mut().zip(&lander) {
                *r = sample(l)?.rx_dbm().unwrap_or(NO_SIGNAL_DBM);
            }
            out.min_rx_dbm.push(
                trailing_min(&rx, window)
                    .iter()
                    .map(|&v| v as f32)
                    .collect(),
            );
            let mut at = [None; 5];
            for (slot, l) in at.iter_mut().zip(&event_states) {
                *slot = sample(l)?.rx_dbm();
            }
            out.at_events_dbm.push(at);
            let mut e1 = f64::INFINITY;
            let mut e5 = f64::INFINITY;
            for (i, l) in surface.iter().enumerate() {
                let e = sample(l)?.elevation_deg;
                if i <= 60 {
                    e1 = e1.min(e);
                }
                e5 = e5.min(e);
            }
            out.min_elevation_1min_deg.push(e1);
            out.min_elevation_5min_deg.push(e5);
        }
        Ok(out)
    }
}
