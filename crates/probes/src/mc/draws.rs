//! The random inputs of one trial, each dispersion source from its own stream.
//!
//! Source s of trial i draws from `TrialStream::substream(seed, i, s)`, so switching a source
//! off (for the variance decomposition) leaves every other source's draws unchanged, and the
//! draws depend only on (seed, trial index, source) — not on threads, order or sharding.

use marsnet_stats::TrialStream;
use serde::Serialize;

pub use marsnet_atmosphere::dispersion::AtmosphereDraw;
use marsnet_atmosphere::dispersion::DispersionModel;

use crate::scenario::McConfig;

/// A dispersion source of Table 3.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Source {
    /// Atmospheric density profile.
    Atmosphere,
    /// Entry flight-path angle.
    EntryFpa,
    /// Entry speed.
    EntrySpeed,
    /// Probe ballistic coefficients.
    Beta,
    /// Jettison speeds.
    JettisonSpeed,
}

impl Source {
    /// All sources, in stream-id order.
    pub const ALL: [Source; 5] = [
        Source::Atmosphere,
        Source::EntryFpa,
        Source::EntrySpeed,
        Source::Beta,
        Source::JettisonSpeed,
    ];

    /// Stream id of the source.
    pub fn id(self) -> u32 {
        self as u32
    }

    /// Display name.
    pub fn name(self) -> &'static str {
        match self {
            Source::Atmosphere => "atmospheric density",
            Source::EntryFpa => "entry flight-path angle",
            Source::EntrySpeed => "entry speed",
            Source::Beta => "probe beta",
            Source::JettisonSpeed => "jettison speed",
        }
    }
}

/// All random inputs of one trial.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Draws {
    /// Atmosphere.
    pub atmosphere: AtmosphereDraw,
    /// Entry flight-path angle offset, rad.
    pub dfpa_rad: f64,
    /// Entry speed offset, m/s.
    pub dspeed_m_s: f64,
    /// β multipliers, one per probe.
    pub beta_factor: Vec<f64>,
    /// Jettison-speed multipliers, one per probe.
    pub vj_factor: Vec<f64>,
}

impl Draws {
    /// No dispersion at all (the nominal network).
    pub fn nominal(probes: usize) -> Self {
        Self {
            atmosphere: AtmosphereDraw::Nominal,
            dfpa_rad: 0.0,
            dspeed_m_s: 0.0,
            beta_factor: vec![1.0; probes],
            vj_factor: vec![1.0; probes],
        }
    }

    /// Draw trial `trial` of `seed`; `atmosphere` is the loaded density dispersion. A source
    /// with zero magnitude keeps its nominal value.
    pub fn draw(
        cfg: &McConfig,
        seed: u64,
        trial: u64,
        probes: usize,
        atmosphere: &DispersionModel,
    ) -> Self {
        let mut d = Self::nominal(probes);
        let s = |src: Source| TrialStream::substream(seed, trial, src.id());
        d.atmosphere = atmosphere.draw(|| s(Source::Atmosphere));
        d.dfpa_rad = s(Source::EntryFpa).normal(0.0, cfg.fpa_3sigma_deg.to_radians() / 3.0);
        d.dspeed_m_s = s(Source::EntrySpeed).normal(0.0, cfg.speed_3sigma_m_s / 3.0);
        let mut sb = s(Source::Beta);
        let mut sv = s(Source::JettisonSpeed);
        for k in 0..probes {
            d.beta_factor[k] =
                1.0 + sb.uniform_range(-cfg.beta_uniform_fraction, cfg.beta_uniform_fraction);
            d.vj_factor[k] =
                1.0 + sv.uniform_range(-cfg.vj_uniform_fraction, cfg.vj_uniform_fraction);
        }
        d
    }

    /// This trial with `source` taken from `other` (pick-freeze sampling).
    pub fn with_source_from(&self, other: &Draws, source: Source) -> Self {
        let mut d = self.clone();
        match source {
            Source::Atmosphere => d.atmosphere = other.atmosphere.clone(),
            Source::EntryFpa => d.dfpa_rad = other.dfpa_rad,
            Source::EntrySpeed => d.dspeed_m_s = other.dspeed_m_s,
            Source::Beta => d.beta_factor = other.beta_factor.clone(),
            Source::JettisonSpeed => d.vj_factor = other.vj_factor.clone(),
        }
        d
    }

    /// Only `source` dispersed; every other input nominal.
    pub fn only(&self, source: Source) -> Self {
        Self::nominal(self.beta_factor.len()).with_source_from(self, source)
    }
}
