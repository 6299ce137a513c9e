//! A study computed in memory: design, the trials of a shard and the results, without any
//! file. The driver ([`crate::run`], [`crate::merge`]) writes what this computes; benchmarks,
//! tests and trade studies call it directly.

use marsnet_stats::run_trials;

use crate::error::StudyError;
use crate::study::{Context, Plan, Run, Study};

/// What [`compute`] returns.
pub struct Computed<S: Study> {
    /// The plan read from the scenario (`None` for a study without trials).
    pub plan: Option<Plan>,
    /// The trial indices of the shard, ascending (empty without trials).
    pub indices: Vec<u64>,
    /// The design.
    pub design: S::Design,
    /// The records of `indices`, in that order.
    pub records: Vec<S::Record>,
    /// The results of `records`.
    pub results: S::Results,
}

/// The trial count and seed of `scenario` ([`Study::plan`]).
///
/// # Errors
/// [`StudyError::Analysis`] when a key is missing or not a non-negative integer: the study's
/// [`StudyInfo`] does not match its scenario type.
pub fn plan<S: Study>(scenario: &S::Scenario) -> Result<Option<Plan>, StudyError> {
    S::plan(scenario)
}

/// Design, run the trials of `ctx.shard` on the current rayon pool (each from its own stream
/// `(seed, index)`), and form the results.
///
/// # Errors
/// The study's error from its design, the failing trial with the lowest index, or its
/// results.
pub fn compute<S: Study>(
    study: &S,
    ctx: &Context<'_, S::Scenario>,
) -> Result<Computed<S>, StudyError> {
    let plan = plan::<S>(ctx.scenario)?;
    ctx.check_cancel()?;
    let design = study.design(ctx)?;
    ctx.check_cancel()?;
    let run = Run::<S> {
        scenario: ctx.scenario,
        design: &design,
    };
    let (indices, records) = match plan {
        Some(p) => {
            let indices = ctx.shard.trials(p.trials);
            let progress = ctx.progress(S::INFO.label());
            // The first trial alone, to refuse a run whose records cannot fit in memory
            // before the others are computed ([`crate::memory`]).
            let mut records = Vec::new();
            if let Some(&first) = indices.first() {
                let record = study.trial(run, p.seed, first)?;
                let label = S::INFO.label();
                let (n, factor) = (indices.len() as u64, S::MEMORY_PER_RECORD_BYTE);
                if let Some(problem) = crate::memory::too_large(&record, n, label, factor) {
                    let key = S::INFO.trials.map_or(label, |k| k.count_key);
                    return Err(StudyError::input(key, problem));
                }
                records.reserve_exact(indices.len());
                records.push(record);
            }
            let rest = indices.get(1..).unwrap_or_default();
            records.extend(run_trials(rest, &progress, |i| {
                ctx.check_cancel()?;
                study.trial(run, p.seed, i)
            })?);
            (indices, records)
        }
        None => (Vec::new(), Vec::new()),
    };
    ctx.check_cancel()?;
    let results = study.results(run, &records)?;
    Ok(Computed {
        plan,
        indices,
        design,
        records,
        results,
    })
}
