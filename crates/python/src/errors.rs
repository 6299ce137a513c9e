//! The Python exceptions and the mapping of marsnet's errors onto them.

use pyo3::exceptions::{PyException, PyKeyboardInterrupt};
use pyo3::prelude::*;

pyo3::create_exception!(
    marsnet,
    ScenarioError,
    PyException,
    "A bad scenario, override, flag or output folder (the CLI's exit code 2)."
);
pyo3::create_exception!(
    marsnet,
    AnalysisError,
    PyException,
    "An analysis that could not complete (the CLI's exit code 1)."
);

/// A scenario error with `e`'s message and cause chain.
pub fn scenario(e: &(dyn std::error::Error + 'static)) -> PyErr {
    ScenarioError::new_err(marsnet_engine::error_chain(e))
}

/// An analysis error with `e`'s message and cause chain.
pub fn analysis(e: &(dyn std::error::Error + 'static)) -> PyErr {
    AnalysisError::new_err(marsnet_engine::error_chain(e))
}

/// An engine error as the CLI classifies it (an interrupted run is a `KeyboardInterrupt`).
pub fn engine(e: &marsnet_engine::EngineError) -> PyErr {
    if e.is_interrupted() {
        PyKeyboardInterrupt::new_err(marsnet_engine::error_chain(e))
    } else if e.is_input() {
        scenario(e)
    } else {
        analysis(e)
    }
}

/// `what` failed because of `e` (a `ScenarioError` when `input`, else an `AnalysisError`),
/// worded as the CLI words a study's error: `what`, then `e`'s chain as causes.
pub fn while_doing(what: &str, e: &(dyn std::error::Error + 'static), input: bool) -> PyErr {
    let text = format!("{what}\n  caused by: {}", marsnet_engine::error_chain(e));
    if input {
        ScenarioError::new_err(text)
    } else {
        AnalysisError::new_err(text)
    }
}
