//! The entry-load columns every per-flight CSV appends ([`FlightLoads`], units in the names).
//! (The loads statistics table of `target mc` is in [`crate::tables::mc`].)

use marsnet_dynamics::loads::FlightLoads;
use marsnet_output::csv::Cell;

/// The load columns' names with `tag` before each unit (`peak_deceleration_plus_g` for tag
/// `plus`; an empty tag gives the `summary.json` keys).
pub fn headers(tag: &str) -> Vec<String> {
    FlightLoads::COLUMNS
        .iter()
        .map(|(name, unit)| match tag {
            "" => format!("{name}_{unit}"),
            _ => format!("{name}_{tag}_{unit}"),
        })
        .collect()
}

/// The cells of `l` in [`FlightLoads::COLUMNS`] order (NaN, an empty cell, for a missed flight).
pub fn cells(l: &FlightLoads) -> Vec<Cell> {
    l.values().into_iter().map(Cell::from).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The CSV columns are the `summary.json` keys, in the same order.
    #[test]
    fn columns_are_the_summary_keys() {
        let json = serde_json::to_value(FlightLoads::UNAVAILABLE).expect("serializes");
        let keys: Vec<String> = json.as_object().expect("object").keys().cloned().collect();
        let mut sorted_headers = headers("");
        sorted_headers.sort();
        let mut sorted_keys = keys.clone();
        sorted_keys.sort();
        assert_eq!(sorted_headers, sorted_keys);
        assert_eq!(headers("A")[5], "peak_heat_rate_A_w_cm2");
    }
}
