//! Plain-CSV density tables.
//!
//! Format: lines starting with `#` (after leading whitespace) and blank lines are ignored; the
//! first other line is the header, exactly `altitude_m,density_kg_m3` or
//! `altitude_m,density_kg_m3,temperature_k` (whitespace around fields allowed); every following
//! line holds that many comma-separated numbers: altitude (m), density (kg/m³) and optionally
//! temperature (K). Errors name the source, the 1-based line number, the column and the token.
//! Read by [`DensityTable::from_text`](crate::DensityTable::from_text) with
//! [`TableFormat::Csv`](crate::TableFormat::Csv); the text is split by the shared reader
//! [`marsnet_scenario::table`].

use marsnet_scenario::table::TableLayout;

use crate::density_text::DensityTextFormat;

/// Description of the accepted headers, used in error messages.
pub const CSV_HEADER_EXPECTED: &str =
    "`altitude_m,density_kg_m3` or `altitude_m,density_kg_m3,temperature_k`";

/// Column names of the plain-CSV format, in order.
pub const CSV_COLUMNS: [&str; 3] = ["altitude_m", "density_kg_m3", "temperature_k"];

/// The plain-CSV format: exactly these columns, altitudes in m.
pub(crate) const FORMAT: DensityTextFormat = DensityTextFormat {
    layout: TableLayout::csv("CSV", CSV_HEADER_EXPECTED),
    columns: CSV_COLUMNS,
    exact_header: true,
    to_altitude_m: |h| h,
};
