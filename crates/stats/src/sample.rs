//! The input checks shared by the statistics routines: a sample must be non-empty and finite.

use crate::error::StatsError;

/// Returns `Err(Empty)` for an empty slice, `Err(NonFinite)` naming the first
/// non-finite value, `Ok(())` otherwise.
pub(crate) fn validate(values: &[f64]) -> Result<(), StatsError> {
    if values.is_empty() {
        return Err(StatsError::Empty);
    }
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(StatsError::NonFinite {
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

/// Validated, ascending-sorted copy of `values` (total order).
pub(crate) fn sorted_copy(values: &[f64]) -> Result<Vec<f64>, StatsError> {
    validate(values)?;
    let mut sorted = values.to_vec();
    sorted.sort_unstable_by(f64::total_cmp);
    Ok(sorted)
}
