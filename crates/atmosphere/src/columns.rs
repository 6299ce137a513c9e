//! Column names of the dispersion CSV formats: fixed leading columns, then one numbered column
//! per profile or mode, named by a prefix and the 0-based index with at least three digits
//! (`p000`, `p001`, …, `p1000`; `mode_000`, …).

/// Name of numbered column `k`.
pub(crate) fn numbered(prefix: &str, k: usize) -> String {
    format!("{prefix}{k:03}")
}

/// Whether `names` is `fixed`, then at least `min_numbered` columns `numbered(prefix, 0)`,
/// `numbered(prefix, 1)`, … in order.
pub(crate) fn is_numbered_header(
    names: &[&str],
    fixed: &[&str],
    prefix: &str,
    min_numbered: usize,
) -> bool {
    names.len() >= fixed.len() + min_numbered
        && names[..fixed.len()] == *fixed
        && names[fixed.len()..]
            .iter()
            .enumerate()
            .all(|(k, n)| *n == numbered(prefix, k))
}
