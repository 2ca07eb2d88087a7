//! Reading setups and resolutions from Python dicts (same schema as the TOML file).

use crate::errors::{conversion_error, KernelError};
use gravkernel::{Resolution, Setup, SetupSpec};
use pyo3::prelude::*;
use pythonize::{depythonize, pythonize};

/// A validated setup from its dict form.
pub fn setup_from_py(spec: &Bound<'_, PyAny>) -> PyResult<Setup> {
    let spec: SetupSpec = depythonize(spec).map_err(|e| conversion_error("setup", e))?;
    Ok(spec.build().map_err(KernelError)?)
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
