//! Error conversion at the boundary: gravkernel errors become Python exceptions, and no Rust
//! panic crosses into Python.

use gravkernel::Error;
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::PyErr;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::Duration;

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
        Err(payload) => Err(panic_error(payload)),
    }
}

/// Runs `work` off the calling thread with the GIL released, and meanwhile watches for Ctrl-C:
/// on a pending signal it sets the cancel flag that `work` checks, waits for it to stop, and
/// returns the `KeyboardInterrupt`. So a long computation stops within a fraction of a second,
/// and a short one returns as soon as it is done (no polling delay).
pub fn interruptible<T: Send>(
    py: pyo3::Python<'_>,
    work: impl FnOnce(&AtomicBool) -> Result<T, Error> + Send,
) -> Result<T, PyErr> {
    let outcome = py.detach(|| {
        let cancel = AtomicBool::new(false);
        std::thread::scope(|scope| {
            let (done_tx, done_rx) = mpsc::channel();
            let cancel_ref = &cancel;
            let worker = scope.spawn(move || {
                let result = catch_unwind(AssertUnwindSafe(|| work(cancel_ref)));
                let _ = done_tx.send(());
                result
            });
            let mut interrupt: Option<PyErr> = None;
            while done_rx.recv_timeout(Duration::from_millis(50)).is_err() {
                if interrupt.is_none() {
                    if let Err(e) = pyo3::Python::attach(|py| py.check_signals()) {
                        interrupt = Some(e);
                        cancel.store(true, Ordering::Relaxed);
                    }
                }
            }
            (worker.join(), interrupt)
        })
    });
    match outcome {
        (_, Some(interrupt)) => Err(interrupt),
        (Ok(Ok(result)), None) => result.map_err(|e| KernelError(e).into()),
        (Ok(Err(payload)) | Err(payload), None) => Err(panic_error(payload)),
    }
}

fn panic_error(payload: Box<dyn std::any::Any + Send>) -> PyErr {
    let message = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into());
    PyRuntimeError::new_err(format!(
        "internal error in gravkernel (please report): {message}"
    ))
}
