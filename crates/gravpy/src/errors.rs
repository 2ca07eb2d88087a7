//! Error conversion at the boundary: gravkernel errors become Python exceptions, and no Rust
//! panic crosses into Python.

use gravkernel::cancel::CancelToken;
use gravkernel::Error;
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::PyErr;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// Newtype so that `?` turns a [`gravkernel::Error`] into the right Python exception.
pub struct KernelError(pub Error);

impl From<Error> for KernelError {
    fn from(e: Error) -> Self {
        Self(e)
    }
}

/// The `gravpy.errors` class each [`Error`] variant is raised as, one to one (the table in
/// python/gravpy/errors.py); `None` for `Interrupted` (a `KeyboardInterrupt`).
pub fn python_class(e: &Error) -> Option<&'static str> {
    Some(match e {
        Error::OutOfRange { .. } => "OutOfRangeError",
        Error::Missing { .. } => "MissingValueError",
        Error::Invalid { .. } => "InvalidValueError",
        Error::Collision { .. } => "ClearanceError",
        Error::BodiesOverlap { .. } => "OverlapError",
        Error::SingularFieldPoint { .. } => "SingularPointError",
        Error::UnknownConfiguration { .. } => "ConfigurationError",
        Error::UnknownMode(_) => "ModeError",
        Error::SetupFile(_) => "SetupFileError",
        Error::TooLarge { .. } => "TooLargeError",
        Error::NonFinite(_) => "NumericalError",
        Error::Internal(_) => "InternalError",
        Error::Interrupted => return None,
        // A variant added to gravkernel before it has a class of its own.
        _ => "GravpyError",
    })
}

impl From<KernelError> for PyErr {
    fn from(e: KernelError) -> Self {
        let Some(name) = python_class(&e.0) else {
            return PyKeyboardInterrupt::new_err("interrupted");
        };
        errors_class(name, e.0.to_string())
    }
}

/// An exception of class `name` of `gravpy.errors` with `message`; a plain `ValueError` if that
/// module cannot be imported (the extension used without its Python package).
pub fn errors_class(name: &str, message: String) -> PyErr {
    use pyo3::types::PyAnyMethods;
    pyo3::Python::attach(|py| {
        match py
            .import("gravpy.errors")
            .and_then(|m| m.getattr(name))
            .and_then(|c| c.cast_into::<pyo3::types::PyType>().map_err(PyErr::from))
        {
            Ok(class) => PyErr::from_type(class, message),
            Err(_) => PyValueError::new_err(message),
        }
    })
}

/// A failure to read a Python value into a gravkernel type (wrong key or type), named by
/// `what` (e.g. `setup`).
pub fn conversion_error(what: &str, e: impl std::fmt::Display) -> PyErr {
    // A setup dict is a setup file's tables: its wrong keys are the file's.
    let class = if what == "setup" {
        "SetupFileError"
    } else {
        "InvalidValueError"
    };
    errors_class(class, format!("{what}: {e}"))
}

/// Runs `work`, turning a panic into a `RuntimeError` instead of letting it unwind into Python.
pub fn no_panic<T>(work: impl FnOnce() -> Result<T, PyErr>) -> Result<T, PyErr> {
    match catch_unwind(AssertUnwindSafe(work)) {
        Ok(result) => result,
        Err(payload) => Err(panic_error(payload)),
    }
}

/// How often a running call looks for Ctrl-C: the interrupt epoch (no GIL needed) and, on
/// the main thread, Python's pending signals.
const POLL: Duration = Duration::from_millis(10);
/// How often a running call takes the GIL to run Python's signal handlers and report progress.
const SIGNAL_POLL: Duration = Duration::from_millis(25);

/// Runs `work` off the calling thread with the GIL released, and meanwhile watches for Ctrl-C:
/// on a pending signal (checked every [`SIGNAL_POLL`], on whichever thread this call runs), or
/// when [`gravkernel::cancel::interrupt_all`] ran since the call started (the SIGINT handler
/// of `gravpy` bumps it, so that calls on other threads than the main one stop too), it sets
/// the cancel flag that `work` checks, waits for it to stop, and returns the
/// `KeyboardInterrupt`. So a long computation stops within milliseconds, and a short one
/// returns as soon as it is done (no polling delay).
pub fn interruptible<T: Send>(
    py: pyo3::Python<'_>,
    work: impl FnOnce(&AtomicBool) -> Result<T, Error> + Send,
) -> Result<T, PyErr> {
    interruptible_with_progress(py, None, |cancel, _| work(cancel))
}

/// As [`interruptible`], and while `work` runs, calls `progress(done, total)` from the calling
/// thread whenever `work` advances the counters it is given (`done`, `total`); an exception in
/// `progress` cancels `work` and is returned.
pub fn interruptible_with_progress<T: Send>(
    py: pyo3::Python<'_>,
    progress: Option<&pyo3::Bound<'_, pyo3::PyAny>>,
    work: impl FnOnce(&AtomicBool, &Progress) -> Result<T, Error> + Send,
) -> Result<T, PyErr> {
    let token = CancelToken::new();
    let counters = Progress::default();
    let progress = progress.map(|p| p.clone().unbind());
    let outcome = py.detach(|| {
        std::thread::scope(|scope| {
            let (done_tx, done_rx) = mpsc::channel();
            let (flag, counters_ref) = (token.flag(), &counters);
            let worker = scope.spawn(move || {
                let result = catch_unwind(AssertUnwindSafe(|| work(flag, counters_ref)));
                let _ = done_tx.send(());
                result
            });
            let mut stop: Option<PyErr> = None;
            let mut reported = 0;
            let mut last_signal_check = Instant::now();
            let mut finished = false;
            while !finished {
                finished = done_rx.recv_timeout(POLL).is_ok();
                if stop.is_some() {
                    continue;
                }
                if token.poll() {
                    stop = Some(PyKeyboardInterrupt::new_err("interrupted"));
                    continue;
                }
                let done = counters.done.load(Ordering::Relaxed);
                let report = progress.is_some() && done != reported;
                if report || last_signal_check.elapsed() >= SIGNAL_POLL || finished {
                    last_signal_check = Instant::now();
                    let total = counters.total.load(Ordering::Relaxed);
                    let checked = pyo3::Python::attach(|py| -> Result<(), PyErr> {
                        py.check_signals()?;
                        if let (true, Some(callback)) = (report, &progress) {
                            callback.call1(py, (done, total))?;
                        }
                        Ok(())
                    });
                    reported = done;
                    if let Err(e) = checked {
                        token.cancel();
                        stop = Some(e);
                    }
                }
            }
            (worker.join(), stop)
        })
    });
    match outcome {
        (_, Some(stop)) => Err(stop),
        (Ok(Ok(result)), None) => result.map_err(|e| KernelError(e).into()),
        (Ok(Err(payload)) | Err(payload), None) => Err(panic_error(payload)),
    }
}

/// Counters a computation advances for [`interruptible_with_progress`].
#[derive(Debug, Default)]
pub struct Progress {
    /// Units of work done.
    pub done: AtomicUsize,
    /// Units of work in all.
    pub total: AtomicUsize,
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
