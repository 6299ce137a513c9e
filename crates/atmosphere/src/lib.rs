//! Mars atmosphere density models for marsnet.
//!
//! Every model implements [`Atmosphere`]: density (kg/m³) at geometric altitude `h` (m) above
//! the reference sphere. Units are SI inside; names carry units at the boundaries.
//!
//! * [`DensityTable`] — tabulated profile, log-linear in density between nodes `h_i < h_{i+1}`:
//!   `ln ρ(h) = ln ρ_i + (h − h_i)/(h_{i+1} − h_i) · (ln ρ_{i+1} − ln ρ_i)`
//!   (piecewise exponential; exact for an isothermal layer). Out-of-range behaviour is set by a
//!   [`RangePolicy`]. Tables come from vectors ([`DensityTable::new`]), text in a
//!   [`TableFormat`] — plain CSV or Mars-GRAM `OUTPUT.txt` — ([`DensityTable::from_text`]),
//!   files ([`DensityTable::from_path`]) or the tables compiled in ([`DensityTable::embedded`],
//!   [`embedded_names`]).
//! * [`Exponential`] — `ρ = ρ0 exp(−(h − h0)/H)`, optionally zero above a top altitude.
//! * [`Vacuum`] — zero density everywhere.
//!
//! Monte Carlo density dispersions (`ρ'(h) = ρ_nom(h) · exp(x(h))`, `x = ln(ρ/ρ̄)`):
//!
//! * [`PerturbationEnsemble`] — a set of log-ratio profiles `x_p(h)` on one altitude grid, read
//!   from Mars-GRAM `Density.txt` ([`PerturbationEnsemble::from_marsgram_density_str`]), compact
//!   CSV ([`PerturbationEnsemble::from_csv_str`]) or the ensembles compiled in
//!   ([`PerturbationEnsemble::embedded`], [`ensemble_names`]); [`PerturbationEnsemble::apply`]
//!   disperses a nominal [`DensityTable`] by one profile.
//! * [`KlModel`] — truncated Karhunen–Loève model `x = m + c ⊙ Σ_k √λ_k ξ_k φ_k`, `ξ_k ~ N(0, 1)`,
//!   fitted to an ensemble ([`KlModel::fit`]) or loaded ([`KlModel::from_csv_str`],
//!   [`KlModel::embedded`]); [`KlModel::apply`] disperses a nominal table by a draw `ξ`.
//!
//! Queries with a non-finite altitude return [`AtmosphereError::NonFiniteAltitude`]; no query
//! panics or allocates on success.
//!
//! Modules: [`model`] (the [`Atmosphere`] trait), [`table`] (interpolation), `grid` (segment
//! lookup, private), `rows` (row locations in errors, private), `columns` (numbered column
//! names, private), `density_text` (the density-table text formats as data, private),
//! [`policy`], [`csv`], [`marsgram`], [`format`](mod@format) (files), [`embedded`],
//! [`exponential`], [`error`];
//! dispersions: [`ensemble`], [`ensemble_marsgram`], [`ensemble_csv`], [`kl`], [`kl_csv`],
//! [`dispersion_embedded`], [`dispersion`] (the Monte Carlo dispersion every analysis shares:
//! config, draw, loaded model, dispersed table), `interp` (profile interpolation, private). Every text format is
//! read by the shared located-error reader [`marsnet_scenario::table`]; its errors arrive as
//! [`AtmosphereError::Table`] with the reader's error as the cause.

mod columns;
pub mod csv;
mod density_text;
pub mod dispersion;
pub mod dispersion_embedded;
pub mod embedded;
pub mod ensemble;
pub mod ensemble_csv;
pub mod ensemble_marsgram;
pub mod error;
pub mod exponential;
pub mod format;
mod grid;
mod interp;
pub mod kl;
pub mod kl_csv;
pub mod marsgram;
pub mod model;
pub mod policy;
mod rows;
pub mod table;
pub mod vacuum;

#[cfg(test)]
mod test_support;

pub use dispersion::{AtmosphereDispersion, AtmosphereDraw, DispersionError, DispersionModel};
pub use dispersion_embedded::{
    MARSGRAM2010_MC200_KL, MARSGRAM2010_MC200_LAT00N, MARSGRAM2010_MC200_LAT20N, ensemble_names,
    kl_model_names,
};
pub use embedded::{MARSGRAM2010_NOMINAL, embedded_csv, embedded_names};
pub use ensemble::PerturbationEnsemble;
pub use error::AtmosphereError;
pub use exponential::Exponential;
pub use format::TableFormat;
pub use kl::{KlBasis, KlModel};
pub use model::Atmosphere;
pub use policy::{AbovePolicy, BelowPolicy, RangePolicy};
pub use table::DensityTable;
pub use vacuum::Vacuum;

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;

    #[test]
    fn trait_objects_and_smart_pointers_forward() {
        let models: Vec<Box<dyn Atmosphere>> = vec![
            Box::new(
                DensityTable::embedded(MARSGRAM2010_NOMINAL, RangePolicy::default())
                    .unwrap_or_else(|e| panic!("{e}")),
            ),
            Box::new(
                Exponential::new(1.466e-2, 0.0, 1.0e4, None).unwrap_or_else(|e| panic!("{e}")),
            ),
        ];
        for m in &models {
            let got = m.density_kg_m3(0.0).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(got, 1.466e-2, "{m:?}: expected 1.466e-2 at 0 m, got {got}");
            let shared: Arc<&dyn Atmosphere> = Arc::new(m.as_ref());
            let again = shared.density_kg_m3(0.0).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(again, got, "Arc forwarding: expected {got}, got {again}");
        }
    }
}
