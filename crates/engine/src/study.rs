//! The [`Study`] trait: what an analysis declares and provides to the engine.

use marsnet_scenario::Validate;
use marsnet_stats::{ProgressOptions, Shard};
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::error::StudyError;
use crate::outputs::Outputs;

/// The scenario keys behind the Monte Carlo flags of a study (`--trials N` is `count_key=N`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TrialKeys {
    /// The paper's word for a trial, used in messages and progress bars: `trials`, `samples`,
    /// `cases`.
    pub label: &'static str,
    /// Scenario key holding the number of trials, e.g. `mc.trials`.
    pub count_key: &'static str,
    /// Scenario key holding the seed, e.g. `mc.seed`.
    pub seed_key: &'static str,
}

/// How a study is named and driven.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StudyInfo {
    /// The command, e.g. `target`; also the kind of embedded scenario it takes.
    pub command: &'static str,
    /// The subcommand, e.g. `mc`.
    pub subcommand: &'static str,
    /// The Monte Carlo flags; `None` for a study without trials (a design run).
    pub trials: Option<TrialKeys>,
}

impl StudyInfo {
    /// `command subcommand`, e.g. `target mc`: what summary.json and the manifests call it.
    pub fn name(&self) -> String {
        format!("{} {}", self.command, self.subcommand)
    }
}

/// The trials a scenario asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Plan {
    /// Number of trials of the whole (unsharded) run.
    pub trials: u64,
    /// Seed of the per-trial streams.
    pub seed: u64,
}

/// What the driver tells a study's design step.
#[derive(Debug, Clone)]
pub struct Context {
    /// The shard this run computes (`1/1` for an unsharded run and a merge).
    pub shard: Shard,
    /// Whether progress bars may be drawn (they are drawn only on a terminal).
    pub progress: bool,
}

impl Context {
    /// Progress options for a loop labelled `label`.
    pub fn progress(&self, label: &str) -> ProgressOptions {
        ProgressOptions {
            enabled: self.progress,
            label: label.into(),
        }
    }

    /// Whether this run is one shard of several.
    pub fn is_sharded(&self) -> bool {
        self.shard != Shard::whole()
    }
}

/// The ` (shard K/N)` that a study's announce line carries for one shard of several; empty for
/// an unsharded run.
pub fn shard_suffix(shard: Shard) -> String {
    if shard == Shard::whole() {
        String::new()
    } else {
        format!(" (shard {shard})")
    }
}

/// An analysis: a scenario in, typed results and files out. The engine owns everything else
/// (scenario loading, `--set`, the output folder, trials, seeds, shards, merge, progress,
/// summary.json and run.mcap headers).
///
/// A design study (no trials) returns `None` from [`Study::plan`] and uses `()` as its record.
pub trait Study: Sync {
    /// The scenario (TOML with units in the key names).
    type Scenario: DeserializeOwned + Serialize + Validate + Sync;
    /// What every trial shares, computed once by [`Study::design`].
    type Design: Sync;
    /// One trial's outcome and inputs: the unit that shards are merged from.
    type Record: Serialize + DeserializeOwned + Send + Sync;
    /// The typed `results` of summary.json.
    type Results: Serialize;

    /// Name and flags.
    fn info(&self) -> StudyInfo;

    /// The trials the scenario asks for; `None` for a study without trials.
    fn plan(&self, scenario: &Self::Scenario) -> Option<Plan>;

    /// One line on stderr before the run starts (what is about to be computed).
    fn announce(&self, scenario: &Self::Scenario, scenario_name: &str, shard: Shard) -> String;

    /// Compute what the trials share (a nominal, a design, a setup).
    ///
    /// # Errors
    /// [`StudyError::Input`] for a scenario the analysis cannot take, otherwise
    /// [`StudyError::Analysis`].
    fn design(&self, scenario: &Self::Scenario, ctx: &Context) -> Result<Self::Design, StudyError>;

    /// Trial `index`, drawing only from streams derived from `(seed, index)`.
    ///
    /// # Errors
    /// A failure that ends the run (the run reports the failing trial with the lowest index).
    fn trial(
        &self,
        scenario: &Self::Scenario,
        design: &Self::Design,
        seed: u64,
        index: u64,
    ) -> Result<Self::Record, StudyError>;

    /// The results from the records, in index order (all of a run's, or one shard's).
    ///
    /// # Errors
    /// [`StudyError::Analysis`] when the statistics cannot be formed.
    fn results(
        &self,
        scenario: &Self::Scenario,
        design: &Self::Design,
        records: &[Self::Record],
    ) -> Result<Self::Results, StudyError>;

    /// The human report printed on stdout, from the results only.
    fn report(&self, scenario: &Self::Scenario, results: &Self::Results) -> String;

    /// Write the study's files: CSV tables, run.mcap topics, plots.
    ///
    /// # Errors
    /// A file that cannot be written.
    fn write(
        &self,
        scenario: &Self::Scenario,
        design: &Self::Design,
        results: &Self::Results,
        records: &[Self::Record],
        out: &mut Outputs<'_>,
    ) -> Result<(), StudyError>;
}
