//! Error conversion at the boundary: gravkernel errors become Python exceptions, and no Rust
//! panic crosses into Python.

use gravkernel::Error;
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::PyErr;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Newtype so that `?` turns a [`gravkernel::Error`] into the right Python exception.
pub struct KernelError(pub Error);

impl From<Error> for KernelError {
    fn from(e: Error) -> Self {
        Self(e)
    }
}

impl From<KernelError> for PyErr {
    fn from(e: KernelError) -> Self {
        match e.0 {
            Error::Interrupted => PyKeyboardInterrupt::new_err("interrupted"),
            other => PyValueError::new_err(other.to_string()),
        }
    }
}

/// A failure to read a Python value into a gravkernel type (wrong key or type), named by
/// `what` (e.g. `setup`).
pub fn conversion_error(what: &str, e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(format!("{what}: {e}"))
}

/// Runs `work`, turning a panic into a `RuntimeError` instead of letting it unwind into Python.
pub fn no_panic<T>(work: impl FnOnce() -> Result<T, PyErr>) -> Result<T, PyErr> {
    match catch_unwind(AssertUnwindSafe(work)) {
        Ok(result) => result,
        Err(payload) => {
            let message = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            Err(PyRuntimeError::new_err(format!(
                "internal error in gravkernel (please report): {message}"
            )))
        }
    }
}
