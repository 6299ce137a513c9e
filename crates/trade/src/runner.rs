//! One point of a trade: the analysis run in memory on the base scenario with the point's
//! overrides, its results as JSON. The command's study type is erased here, so the trade holds
//! any analysis.

use marsnet_engine::{Context, SharedStore, Study, StudyError, compute};
use marsnet_scenario::{Override, Source, load};

/// Runs one analysis command at any point of a trade.
pub trait PointRunner: Send + Sync {
    /// The command, e.g. `tcm mc`.
    fn command(&self) -> String;

    /// The scenario key of the command's trial count and seed (`None` for a design run).
    fn trial_keys(&self) -> Option<(&'static str, &'static str)>;

    /// The run at `overrides` (applied after the base scenario's text), in memory: its
    /// summary.json `results` as JSON.
    ///
    /// # Errors
    /// The scenario the overrides make ([`StudyError::Input`]) or the analysis.
    fn run(&self, overrides: &[Override]) -> Result<serde_json::Value, StudyError>;

    /// The trial count of the run at `overrides` (`None` for a design run).
    ///
    /// # Errors
    /// The scenario the overrides make ([`StudyError::Input`]).
    fn trials_at(&self, overrides: &[Override]) -> Result<Option<u64>, StudyError>;

    /// (values computed, values reused) of the points' shared store so far (designs the
    /// points share, [`SharedStore`]).
    fn shared_counts(&self) -> (usize, usize);
}

/// The [`PointRunner`] of study `S` on the base scenario `source`. Its points share one
/// [`SharedStore`]: what a study keeps there (a design the varied keys do not touch) is
/// computed once for the whole trade.
pub struct Runner<S: Study> {
    study: S,
    source: Source,
    shared: SharedStore,
}

impl<S: Study> Runner<S> {
    /// Runs `study` on `source`.
    pub fn new(study: S, source: Source) -> Self {
        Self {
            study,
            source,
            shared: SharedStore::new(),
        }
    }
}

impl<S: Study + Send> PointRunner for Runner<S> {
    fn command(&self) -> String {
        S::INFO.name()
    }

    fn trial_keys(&self) -> Option<(&'static str, &'static str)> {
        S::INFO.trials.map(|k| (k.count_key, k.seed_key))
    }

    fn shared_counts(&self) -> (usize, usize) {
        self.shared.counts()
    }

    fn trials_at(&self, overrides: &[Override]) -> Result<Option<u64>, StudyError> {
        let loaded = load::<S::Scenario>(&self.source, overrides)
            .map_err(|e| StudyError::input("the points' scenario", e))?;
        Ok(S::plan(&loaded.scenario)?.map(|p| p.trials))
    }

    fn run(&self, overrides: &[Override]) -> Result<serde_json::Value, StudyError> {
        let loaded = load::<S::Scenario>(&self.source, overrides)
            .map_err(|e| StudyError::input("the point's scenario", e))?;
        let ctx = Context {
            shared: Some(&self.shared),
            ..Context::quiet(&loaded.scenario)
        };
        let c = compute(&self.study, &ctx)?;
        serde_json::to_value(&c.results)
            .map_err(|e| StudyError::analysis("the point's results as JSON", e))
    }
}
