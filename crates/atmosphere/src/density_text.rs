//! The density-table text formats as data, and the one reader for all of them.
//!
//! A [`DensityTextFormat`] names the layout (separator, header rule, messages), the altitude,
//! density and optional temperature columns, whether the header must be exactly those columns
//! (plain CSV) or may hold others in any order (Mars-GRAM `OUTPUT.txt`), and the altitude unit.
//! [`DensityTable::from_text_format`] splits the text with the shared located-error reader
//! ([`marsnet_scenario::table`]), reads the named columns (others are not parsed) and builds
//! the table, whose validation errors name the file lines.

use marsnet_scenario::table::{Columns, TableLayout, TextTable};

use crate::error::AtmosphereError;
use crate::policy::RangePolicy;
use crate::rows::Rows;
use crate::table::DensityTable;

/// One text format of density tables.
pub(crate) struct DensityTextFormat {
    /// Separator, header rule and how messages name the format.
    pub(crate) layout: TableLayout,
    /// Altitude, density (kg/m³) and optional temperature (K) column names.
    pub(crate) columns: [&'static str; 3],
    /// The header must be exactly the first two columns or all three (else: any header that
    /// has the first two, in any order, with other columns ignored).
    pub(crate) exact_header: bool,
    /// The altitude column's value in m.
    pub(crate) to_altitude_m: fn(f64) -> f64,
}

impl DensityTable {
    /// Parses `text` in `format`; `source` names it in errors.
    pub(crate) fn from_text_format(
        text: &str,
        source: &str,
        format: &DensityTextFormat,
        policy: RangePolicy,
    ) -> Result<Self, AtmosphereError> {
        let table = TextTable::parse(text, source, format.layout)?;
        if format.exact_header {
            table.expect_one_of(&[&format.columns[..2], &format.columns])?;
        }
        let [altitude, density, temperature] = format.columns;
        let mut names = vec![altitude, density];
        if table.column(temperature).is_some() {
            names.push(temperature);
        }
        let Columns { lines, values } = table.numbers(&names)?;
        let mut columns = values.into_iter();
        let altitudes = columns.next().unwrap_or_default();
        let densities = columns.next().unwrap_or_default();
        Self::build(
            &Rows::text(source, &lines),
            altitudes.into_iter().map(format.to_altitude_m).collect(),
            densities,
            columns.next(),
            policy,
        )
    }
}
