//! The [`Study`] trait: what an analysis declares and provides to the engine.

use std::sync::atomic::{AtomicBool, Ordering};

use marsnet_scenario::{Validate, unsigned_at};
use marsnet_stats::{ProgressOptions, Shard};
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::error::StudyError;
use crate::outputs::Outputs;

/// The scenario keys behind the Monte Carlo flags of a study (`--trials N` is `count_key=N`).
/// The last part of the count key is the paper's word for a trial (`mc.samples`: `samples`),
/// used in messages and progress bars.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TrialKeys {
    /// Scenario key holding the number of trials, e.g. `mc.trials`.
    pub count_key: &'static str,
    /// Scenario key holding the seed, e.g. `mc.seed`.
    pub seed_key: &'static str,
}

impl TrialKeys {
    /// The paper's word for a trial: the last part of the count key.
    pub fn label(&self) -> &'static str {
        self.count_key.rsplit('.').next().unwrap_or(self.count_key)
    }
}

/// How a study is named and driven.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StudyInfo {
    /// The command, e.g. `target`; also the kind of embedded scenario it takes.
    pub command: &'static str,
    /// The subcommand, e.g. `mc` (empty for a command without subcommands).
    pub subcommand: &'static str,
    /// The Monte Carlo flags; `None` for a study without trials (a design run).
    pub trials: Option<TrialKeys>,
}

impl StudyInfo {
    /// A study without trials (a design run).
    pub const fn design(command: &'static str, subcommand: &'static str) -> Self {
        Self {
            command,
            subcommand,
            trials: None,
        }
    }

    /// A Monte Carlo study whose trial count and seed are the scenario keys `count_key` and
    /// `seed_key` (e.g. `mc.samples`, `mc.seed`).
    pub const fn monte_carlo(
        command: &'static str,
        subcommand: &'static str,
        count_key: &'static str,
        seed_key: &'static str,
    ) -> Self {
        Self {
            command,
            subcommand,
            trials: Some(TrialKeys {
                count_key,
                seed_key,
            }),
        }
    }

    /// `command subcommand`, e.g. `target mc`: what summary.json and the manifests call it.
    pub fn name(&self) -> String {
        if self.subcommand.is_empty() {
            self.command.to_string()
        } else {
            format!("{} {}", self.command, self.subcommand)
        }
    }

    /// The default output folder's name, `<command>-<subcommand>` (`<command>` for a command
    /// without subcommands, such as `trade`).
    pub fn folder(&self) -> String {
        self.name().replace(' ', "-")
    }

    /// The paper's word for a trial (`trials` for a study without any).
    pub fn label(&self) -> &'static str {
        self.trials.map_or("trials", |k| k.label())
    }
}

/// The trials a scenario asks for (read by the engine from the keys of [`TrialKeys`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Plan {
    /// Number of trials of the whole (unsharded) run.
    pub trials: u64,
    /// Seed of the per-trial streams.
    pub seed: u64,
}

/// What the driver tells a study before its trials: the scenario and how it is being run.
#[derive(Debug, Clone)]
pub struct Context<'a, Sc> {
    /// The scenario.
    pub scenario: &'a Sc,
    /// The scenario's name (an embedded name or the file's path), for messages.
    pub scenario_name: &'a str,
    /// The shard this run computes (`1/1` for an unsharded run and a merge).
    pub shard: Shard,
    /// Whether progress bars may be drawn (they are drawn only on a terminal).
    pub progress: bool,
    /// When set and raised, the run stops after the trial or step in progress
    /// ([`StudyError::Interrupted`]); nothing is written.
    pub cancel: Option<&'a AtomicBool>,
    /// What this run shares with others of the same caller (a trade's points): see
    /// [`Context::shared_or_compute`].
    pub shared: Option<&'a crate::SharedStore>,
}

impl<'a, Sc> Context<'a, Sc> {
    /// An unsharded run of `scenario` without progress bars (benchmarks, tests, trades).
    pub fn quiet(scenario: &'a Sc) -> Self {
        Self {
            scenario,
            scenario_name: "",
            shard: Shard::whole(),
            progress: false,
            cancel: None,
            shared: None,
        }
    }

    /// `f()`, or the value another run of the same caller computed under `key()` (only with a
    /// [`Self::shared`] store; the key must spell out everything `f` reads).
    ///
    /// # Errors
    /// `f`'s error.
    pub fn shared_or_compute<T, E>(
        &self,
        key: impl FnOnce() -> String,
        f: impl FnOnce() -> Result<T, E>,
    ) -> Result<std::sync::Arc<T>, E>
    where
        T: std::any::Any + Send + Sync,
    {
        match self.shared {
            Some(store) => store.get_or_try_insert(&key(), f),
            None => f().map(std::sync::Arc::new),
        }
    }

    /// [`StudyError::Interrupted`] when the run was asked to stop.
    ///
    /// # Errors
    /// When [`Self::cancel`] is raised.
    pub fn check_cancel(&self) -> Result<(), crate::StudyError> {
        match self.cancel {
            Some(flag) if flag.load(Ordering::Relaxed) => Err(StudyError::Interrupted),
            _ => Ok(()),
        }
    }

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

    /// The ` (shard K/N)` that an announce line carries for one shard of several; empty for an
    /// unsharded run.
    pub fn shard_suffix(&self) -> String {
        if self.is_sharded() {
            format!(" (shard {})", self.shard)
        } else {
            String::new()
        }
    }
}

/// A designed run: the scenario and what its trials share. Handed to [`Study::trial`] and
/// [`Study::results`].
pub struct Run<'a, S: Study + ?Sized> {
    /// The scenario.
    pub scenario: &'a S::Scenario,
    /// The design ([`Study::design`]).
    pub design: &'a S::Design,
}

impl<S: Study + ?Sized> Clone for Run<'_, S> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<S: Study + ?Sized> Copy for Run<'_, S> {}

/// A finished run, handed to [`Study::write`]: the designed run, its records in index order
/// and its results.
pub struct Done<'a, S: Study + ?Sized> {
    /// The scenario.
    pub scenario: &'a S::Scenario,
    /// The design.
    pub design: &'a S::Design,
    /// The records of every trial, in index order (empty for a study without trials).
    pub records: &'a [S::Record],
    /// The results.
    pub results: &'a S::Results,
}

impl<S: Study + ?Sized> Clone for Done<'_, S> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<S: Study + ?Sized> Copy for Done<'_, S> {}

/// An analysis: a scenario in, typed results and files out. The engine owns everything else
/// (scenario loading, `--set`, the output folder, trials, seeds, shards, merge, progress,
/// summary.json and run.mcap headers).
///
/// A study with trials names the scenario keys of its trial count and seed in
/// [`StudyInfo::trials`]; the engine reads them, applies `--trials`/`--seed` to them and runs
/// [`Study::trial`] for the indices of the shard. A design study (no trials) leaves `trial` to
/// its default and uses `()` as its record.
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
    const INFO: StudyInfo;

    /// Bytes of memory a held record takes, with its share of the tables built from it, per
    /// byte of its MessagePack encoding: what [`crate::run`] and [`crate::merge`] multiply the
    /// first record's size and the trial count by to refuse a run that cannot fit in memory.
    /// Measure it (peak RSS over trials against the record's encoded size) for a new study.
    const MEMORY_PER_RECORD_BYTE: u64 = 10;

    /// The trial count and seed of `scenario`. Default: read at the keys
    /// [`StudyInfo::trials`] names ([`crate::plan`]); a study whose trials are derived (a
    /// trade's grid points) computes them.
    ///
    /// # Errors
    /// [`StudyError::Analysis`] when the plan cannot be read.
    fn plan(scenario: &Self::Scenario) -> Result<Option<Plan>, StudyError>
    where
        Self: Sized,
    {
        plan_at_keys::<Self>(scenario)
    }

    /// One line on stderr before the run starts (what is about to be computed).
    fn announce(&self, ctx: &Context<'_, Self::Scenario>) -> String;

    /// Compute what the trials share (a nominal, a design, a setup).
    ///
    /// # Errors
    /// [`StudyError::Input`] for a scenario the analysis cannot take, otherwise
    /// [`StudyError::Analysis`].
    fn design(&self, ctx: &Context<'_, Self::Scenario>) -> Result<Self::Design, StudyError>;

    /// Trial `index`, drawing only from streams derived from `(seed, index)`. The engine calls
    /// it only for a study whose [`StudyInfo::trials`] is set; the default refuses.
    ///
    /// # Errors
    /// A failure that ends the run (the run reports the failing trial with the lowest index).
    fn trial(&self, run: Run<'_, Self>, seed: u64, index: u64) -> Result<Self::Record, StudyError> {
        let _ = (run, seed);
        Err(StudyError::analysis(
            format!("trial {index}"),
            format!("`{}` has no trials", Self::INFO.name()),
        ))
    }

    /// Check a record read back from a shard (`merge`): its values finite and physical where
    /// the analysis requires it. The message names the field and what is allowed; the engine
    /// adds the file and trial. Default: every record is accepted.
    ///
    /// # Errors
    /// What is wrong with the record.
    fn check_record(&self, record: &Self::Record) -> Result<(), String> {
        let _ = record;
        Ok(())
    }

    /// The results from the records, in index order (all of a run's, or one shard's).
    ///
    /// # Errors
    /// [`StudyError::Analysis`] when the statistics cannot be formed.
    fn results(
        &self,
        run: Run<'_, Self>,
        records: &[Self::Record],
    ) -> Result<Self::Results, StudyError>;

    /// The human report printed on stdout, from the results only.
    fn report(&self, scenario: &Self::Scenario, results: &Self::Results) -> String;

    /// Write the study's files: CSV tables, run.mcap topics, plots.
    ///
    /// # Errors
    /// A file that cannot be written.
    fn write(&self, done: Done<'_, Self>, out: &mut Outputs<'_>) -> Result<(), StudyError>;
}

/// [`Study::plan`]'s default: the trial count and seed at the keys [`StudyInfo::trials`]
/// names.
///
/// # Errors
/// [`StudyError::Analysis`] when a key is missing or not a non-negative integer: the
/// study's [`StudyInfo`] does not match its scenario type.
pub fn plan_at_keys<S: Study>(scenario: &S::Scenario) -> Result<Option<Plan>, StudyError> {
    let info: StudyInfo = S::INFO;
    let Some(keys) = info.trials else {
        return Ok(None);
    };
    let read = |key: &str| {
        unsigned_at(scenario, key).ok_or_else(|| {
            StudyError::analysis(
                "reading the trial plan",
                format!("scenario key `{key}` is not a non-negative integer"),
            )
        })
    };
    Ok(Some(Plan {
        trials: read(keys.count_key)?,
        seed: read(keys.seed_key)?,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trial_labels_are_the_count_keys_last_part() {
        let info = StudyInfo::monte_carlo("tcm", "mc", "mc.samples", "mc.seed");
        assert_eq!(info.label(), "samples");
        assert_eq!(info.name(), "tcm mc");
        let flat = StudyInfo::monte_carlo("toy", "mc", "trials", "seed");
        assert_eq!(flat.label(), "trials");
        assert_eq!(StudyInfo::design("link", "design").label(), "trials");
    }

    #[test]
    fn shard_suffix_only_for_one_shard_of_several() {
        let sc = ();
        let whole = Context::quiet(&sc);
        assert_eq!(whole.shard_suffix(), "");
        let part = Context {
            shard: Shard { index: 2, count: 3 },
            ..Context::quiet(&sc)
        };
        assert!(part.is_sharded());
        assert_eq!(part.shard_suffix(), " (shard 2/3)");
    }
}
