//! Reading density tables from files.
//!
//! [`TableFormat`] selects the reader: [`TableFormat::Csv`] (see [`crate::csv`]) or
//! [`TableFormat::MarsgramOutput`] (see [`crate::marsgram`]). Serialized names are `csv` and
//! `marsgram-output`. [`DensityTable::from_text`] reads text in a format (the origin is given),
//! [`DensityTable::from_path`] a file (the path is the origin in error messages).

use std::path::Path;

use marsnet_scenario::table::read_text;
use serde::{Deserialize, Serialize};

use crate::error::AtmosphereError;
use crate::policy::RangePolicy;
use crate::table::DensityTable;
use crate::{csv, marsgram};

/// On-disk format of a density table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TableFormat {
    /// Plain CSV: `altitude_m,density_kg_m3[,temperature_k]`.
    Csv,
    /// Mars-GRAM `OUTPUT.txt` (`HgtMOLA` km, `Denkgm3` kg/m³, optional `Temp` K).
    MarsgramOutput,
}

impl DensityTable {
    /// Reads and parses a table file (at most
    /// [`MAX_TABLE_FILE_BYTES`](marsnet_scenario::table::MAX_TABLE_FILE_BYTES)). I/O errors
    /// name the path and keep the cause as source.
    pub fn from_path(
        path: &Path,
        format: TableFormat,
        policy: RangePolicy,
    ) -> Result<Self, AtmosphereError> {
        let text = read_text(path)?;
        Self::from_text(&text, &path.display().to_string(), format, policy)
    }

    /// Parses table text in `format`; `origin` names it in errors.
    pub fn from_text(
        text: &str,
        origin: &str,
        format: TableFormat,
        policy: RangePolicy,
    ) -> Result<Self, AtmosphereError> {
        let format = match format {
            TableFormat::Csv => &csv::FORMAT,
            TableFormat::MarsgramOutput => &marsgram::FORMAT,
        };
        Self::from_text_format(text, origin, format, policy)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Atmosphere;

    #[test]
    fn both_formats_read_comments_blank_lines_and_optional_temperature() {
        let with_t = "# comment\n\naltitude_m, density_kg_m3 ,temperature_k\n0,1e-2,210\r\n  # mid\n1000.0, 5E-3, 200.5\n\n";
        let unused_garbage = "Denkgm3 HgtMOLA Time\n1.0E-2 0.0 ******\n5.0E-3 1.0 x\n";
        let cases: [(TableFormat, &str, Option<&[f64]>); 4] = [
            (TableFormat::Csv, with_t, Some(&[210.0, 200.5])),
            (
                TableFormat::Csv,
                "altitude_m,density_kg_m3\n0,1e-2\n1000,5e-3\n",
                None,
            ),
            (
                TableFormat::MarsgramOutput,
                "HgtMOLA Denkgm3 Temp\n0 1e-2 210\n1 5E-3 200.5\n",
                Some(&[210.0, 200.5]),
            ),
            (TableFormat::MarsgramOutput, unused_garbage, None),
        ];
        for (format, text, temperatures) in cases {
            let t = DensityTable::from_text(text, "t.txt", format, RangePolicy::default())
                .unwrap_or_else(|e| panic!("{format:?} {text:?}: {e}"));
            let what = format!("{format:?} {text:?}");
            assert_eq!(t.altitudes_m(), &[0.0, 1000.0], "{what}: altitudes");
            assert_eq!(t.densities_kg_m3(), &[1e-2, 5e-3], "{what}: densities");
            assert_eq!(t.temperatures_k(), temperatures, "{what}: temperatures");
            assert_eq!(
                t.temperature_k(500.0).is_some(),
                temperatures.is_some(),
                "{what}"
            );
            let got = t.density_kg_m3(1000.0).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(got, 5e-3, "{what}: node value");
            assert_eq!(t.origin(), "t.txt", "{what}: origin");
        }
    }

    #[test]
    fn serde_names_are_kebab_case() {
        use serde::de::{IntoDeserializer, value::Error};
        let de = |s: &'static str| {
            TableFormat::deserialize(IntoDeserializer::<Error>::into_deserializer(s))
        };
        assert_eq!(de("csv").ok(), Some(TableFormat::Csv), "`csv`");
        assert_eq!(
            de("marsgram-output").ok(),
            Some(TableFormat::MarsgramOutput),
            "`marsgram-output`"
        );
    }
}
