//! Compact CSV format of a [`PerturbationEnsemble`].
//!
//! ```text
//! # comment lines start with '#' (attribution, provenance); blank lines are ignored
//! altitude_m,p000,p001,...,p199
//! -5000,0.016280,-0.027390,...
//! -4000,0.019963,-0.025247,...
//! ```
//!
//! The header is `altitude_m` followed by one column per profile named `p` + the 0-based index
//! with at least three digits (`p000`, `p001`, …, `p1000`, …), in order. Each following line is
//! one altitude (m, strictly increasing) and the log ratios `x_p(h) = ln(ρ_p/ρ̄)` of every
//! profile at it. [`PerturbationEnsemble::to_csv_string`] writes altitudes in Rust's shortest
//! round-trip form and log ratios with 6 decimals (absolute precision 5·10⁻⁷ in `ln ρ`, i.e. a
//! relative density precision of 5·10⁻⁷, well below the 4-significant-digit rounding of the
//! Mars-GRAM densities, ≥ 5·10⁻⁵ relative); reading and re-writing reproduces the text exactly.
//! The text is split by the shared reader [`marsnet_scenario::table`]; errors name the line.

use std::fmt::Write as _;

use marsnet_scenario::table::{Columns, TableLayout, TextTable};

use crate::columns::{is_numbered_header, numbered};
use crate::ensemble::PerturbationEnsemble;
use crate::error::AtmosphereError;
use crate::rows::Rows;

/// Decimals of the log ratios written by [`PerturbationEnsemble::to_csv_string`].
pub const ENSEMBLE_CSV_DECIMALS: usize = 6;

/// Prefix of the profile columns (`p000`, `p001`, …).
const PROFILE_PREFIX: &str = "p";

/// The compact-CSV layout for the shared table reader.
const LAYOUT: TableLayout = TableLayout::csv(
    "CSV",
    "`altitude_m,p000,p001,...` (one column per profile, in order)",
);

impl PerturbationEnsemble {
    /// The ensemble in the compact CSV format (see [module docs](crate::ensemble_csv)), with
    /// one leading comment line naming the content. Prepend attribution comments as needed.
    pub fn to_csv_string(&self) -> String {
        let (n, count) = (self.altitudes_m().len(), self.profiles());
        let mut out = String::with_capacity(64 + 6 * count + n * (12 + 11 * count));
        let _ = writeln!(
            out,
            "# marsnet perturbation ensemble: ln(rho/rho_mean), {count} profiles x {n} altitudes"
        );
        out.push_str("altitude_m");
        for p in 0..count {
            let _ = write!(out, ",{}", numbered(PROFILE_PREFIX, p));
        }
        out.push('\n');
        for (i, h) in self.altitudes_m().iter().enumerate() {
            let _ = write!(out, "{h}");
            for p in 0..count {
                let _ = write!(out, ",{:.*}", ENSEMBLE_CSV_DECIMALS, self.log_ratio(p)[i]);
            }
            out.push('\n');
        }
        out
    }

    /// Parses the compact CSV format (see [module docs](crate::ensemble_csv)); `source` names
    /// the file in errors, which give the 1-based line.
    pub fn from_csv_str(text: &str, source: &str) -> Result<Self, AtmosphereError> {
        let table = TextTable::parse(text, source, LAYOUT)?;
        table
            .expect_header(|names| is_numbered_header(names, &["altitude_m"], PROFILE_PREFIX, 1))?;
        let count = table.columns().len() - 1;
        let Columns { lines, values } = table.all_numbers()?;
        let mut columns = values.into_iter();
        let altitudes = columns.next().unwrap_or_default();
        // One column per profile: concatenated, they are the profile-major storage.
        let log_ratios = columns.flatten().collect();
        Self::build(&Rows::text(source, &lines), altitudes, log_ratios, count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_is_exact_to_the_printed_precision() {
        let alts = vec![-5000.0, -4000.0, 0.5, 150_000.0];
        let profiles = vec![
            vec![0.016_280_123_4, -1.0 / 3.0, 1e-9, -0.0],
            vec![2.345_678_949e-3, 0.999_999_95, -1.5, 4.2e-7],
        ];
        let e = PerturbationEnsemble::new(alts.clone(), profiles.clone())
            .unwrap_or_else(|e| panic!("{e}"));
        let text = e.to_csv_string();
        let back = PerturbationEnsemble::from_csv_str(&text, "rt.csv")
            .unwrap_or_else(|err| panic!("{err}\n{text}"));
        assert_eq!(back.altitudes_m(), &alts[..], "altitudes");
        assert_eq!(
            back.profiles(),
            2,
            "profiles: expected 2, got {}",
            back.profiles()
        );
        for (p, values) in profiles.iter().enumerate() {
            for (i, &x) in values.iter().enumerate() {
                let got = back.log_ratio(p)[i];
                assert!(
                    (got - x).abs() <= 5.000_001e-7,
                    "profile {p} row {i}: expected {x} to 6 decimals, got {got}"
                );
            }
        }
        let again = back.to_csv_string();
        assert_eq!(again, text, "re-written text differs:\n{again}\nvs\n{text}");
        assert!(
            text.starts_with("# marsnet perturbation ensemble")
                && text
                    .contains("\naltitude_m,p000,p001\n-5000,0.016280,0.002346\n-4000,-0.333333,"),
            "unexpected layout:\n{text}"
        );
    }
}
