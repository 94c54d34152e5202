//! Failures as Python exceptions: bad input as [`BicycleError`] with the command line's sentence, a
//! panic caught before it reaches the FFI boundary and raised as `RuntimeError`.

use std::any::Any;
use std::fmt::Display;
use std::panic::{catch_unwind, AssertUnwindSafe};

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    bicycle_kane,
    BicycleError,
    PyValueError,
    "Bad input or a state the model cannot be solved at, in the one sentence the command line prints."
);

/// The outcome of work done without the GIL: a value, or the sentence saying what was wrong.
pub(crate) type Outcome<T> = Result<T, String>;

/// The sentence of an error, as the command line prints it after `error: `.
pub(crate) fn sentence(e: impl Display) -> String {
    e.to_string()
}

/// A [`BicycleError`] saying `message`.
pub(crate) fn bad(message: impl Display) -> PyErr {
    BicycleError::new_err(message.to_string())
}

/// Runs `f` with the GIL released, so other Python threads run meanwhile; a panic in it becomes
/// `RuntimeError`.
pub(crate) fn detached<T: Send>(py: Python<'_>, f: impl FnOnce() -> Outcome<T> + Send) -> PyResult<T> {
    match py.detach(|| catch_unwind(AssertUnwindSafe(f))) {
        Ok(Ok(value)) => Ok(value),
        Ok(Err(message)) => Err(bad(message)),
        Err(payload) => Err(internal(payload)),
    }
}

/// Runs `f` holding the GIL (quick work that builds Python objects); a panic in it becomes
/// `RuntimeError`.
pub(crate) fn attached<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|payload| Err(internal(payload)))
}

/// The `RuntimeError` for a caught panic, with its message.
fn internal(payload: Box<dyn Any + Send>) -> PyErr {
    let message = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic without a message".to_string());
    PyRuntimeError::new_err(format!("internal error in bicycle_kane (a bug, please report it): {message}"))
}
