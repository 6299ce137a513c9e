//! Density tables compiled into the binary.
//!
//! * `marsgram2010-nominal` — Mars-GRAM 2010 nominal profile (NASA MSFC) from Basilisk's
//!   `MarsGRAMNominal.txt`: 401 rows, 0–200 km in 500 m steps, with temperature; shipped as
//!   `configs/atmospheres/marsgram2010-nominal.csv` (provenance in
//!   `configs/atmospheres/README.md`). Parsed with the plain-CSV reader ([`crate::csv`]); its
//!   origin in error messages is `embedded:<name>`.

use crate::error::AtmosphereError;
use crate::format::TableFormat;
use crate::policy::RangePolicy;
use crate::table::DensityTable;

/// Name of the Mars-GRAM 2010 nominal table.
pub const MARSGRAM2010_NOMINAL: &str = "marsgram2010-nominal";

const MARSGRAM2010_NOMINAL_CSV: &str =
    include_str!("../../../configs/atmospheres/marsgram2010-nominal.csv");

const NAMES: &[&str] = &[MARSGRAM2010_NOMINAL];

/// Names accepted by [`DensityTable::embedded`].
pub fn embedded_names() -> &'static [&'static str] {
    NAMES
}

/// The CSV text of an embedded table (e.g. for hashing or export).
pub fn embedded_csv(name: &str) -> Result<&'static str, AtmosphereError> {
    match name {
        MARSGRAM2010_NOMINAL => Ok(MARSGRAM2010_NOMINAL_CSV),
        _ => Err(AtmosphereError::UnknownEmbedded {
            name: name.to_owned(),
            allowed: NAMES.join(", "),
        }),
    }
}

impl DensityTable {
    /// An embedded table by name (see [`embedded_names`]).
    pub fn embedded(name: &str, policy: RangePolicy) -> Result<Self, AtmosphereError> {
        let text = embedded_csv(name)?;
        Self::from_text(text, &format!("embedded:{name}"), TableFormat::Csv, policy)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Atmosphere;

    #[test]
    fn marsgram_nominal_has_the_expected_shape() {
        let t = DensityTable::embedded(MARSGRAM2010_NOMINAL, RangePolicy::default())
            .unwrap_or_else(|e| panic!("embedded table failed to parse: {e}"));
        assert_eq!(
            t.row_count(),
            401,
            "rows: expected 401, got {}",
            t.row_count()
        );
        assert_eq!(
            t.bottom_altitude_m(),
            0.0,
            "bottom: expected 0, got {}",
            t.bottom_altitude_m()
        );
        assert_eq!(
            t.top_altitude_m(),
            200_000.0,
            "top: expected 200000, got {}",
            t.top_altitude_m()
        );
        assert!(
            t.is_uniform_grid(),
            "expected the 500 m grid to be detected as uniform"
        );
        assert!(
            t.temperatures_k().is_some(),
            "expected a temperature column"
        );
        for (h, expected) in [(0.0, 1.466e-2), (200_000.0, 8.906e-13)] {
            let got = t.density_kg_m3(h).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(got, expected, "rho({h} m): expected {expected}, got {got}");
        }
        let got = t.density_kg_m3(200_000.5).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(got, 0.0, "above top: expected 0, got {got}");
        for (k, w) in t.densities_kg_m3().windows(2).enumerate() {
            assert!(
                w[1] < w[0],
                "density not strictly decreasing at row {}: {} then {}",
                k + 1,
                w[0],
                w[1]
            );
        }
    }

    #[test]
    fn unknown_name_lists_the_allowed_ones() {
        match DensityTable::embedded("marsgram2005", RangePolicy::default()) {
            Ok(t) => panic!("expected an error, got {t:?}"),
            Err(e) => {
                let msg = e.to_string();
                assert!(
                    msg.contains("`marsgram2005`") && msg.contains("marsgram2010-nominal"),
                    "expected the name and the allowed list, got: {msg}"
                );
            }
        }
        assert_eq!(
            embedded_names(),
            &["marsgram2010-nominal"],
            "embedded names: got {:?}",
            embedded_names()
        );
    }
}
