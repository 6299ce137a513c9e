//! The random inputs of one case, each dispersion source from its own stream.
//!
//! Source s of case i draws from `TrialStream::substream(seed, i, s)`: the draws depend only on
//! (seed, case, source) — not on threads, order or sharding — and switching one source off
//! leaves the others' draws unchanged. Distributions (scenario `[mc]`): normal with the given
//! 3σ (σ = 3σ/3) for the entry state, the trigger, the orbiter timing and the flyby targeting;
//! uniform for C_D factors, roll, wrist amplitude and phase; the atmosphere as in 10-target.md
//! (a uniformly drawn Mars-GRAM profile, or standard-normal KL coefficients).

use marsnet_stats::TrialStream;
use serde::{Deserialize, Serialize};

pub use marsnet_atmosphere::dispersion::AtmosphereDraw;
use marsnet_atmosphere::dispersion::DispersionModel;

use crate::scenario::McConfig;

/// Dispersion sources (stream ids).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// Atmosphere profile.
    Atmosphere = 0,
    /// Entry state and time.
    Entry = 1,
    /// Aerodynamics and the deploy trigger.
    Vehicle = 2,
    /// Roll and wrist motion.
    Attitude = 3,
    /// Orbiter timing.
    Orbiter = 4,
    /// Flyby targeting.
    Flyby = 5,
}

/// A flyby's targeting error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FlybyDraw {
    /// ΔB·R, km.
    pub db_r_km: f64,
    /// ΔB·T, km.
    pub db_t_km: f64,
    /// Periapsis time error, s.
    pub dt_s: f64,
}

/// All random inputs of one case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseDraws {
    /// Atmosphere.
    pub atmosphere: AtmosphereDraw,
    /// Entry flight-path angle offset, deg.
    pub dfpa_deg: f64,
    /// Entry heading offset, deg.
    pub dheading_deg: f64,
    /// Entry speed offset, m/s.
    pub dspeed_m_s: f64,
    /// Entry time offset, s (assets' epochs shift by it).
    pub dt_entry_s: f64,
    /// Hypersonic C_D factor.
    pub aeroshell_cd_factor: f64,
    /// Parachute C_D factor.
    pub parachute_cd_factor: f64,
    /// Trigger threshold factor.
    pub trigger_factor: f64,
    /// Roll, deg (None: the scenario's).
    pub roll_deg: Option<f64>,
    /// Wrist amplitude, deg.
    pub wrist_amplitude_deg: f64,
    /// Wrist phase, deg (None: the scenario's).
    pub wrist_phase_deg: Option<f64>,
    /// Orbiter along-track timing (late positive), s, one per orbiter.
    pub orbiter_dt_s: Vec<f64>,
    /// Flyby targeting errors, one per flyby.
    pub flyby: Vec<FlybyDraw>,
}

impl CaseDraws {
    /// Draw case `case` of `seed`; `atmosphere` is the loaded density dispersion.
    pub fn draw(
        cfg: &McConfig,
        seed: u64,
        case: u64,
        orbiters: usize,
        flybys: usize,
        atmosphere: &DispersionModel,
    ) -> Self {
        let s = |src: Source| TrialStream::substream(seed, case, src as u32);
        let atmosphere = atmosphere.draw(|| s(Source::Atmosphere));
        let mut e = s(Source::Entry);
        let dfpa_deg = e.normal(0.0, cfg.entry_fpa_3sigma_deg / 3.0);
        let dheading_deg = e.normal(0.0, cfg.entry_heading_3sigma_deg / 3.0);
        let dspeed_m_s = e.normal(0.0, cfg.entry_speed_3sigma_m_s / 3.0);
        let dt_entry_s = e.normal(0.0, cfg.entry_time_3sigma_s / 3.0);
        let mut v = s(Source::Vehicle);
        let aeroshell_cd_factor = 1.0
            + v.uniform_range(
                -cfg.aeroshell_cd_uniform_fraction,
                cfg.aeroshell_cd_uniform_fraction,
            );
        let parachute_cd_factor = 1.0
            + v.uniform_range(
                -cfg.parachute_cd_uniform_fraction,
                cfg.parachute_cd_uniform_fraction,
            );
        let trigger_factor = 1.0 + v.normal(0.0, cfg.trigger_3sigma_fraction / 3.0);
        let mut a = s(Source::Attitude);
        let roll = a.uniform_range(0.0, 360.0);
        let wrist_amplitude_deg = a.uniform_range(0.0, cfg.wrist_amplitude_max_deg);
        let phase = a.uniform_range(0.0, 360.0);
        let mut o = s(Source::Orbiter);
        let orbiter_dt_s = (0..orbiters)
            .map(|_| o.normal(0.0, cfg.orbiter_timing_3sigma_s / 3.0))
            .collect();
        let mut f = s(Source::Flyby);
        let flyby = (0..flybys)
            .map(|_| FlybyDraw {
                db_r_km: f.normal(0.0, cfg.flyby_b_3sigma_km / 3.0),
                db_t_km: f.normal(0.0, cfg.flyby_b_3sigma_km / 3.0),
                dt_s: f.normal(0.0, cfg.flyby_time_3sigma_s / 3.0),
            })
            .collect();
        Self {
            atmosphere,
            dfpa_deg,
            dheading_deg,
            dspeed_m_s,
            dt_entry_s,
            aeroshell_cd_factor,
            parachute_cd_factor,
            trigger_factor,
            roll_deg: cfg.roll_uniform.then_some(roll),
            wrist_amplitude_deg,
            wrist_phase_deg: cfg.wrist_phase_uniform.then_some(phase),
            orbiter_dt_s,
            flyby,
        }
    }
}
