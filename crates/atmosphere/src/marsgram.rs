//! Mars-GRAM `OUTPUT.txt` density profiles.
//!
//! Format: whitespace-separated columns. Blank lines and lines starting with `#` are ignored; the
//! first other line is the header, whose column names locate the fields (order-independent):
//!
//! * `HgtMOLA` — height above the MOLA areoid, km; stored as `h = 1000 · HgtMOLA` m and used as
//!   altitude above the reference sphere;
//! * `Denkgm3` — density, kg/m³;
//! * `Temp` — temperature, K (optional).
//!
//! Every data line must have as many fields as the header. Other columns are ignored (not even
//! parsed). Read by [`DensityTable::from_text`](crate::DensityTable::from_text) with
//! [`TableFormat::MarsgramOutput`](crate::TableFormat::MarsgramOutput); the text is split by the
//! shared reader [`marsnet_scenario::table`].

use marsnet_scenario::table::TableLayout;

use crate::density_text::DensityTextFormat;

/// Mars-GRAM height column (km above the MOLA areoid).
pub const MARSGRAM_HEIGHT_COLUMN: &str = "HgtMOLA";
/// Mars-GRAM density column (kg/m³).
pub const MARSGRAM_DENSITY_COLUMN: &str = "Denkgm3";
/// Mars-GRAM temperature column (K), optional.
pub const MARSGRAM_TEMPERATURE_COLUMN: &str = "Temp";

/// The `OUTPUT.txt` format: columns found by name (others ignored), heights in km.
pub(crate) const FORMAT: DensityTextFormat = DensityTextFormat {
    layout: TableLayout::whitespace(
        "Mars-GRAM OUTPUT",
        "a Mars-GRAM OUTPUT header with `HgtMOLA` and `Denkgm3` columns",
    ),
    columns: [
        MARSGRAM_HEIGHT_COLUMN,
        MARSGRAM_DENSITY_COLUMN,
        MARSGRAM_TEMPERATURE_COLUMN,
    ],
    exact_header: false,
    to_altitude_m: |km| km * 1000.0,
};

#[cfg(test)]
mod tests {
    use super::FORMAT;
    use crate::model::Atmosphere;
    use crate::policy::RangePolicy;
    use crate::table::DensityTable;

    const FIXTURE: &str = "\
     Time  HgtMOLA LatPC   LonE    Denkgm3   Temp  EWind  NWind  sigD  Ls   Dust  LTST CO2%m  N2%m  Ar%m  O2%m  CO%m   O%m  He%m  H2%m   H%m H2O%m  DensP
        0.   0.00  18.44   77.45 1.466E-02  214.1    5.4    9.2   2.0   5.5 0.31  7.25 96.59  1.74  1.49  0.09  0.06  0.00  0.00  0.00  0.00  0.02  1.045
        0.   0.50  18.44   77.45 1.394E-02  214.9    6.3    9.0   2.0   5.5 0.31  7.25 96.59  1.74  1.49  0.09  0.06  0.00  0.00  0.00  0.00  0.02  1.044
        0.   1.00  18.44   77.45 1.327E-02  215.7    7.0    8.9   2.0   5.5 0.31  7.25 96.58  1.74  1.49  0.09  0.06  0.00  0.00  0.00  0.00  0.02  1.033
";

    #[test]
    fn reads_the_real_output_fixture() {
        let policy = RangePolicy::default();
        let t = DensityTable::from_text_format(FIXTURE, "OUTPUT.txt", &FORMAT, policy)
            .unwrap_or_else(|e| panic!("{e}"));
        let expected_alts = [0.0, 500.0, 1000.0];
        assert_eq!(
            t.altitudes_m(),
            &expected_alts,
            "altitudes: expected {expected_alts:?}, got {:?}",
            t.altitudes_m()
        );
        let expected_rho = [1.466e-2, 1.394e-2, 1.327e-2];
        assert_eq!(
            t.densities_kg_m3(),
            &expected_rho,
            "densities: expected {expected_rho:?}, got {:?}",
            t.densities_kg_m3()
        );
        let expected_t = [214.1, 214.9, 215.7];
        assert_eq!(
            t.temperatures_k(),
            Some(&expected_t[..]),
            "temperatures: expected {expected_t:?}, got {:?}",
            t.temperatures_k()
        );
        assert!(t.is_uniform_grid(), "expected a uniform 500 m grid");
        let got = t.density_kg_m3(250.0).unwrap_or_else(|e| panic!("{e}"));
        let expected = (1.466e-2_f64 * 1.394e-2).sqrt();
        assert!(
            ((got - expected) / expected).abs() < 1e-14,
            "midpoint: expected {expected}, got {got}"
        );
    }
}
