//! Reading setups and resolutions from Python dicts (same schema as the TOML file).

use crate::errors::{conversion_error, errors_class, interruptible, KernelError};
use gravkernel::{Resolution, Setup, SetupSpec};
use pyo3::prelude::*;
use pythonize::{depythonize, pythonize};

/// A validated setup from its dict form. Validated off the calling thread, watching for
/// Ctrl-C: the checks of a body of many holes take a while.
pub fn setup_from_py(spec: &Bound<'_, PyAny>) -> PyResult<Setup> {
    let parsed: SetupSpec = depythonize(spec).map_err(|e| conversion_error("setup", e))?;
    interruptible(spec.py(), |cancel| parsed.build_cancellable(cancel))
}

/// A validated resolution from its dict form.
pub fn resolution_from_py(resolution: &Bound<'_, PyAny>) -> PyResult<Resolution> {
    let r: Resolution = depythonize(resolution).map_err(|e| conversion_error("resolution", e))?;
    r.validate().map_err(KernelError)?;
    Ok(r)
}

/// Any serialisable value as a Python object.
pub fn to_py<'py, T: serde::Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyAny>> {
    pythonize(py, value).map_err(|e| conversion_error("conversion", e))
}

/// Field points from an `(N, 3)` array, checked against the cap on field points.
pub fn field_points_from_py(points: &numpy::PyReadonlyArray2<'_, f64>) -> PyResult<Vec<[f64; 3]>> {
    use numpy::PyUntypedArrayMethods;
    let shape = points.shape();
    if shape.len() != 2 || shape[1] != 3 {
        return Err(errors_class(
            "InvalidValueError",
            format!("points must have shape (N, 3), got {shape:?}"),
        ));
    }
    gravkernel::engine::check_field_points(shape[0]).map_err(KernelError)?;
    let p = points.as_array();
    Ok((0..shape[0])
        .map(|i| [p[[i, 0]], p[[i, 1]], p[[i, 2]]])
        .collect())
}

/// The power-law fit named `name`: "nonlinear" or "loglog".
pub(crate) fn fit_method(name: &str) -> PyResult<gravkernel::FitMethod> {
    match name {
        "nonlinear" => Ok(gravkernel::FitMethod::Nonlinear),
        "loglog" => Ok(gravkernel::FitMethod::LogLog),
        other => Err(KernelError(gravkernel::Error::Invalid {
            field: format!("method = {other:?}"),
            reason: "use 'nonlinear' or 'loglog'".into(),
        })
        .into()),
    }
}
