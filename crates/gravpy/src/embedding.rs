//! The calls for simulators and scripts: the modal force at any rotor angles, each rotor's
//! Fourier series, and the field of a bare body. Each reads its arguments, calls one gravkernel
//! function with the GIL released (Ctrl-C stops it, see [`interruptible`]), and returns arrays.

use crate::convert::{field_points_from_py, resolution_from_py, setup_from_py};
use crate::errors::{conversion_error, interruptible, KernelError};
use gravkernel::limits::Budget;
use gravkernel::setup::{BarSpec, BodySpec, YukawaSpec};
use gravkernel::with_threads;
use gravkernel::{Bar, Body, Complex64, Engine, FieldLimits, FieldSource, InterpolationError};
use numpy::{
    PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use pythonize::depythonize;

/// Modal force (N) of each rotor at `d0` for each row of `angles` (shape (M, rotors), rad,
/// absolute: counter-clockwise from +x, pi/2 pointing at the detector, phase offsets added
/// inside): shape (M, rotors). Evaluated directly, no series truncation.
#[pyfunction]
#[pyo3(signature = (setup, d0, angles, resolution, threads=None, force=false))]
pub fn modal_forces<'py>(
    py: Python<'py>,
    setup: &Bound<'py, PyAny>,
    d0: f64,
    angles: PyReadonlyArray2<'py, f64>,
    resolution: &Bound<'py, PyAny>,
    threads: Option<usize>,
    force: bool,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let setup = setup_from_py(setup)?;
    let resolution = resolution_from_py(resolution)?;
    let shape = [angles.shape()[0], angles.shape()[1]];
    let flat = angles.as_array().iter().copied().collect::<Vec<f64>>();
    let engine = Engine::new(setup, resolution)
        .map_err(KernelError)?
        .with_budget(Budget::forced(force));
    let forces = interruptible(py, |cancel| {
        with_threads(threads, || engine.modal_forces_rows(d0, &flat, cancel)).and_then(|r| r)
    })?;
    PyArray1::from_vec(py, forces).reshape(shape)
}

/// Each rotor's Fourier series at `d0`: a list of dicts with `coefficients` (complex, N/2 + 1
/// harmonics over the absolute angle, N), `samples` (N), `phase_offset` (rad) and
/// `stopped_by` (`None`, or why the sample count stopped short of `tolerance`). Without
/// `tolerance`, N is `resolution.angles`; with it, N doubles from there until every rotor's
/// interpolation bound meets it (`Engine::rotor_series_within`).
#[pyfunction]
#[pyo3(signature = (setup, d0, resolution, threads=None, force=false, tolerance=None))]
pub fn rotor_series<'py>(
    py: Python<'py>,
    setup: &Bound<'py, PyAny>,
    d0: f64,
    resolution: &Bound<'py, PyAny>,
    threads: Option<usize>,
    force: bool,
    tolerance: Option<f64>,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let setup = setup_from_py(setup)?;
    let resolution = resolution_from_py(resolution)?;
    let engine = Engine::for_distances(
        setup.clone(),
        resolution,
        &gravkernel::Mode::Bending(setup.detector.mode().map_err(KernelError)?),
        Budget::forced(force),
        1,
    )
    .map_err(KernelError)?;
    let (series, stopped_by) = interruptible(py, |cancel| {
        with_threads(threads, || match tolerance {
            None => engine
                .rotor_series_cancellable(d0, cancel)
                .map(|s| (s, None)),
            Some(t) => engine
                .rotor_series_within_cancellable(d0, t, cancel)
                .map(|b| (b.series, b.stopped_by)),
        })
        .and_then(|r| r)
    })?;
    series
        .iter()
        .map(|s| {
            let out = PyDict::new(py);
            let c: Vec<Complex64> = s.coefficients().to_vec();
            out.set_item("coefficients", PyArray1::from_vec(py, c))?;
            out.set_item("samples", s.samples())?;
            out.set_item("phase_offset", s.phase_offset())?;
            out.set_item("stopped_by", stopped_by.clone())?;
            Ok(out)
        })
        .collect()
}

/// The interpolation bound of the series of `coefficients` (c_0 ..= c_{N/2}) from `samples`
/// = N samples: (values, slopes), each a fraction of its peak (`InterpolationError::of`).
#[pyfunction]
pub fn series_interpolation_error(
    coefficients: PyReadonlyArray1<'_, Complex64>,
    samples: usize,
) -> (f64, f64) {
    let c = coefficients.as_array().iter().copied().collect::<Vec<_>>();
    let bound = InterpolationError::of(&c, samples);
    (bound.value, bound.derivative)
}

/// Gravitational acceleration (m/s^2) of a bare `body` at `points` (shape (N, 3), m), turned by
/// `angle` (rad, counter-clockwise about z) about its rotation axis placed at `centre` (m):
/// shape (N, 3). `body` is a `[[bars]]` table, or a `[[bodies]]` table (it has `kind`); a bar
/// is summed by `resolution.bar_model`, a body as the point masses of `resolution.body`.
/// `yukawa`, a `[yukawa]` table, adds its term to Newton's law.
#[pyfunction]
#[pyo3(signature = (body, points, angle, centre, resolution, gravitational_constant, threads=None, force=false, yukawa=None))]
#[allow(clippy::too_many_arguments)] // the Python signature, keyword arguments included
pub fn body_field<'py>(
    py: Python<'py>,
    body: &Bound<'py, PyAny>,
    points: PyReadonlyArray2<'py, f64>,
    angle: f64,
    centre: [f64; 3],
    resolution: &Bound<'py, PyAny>,
    gravitational_constant: f64,
    threads: Option<usize>,
    force: bool,
    yukawa: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let resolution = resolution_from_py(resolution)?;
    let yukawa = yukawa
        .map(|table| {
            depythonize::<YukawaSpec>(table)
                .map(|spec| spec.build())
                .map_err(|e| conversion_error("yukawa", e))
        })
        .transpose()?;
    let pts = field_points_from_py(&points)?;
    let source = SourceBody::from_py(body)?;
    let values = interruptible(py, |cancel| {
        with_threads(threads, || {
            gravkernel::body_field_yukawa(
                source.as_source(),
                &resolution,
                gravitational_constant,
                yukawa,
                angle,
                centre,
                &pts,
                FieldLimits {
                    budget: Budget::forced(force),
                    cancel: Some(cancel),
                },
            )
        })
        .and_then(|r| r)
    })?;
    let rows: Vec<Vec<f64>> = values.iter().map(|v| v.to_vec()).collect();
    PyArray2::from_vec2(py, &rows).map_err(|e| {
        pyo3::exceptions::PyRuntimeError::new_err(format!("internal shape error: {e}"))
    })
}

/// The owned body a [`FieldSource`] borrows.
enum SourceBody {
    Bar(Bar),
    Body(Body),
}

impl SourceBody {
    fn from_py(table: &Bound<'_, PyAny>) -> PyResult<Self> {
        if table.get_item("kind").is_ok() {
            let spec: BodySpec = depythonize(table).map_err(|e| conversion_error("body", e))?;
            Ok(Self::Body(spec.build(0).map_err(KernelError)?))
        } else {
            let spec: BarSpec = depythonize(table).map_err(|e| conversion_error("body", e))?;
            Ok(Self::Bar(spec.build()))
        }
    }

    fn as_source(&self) -> FieldSource<'_> {
        match self {
            Self::Bar(b) => FieldSource::Bar(b),
            Self::Body(b) => FieldSource::Body(b),
        }
    }
}
