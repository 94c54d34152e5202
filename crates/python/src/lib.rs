//! `bicycle_kane`: the `bicycle` library for Python, numpy arrays in and out.
//!
//! This crate is the extension module `bicycle_kane._native`; the Python package in `python/`
//! re-exports it with its type stubs. Every function is a thin call into `bicycle`, as the command
//! line is: arguments are converted here ([`convert`]), work that can take long runs with the GIL
//! released, and every failure reaches Python as an exception ([`error`]): bad input or an unsolvable
//! state as `BicycleError` (a `ValueError`) carrying the command line's one sentence, a panic (a bug)
//! as `RuntimeError`, never a crash of the interpreter.

use pyo3::prelude::*;

mod convert;
mod error;
mod functions;
mod study;
mod system;

/// Bicycle-rider equations of motion in Moore's (2012) formulation, evaluated, linearised and
/// simulated in Rust (the `bicycle` library); numpy arrays in and out.
#[pymodule]
#[pyo3(name = "_native")]
fn native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("BicycleError", m.py().get_type::<error::BicycleError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(functions::models, m)?)?;
    m.add_function(wrap_pyfunction!(functions::model_info, m)?)?;
    m.add_function(wrap_pyfunction!(functions::parameter_sets, m)?)?;
    m.add_function(wrap_pyfunction!(functions::parameter_set, m)?)?;
    m.add_function(wrap_pyfunction!(functions::parameter_std, m)?)?;
    m.add_function(wrap_pyfunction!(functions::bicycles, m)?)?;
    m.add_function(wrap_pyfunction!(functions::riders, m)?)?;
    m.add_function(wrap_pyfunction!(functions::rider, m)?)?;
    m.add_function(wrap_pyfunction!(functions::internal_error_for_tests, m)?)?;
    m.add_function(wrap_pyfunction!(study::study_spec, m)?)?;
    m.add_function(wrap_pyfunction!(study::study_shape, m)?)?;
    m.add_function(wrap_pyfunction!(study::study_rows, m)?)?;
    m.add_class::<system::System>()?;
    Ok(())
}
