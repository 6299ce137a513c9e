//! Mars-GRAM Monte Carlo `Density.txt` profiles as a [`PerturbationEnsemble`].
//!
//! Format: whitespace-separated columns. The first non-blank line is the header (a leading `#`
//! is allowed and removed, as Mars-GRAM writes it); later blank lines and lines starting with `#`
//! are ignored. Columns are found by name (order-independent, others ignored):
//!
//! * `Var_X` — height, km; stored as `h = 1000 · Var_X` m;
//! * `DENSAV` — average (unperturbed) density, kg/m³;
//! * `DENSTOT` — total (perturbed) density, kg/m³.
//!
//! Profiles are stacked one after another: a new profile starts wherever `Var_X` does not
//! increase. Each row gives `x = ln(DENSTOT / DENSAV)`. Every data line must have as many fields
//! as the header; both densities must be finite and > 0; every profile must have exactly the
//! first profile's heights. Errors name the source and the 1-based line. The text is split by
//! the shared reader [`marsnet_scenario::table`].

use marsnet_scenario::table::{Columns, HeaderLine, TableLayout, TextTable};

use crate::ensemble::PerturbationEnsemble;
use crate::error::AtmosphereError;
use crate::rows::Rows;

/// Mars-GRAM `Density.txt` height column (km).
pub const DENSITY_HEIGHT_COLUMN: &str = "Var_X";
/// Mars-GRAM `Density.txt` average-density column (kg/m³).
pub const DENSITY_AVERAGE_COLUMN: &str = "DENSAV";
/// Mars-GRAM `Density.txt` perturbed-density column (kg/m³).
pub const DENSITY_TOTAL_COLUMN: &str = "DENSTOT";

/// The `Density.txt` layout for the shared table reader.
const LAYOUT: TableLayout = TableLayout::whitespace(
    "Mars-GRAM Density.txt",
    "a Mars-GRAM Density.txt header with `Var_X`, `DENSAV` and `DENSTOT` columns",
)
.with_header(HeaderLine::FirstNonBlank);

/// One parsed data row.
struct Row {
    line: usize,
    altitude_m: f64,
    log_ratio: f64,
}

impl PerturbationEnsemble {
    /// Parses stacked Mars-GRAM `Density.txt` profiles (see
    /// [module docs](crate::ensemble_marsgram)); `source` names the file in errors.
    pub fn from_marsgram_density_str(text: &str, source: &str) -> Result<Self, AtmosphereError> {
        let table = TextTable::parse(text, source, LAYOUT)?;
        let Columns { lines, values } = table.numbers(&[
            DENSITY_HEIGHT_COLUMN,
            DENSITY_AVERAGE_COLUMN,
            DENSITY_TOTAL_COLUMN,
        ])?;
        let mut columns = values.into_iter();
        let [heights_km, averages, totals] =
            std::array::from_fn(|_| columns.next().unwrap_or_default());
        let mut rows = Vec::with_capacity(lines.len());
        for (i, &line) in lines.iter().enumerate() {
            let height_km = heights_km[i];
            let altitude_m = height_km * 1000.0;
            let density = |rho: f64, column: &'static str| {
                if !rho.is_finite() || !altitude_m.is_finite() {
                    let (column, value) = if altitude_m.is_finite() {
                        (column, rho)
                    } else {
                        (DENSITY_HEIGHT_COLUMN, height_km)
                    };
                    return Err(AtmosphereError::NonFinite {
                        origin: source.to_owned(),
                        location: format!("line {line}"),
                        column,
                        value,
                    });
                }
                if rho <= 0.0 {
                    return Err(AtmosphereError::NonPositiveDensity {
                        origin: source.to_owned(),
                        location: format!("line {line}, column `{column}`"),
                        altitude_m,
                        density_kg_m3: rho,
                    });
                }
                Ok(rho)
            };
            let average = density(averages[i], DENSITY_AVERAGE_COLUMN)?;
            let total = density(totals[i], DENSITY_TOTAL_COLUMN)?;
            rows.push(Row {
                line,
                altitude_m,
                log_ratio: (total / average).ln(),
            });
        }
        split_profiles(&rows, source)
    }
}

/// Splits rows into profiles where the altitude stops increasing and checks the grids.
fn split_profiles(rows: &[Row], source: &str) -> Result<PerturbationEnsemble, AtmosphereError> {
    let mut starts = vec![0];
    starts.extend((1..rows.len()).filter(|&k| rows[k].altitude_m <= rows[k - 1].altitude_m));
    let n = starts.get(1).copied().unwrap_or(rows.len());
    let reference = &rows[..n];
    for (p, &start) in starts.iter().enumerate().skip(1) {
        let end = starts.get(p + 1).copied().unwrap_or(rows.len());
        let profile = &rows[start..end];
        if profile.len() != n {
            return Err(AtmosphereError::ProfileLength {
                origin: source.to_owned(),
                location: format!("line {}", profile[0].line),
                profile: p,
                rows: profile.len(),
                expected: n,
            });
        }
        if let Some(row) = (0..n).find(|&r| profile[r].altitude_m != reference[r].altitude_m) {
            return Err(AtmosphereError::ProfileGrid {
                origin: source.to_owned(),
                location: format!("line {}", profile[row].line),
                profile: p,
                row,
                altitude_m: profile[row].altitude_m,
                expected_m: reference[row].altitude_m,
            });
        }
    }
    let altitudes_m = reference.iter().map(|r| r.altitude_m).collect();
    let log_ratios = rows.iter().map(|r| r.log_ratio).collect();
    let profiles = if rows.is_empty() { 0 } else { starts.len() };
    PerturbationEnsemble::build(&Rows::in_memory(source), altitudes_m, log_ratios, profiles)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two profiles of three rows in the Mars-GRAM layout (values from the AMAT files); the
    /// rejection table `tests/data/reader-errors.txt` edits the same file.
    const FIXTURE: &str = include_str!("../tests/data/density-two-profiles.txt");

    #[test]
    fn reads_two_stacked_profiles() {
        let e = PerturbationEnsemble::from_marsgram_density_str(FIXTURE, "Density.txt")
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            e.profiles(),
            2,
            "profiles: expected 2, got {}",
            e.profiles()
        );
        let expected_alts = [-5000.0, -4000.0, -3000.0];
        assert_eq!(
            e.altitudes_m(),
            &expected_alts,
            "altitudes: expected {expected_alts:?}, got {:?}",
            e.altitudes_m()
        );
        let expected: [[f64; 3]; 2] = [
            [
                2.107e-2 / 2.073e-2,
                1.923e-2 / 1.885e-2,
                1.718e-2 / 1.713e-2,
            ],
            [
                2.017e-2 / 2.073e-2,
                1.838e-2 / 1.885e-2,
                1.669e-2 / 1.713e-2,
            ],
        ];
        for (p, ratios) in expected.iter().enumerate() {
            for (i, r) in ratios.iter().enumerate() {
                let (want, got) = (r.ln(), e.log_ratio(p)[i]);
                assert!(
                    (got - want).abs() < 1e-15,
                    "profile {p} row {i}: expected {want}, got {got}"
                );
            }
        }
        assert_eq!(e.origin(), "Density.txt", "origin");
    }
}
