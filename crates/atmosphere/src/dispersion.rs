//! The Monte Carlo density dispersion shared by every analysis: the configured model
//! ([`AtmosphereDispersion`], scenario key `mc.atmosphere` with `mc.ensembles` / `mc.kl_model`),
//! its loaded form ([`DispersionModel`]), one trial's draw ([`AtmosphereDraw`]) and the
//! dispersed density table the trial flies ([`DispersionModel::apply`]).
//!
//! A draw takes the trial's atmosphere stream only: an `ensemble` draw is one uniform profile
//! index over the pooled ensembles ([`TrialStream::index`]), a `kl` draw the model's standard
//! normal coefficients in mode order ([`TrialStream::fill_standard_normal`]), `none` draws
//! nothing. The dispersed table is `ρ'(h) = ρ_nom(h) · exp(x(h))` with `x` the drawn profile
//! ([`PerturbationEnsemble::apply`], [`KlModel::apply`]).

use marsnet_scenario::Invalid;
use marsnet_stats::TrialStream;
use serde::{Deserialize, Serialize};

use crate::dispersion_embedded::{ensemble_names, kl_model_names};
use crate::ensemble::PerturbationEnsemble;
use crate::error::AtmosphereError;
use crate::kl::KlModel;
use crate::table::DensityTable;

/// Which density dispersion a Monte Carlo uses (scenario `mc.atmosphere`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AtmosphereDispersion {
    /// The nominal atmosphere in every trial.
    None,
    /// One Mars-GRAM Monte Carlo profile per trial, drawn uniformly from the pooled ensembles.
    Ensemble,
    /// A profile synthesised from the Karhunen–Loève model with standard-normal coefficients.
    Kl,
}

/// The atmosphere of one trial.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum AtmosphereDraw {
    /// Nominal table.
    Nominal,
    /// Profile index into the pooled ensembles.
    Profile(usize),
    /// Standard-normal KL coefficients.
    Kl(Vec<f64>),
}

/// Why the dispersion model could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum DispersionError {
    /// An ensemble named by `mc.ensembles` is unknown, or the ensembles do not pool.
    #[error("atmosphere dispersion: mc.ensembles")]
    Ensembles(#[source] AtmosphereError),
    /// The KL model named by `mc.kl_model` is unknown.
    #[error("atmosphere dispersion: mc.kl_model")]
    KlModel(#[source] AtmosphereError),
}

/// The loaded dispersion: the pooled ensembles or the KL model the configuration names.
#[derive(Debug, Clone)]
pub enum DispersionModel {
    /// No dispersion.
    None,
    /// The pooled perturbation ensembles.
    Ensemble(PerturbationEnsemble),
    /// The KL model.
    Kl(KlModel),
}

impl DispersionModel {
    /// Load the embedded ensembles (pooled in order) or KL model that `kind` uses.
    ///
    /// # Errors
    /// [`DispersionError`] naming the key whose model failed.
    pub fn load(
        kind: AtmosphereDispersion,
        ensembles: &[String],
        kl_model: &str,
    ) -> Result<Self, DispersionError> {
        Ok(match kind {
            AtmosphereDispersion::None => Self::None,
            AtmosphereDispersion::Ensemble => {
                let sets = ensembles
                    .iter()
                    .map(|n| PerturbationEnsemble::embedded(n))
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(DispersionError::Ensembles)?;
                Self::Ensemble(
                    PerturbationEnsemble::concat(&sets).map_err(DispersionError::Ensembles)?,
                )
            }
            AtmosphereDispersion::Kl => {
                Self::Kl(KlModel::embedded(kl_model).map_err(DispersionError::KlModel)?)
            }
        })
    }

    /// Profiles in the pooled ensemble (1 without).
    pub fn profiles(&self) -> usize {
        match self {
            Self::Ensemble(e) => e.profiles(),
            _ => 1,
        }
    }

    /// KL modes (0 without).
    pub fn kl_modes(&self) -> usize {
        match self {
            Self::Kl(m) => m.modes(),
            _ => 0,
        }
    }

    /// One trial's draw from its atmosphere stream (`none` draws nothing from it).
    pub fn draw(&self, stream: impl FnOnce() -> TrialStream) -> AtmosphereDraw {
        match self {
            Self::None => AtmosphereDraw::Nominal,
            Self::Ensemble(e) => AtmosphereDraw::Profile(stream().index(e.profiles())),
            Self::Kl(m) => {
                let mut xi = vec![0.0; m.modes()];
                stream().fill_standard_normal(&mut xi);
                AtmosphereDraw::Kl(xi)
            }
        }
    }

    /// Whether `draw` leaves the nominal atmosphere as it is (the nominal draw, or a draw this
    /// model does not make).
    pub fn is_nominal(&self, draw: &AtmosphereDraw) -> bool {
        !matches!(
            (self, draw),
            (Self::Ensemble(_), AtmosphereDraw::Profile(_)) | (Self::Kl(_), AtmosphereDraw::Kl(_))
        )
    }

    /// The table a trial with `draw` flies: `nominal` dispersed by the drawn profile, `None`
    /// when the draw is nominal ([`Self::is_nominal`]).
    ///
    /// # Errors
    /// [`AtmosphereError`] when the profile index or coefficient count does not fit the model.
    pub fn apply(
        &self,
        draw: &AtmosphereDraw,
        nominal: &DensityTable,
    ) -> Result<Option<DensityTable>, AtmosphereError> {
        Ok(match (self, draw) {
            (Self::Ensemble(e), AtmosphereDraw::Profile(k)) => Some(e.apply(*k, nominal)?),
            (Self::Kl(m), AtmosphereDraw::Kl(xi)) => Some(m.apply(xi, nominal)?),
            _ => None,
        })
    }
}

/// Check the dispersion keys of a `[mc]` table: `mc.ensembles` names at least one known
/// ensemble for `ensemble`, `mc.kl_model` a known model for `kl`.
pub fn validate_into(
    v: &mut Vec<Invalid>,
    kind: AtmosphereDispersion,
    ensembles: &[String],
    kl_model: &str,
) {
    if kind == AtmosphereDispersion::Ensemble {
        if ensembles.is_empty() {
            v.push(Invalid::new(
                "mc.ensembles",
                "needs at least one ensemble for atmosphere = \"ensemble\"",
            ));
        }
        let known = ensemble_names();
        for (k, e) in ensembles.iter().enumerate() {
            if !known.contains(&e.as_str()) {
                v.push(Invalid::new(
                    format!("mc.ensembles[{k}]"),
                    format!("unknown ensemble `{e}`; allowed: {}", known.join(", ")),
                ));
            }
        }
    }
    if kind == AtmosphereDispersion::Kl {
        let known = kl_model_names();
        if !known.contains(&kl_model) {
            v.push(Invalid::new(
                "mc.kl_model",
                format!(
                    "unknown KL model `{kl_model}`; allowed: {}",
                    known.join(", ")
                ),
            ));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_match_the_streams_they_take() {
        let e = DispersionModel::load(
            AtmosphereDispersion::Ensemble,
            &["marsgram2010-mc200-lat00n".into()],
            "",
        )
        .expect("embedded ensemble");
        let s = || TrialStream::substream(7, 3, 0);
        assert_eq!(e.draw(s), AtmosphereDraw::Profile(s().index(e.profiles())));
        let kl = DispersionModel::load(AtmosphereDispersion::Kl, &[], "marsgram2010-mc200-kl")
            .expect("embedded KL model");
        let mut xi = vec![0.0; kl.kl_modes()];
        s().fill_standard_normal(&mut xi);
        assert_eq!(kl.draw(s), AtmosphereDraw::Kl(xi));
        assert_eq!(DispersionModel::None.draw(s), AtmosphereDraw::Nominal);
        assert!(kl.is_nominal(&AtmosphereDraw::Profile(0)));
    }

    #[test]
    fn unknown_names_are_invalid() {
        let mut v = Vec::new();
        validate_into(&mut v, AtmosphereDispersion::Ensemble, &["x".into()], "y");
        validate_into(&mut v, AtmosphereDispersion::Kl, &[], "y");
        assert_eq!(v.len(), 2);
        assert!(matches!(
            DispersionModel::load(AtmosphereDispersion::Kl, &[], "y"),
            Err(DispersionError::KlModel(_))
        ));
    }
}
