//! The memory a run will hold, estimated before its trials, against what the machine has: a
//! trial count the scenario bounds accept can still need more memory than the machine has
//! (every record is kept for the exact statistics), and such a run is refused at the start with
//! the estimate instead of being killed half-way.
//!
//! Estimate: `trials × encoded record bytes × factor`. The encoded (MessagePack) size of the
//! first trial's record is measured; a record in memory, with its share of the tables built
//! from it (CSV text, plots' data), takes a study-specific multiple of that
//! ([`crate::Study::MEMORY_PER_RECORD_BYTE`], measured per analysis from peak RSS: 1.25 for
//! `link mc`, 3.2 for `target mc`, 9.1 for `tcm mc`; declared 2, 4 and 10). The budget is 90 %
//! of `MemAvailable` in `/proc/meminfo`; where that cannot be read nothing is refused.

use serde::Serialize;

/// Bytes of memory available now (`MemAvailable`), if the system says.
fn available_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kib.checked_mul(1024)
}

fn gib(bytes: u64) -> f64 {
    bytes as f64 / f64::from(1u32 << 30)
}

/// Why `trials` records like `sample` would not fit in memory (`label` is the paper's word
/// for a trial), if they would not.
/// (`factor`: in-memory bytes per encoded byte, [`crate::Study::MEMORY_PER_RECORD_BYTE`]).
pub(crate) fn too_large<R: Serialize>(
    sample: &R,
    trials: u64,
    label: &str,
    factor: u64,
) -> Option<String> {
    let record = rmp_serde::to_vec(sample).ok()?.len() as u64;
    exceeds(trials.saturating_mul(record), trials, label, factor)
}

/// Why `trials` records of `encoded` bytes in all would not fit in memory, if they would not.
pub(crate) fn exceeds(encoded: u64, trials: u64, label: &str, factor: u64) -> Option<String> {
    let record = encoded / trials.max(1);
    let need = encoded.saturating_mul(factor);
    let budget = available_bytes()? / 10 * 9;
    (need > budget).then(|| {
        format!(
            "{trials} {label} need about {:.1} GiB of memory (a record is {record} bytes, about \
             {factor}× that in memory with its tables) and this machine has {:.1} GiB \
             available: run at most about {} {label} here, or split the run with --shard K/N and \
             `marsnet merge` it on a larger machine",
            gib(need),
            gib(budget),
            budget / record.max(1) / factor.max(1)
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_larger_than_the_machine_is_refused_with_its_estimate() {
        let record = vec![0.5_f64; 100];
        assert_eq!(
            too_large(&record, 10, "trials", 10),
            None,
            "a small run fits"
        );
        if available_bytes().is_some() {
            let e = too_large(&record, u64::MAX / 4, "samples", 10).expect("cannot fit");
            assert!(
                e.contains("samples need about") && e.contains("--shard"),
                "{e}"
            );
        }
    }
}
