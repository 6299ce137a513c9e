//! `marsnet._native`: the compiled half of the `marsnet` Python package (the Python half,
//! `python/marsnet/`, turns its plain values into `Run` objects, dicts and NumPy arrays).
//!
//! Everything here is a thin layer over the crates the `marsnet` binary uses: a run goes
//! through the same catalogue ([`marsnet_catalog`]) and engine, so `marsnet.run("tcm mc")`
//! writes exactly the folder `marsnet tcm mc` writes; a building block calls the function the
//! analysis calls. Errors become `marsnet.ScenarioError` (the CLI's exit 2) or
//! `marsnet.AnalysisError` (exit 1) with the CLI's message and cause chain.

mod blocks;
mod errors;
mod runs;

use pyo3::prelude::*;

/// The native module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", marsnet_engine::VERSION)?;
    m.add("ScenarioError", m.py().get_type::<errors::ScenarioError>())?;
    m.add("AnalysisError", m.py().get_type::<errors::AnalysisError>())?;
    m.add_function(wrap_pyfunction!(runs::cli, m)?)?;
    m.add_function(wrap_pyfunction!(runs::run, m)?)?;
    m.add_function(wrap_pyfunction!(runs::commands, m)?)?;
    m.add_function(wrap_pyfunction!(blocks::scenarios, m)?)?;
    m.add_function(wrap_pyfunction!(blocks::scenario_text, m)?)?;
    m.add_function(wrap_pyfunction!(blocks::scenario_resolved, m)?)?;
    m.add_function(wrap_pyfunction!(blocks::density, m)?)?;
    m.add_function(wrap_pyfunction!(blocks::fly_probe, m)?)?;
    m.add_function(wrap_pyfunction!(blocks::link_budget, m)?)?;
    Ok(())
}
