//! The computations exposed to Python. Each releases the GIL for the whole computation, runs on
//! a pool of the requested size, and stops within milliseconds of Ctrl-C (see
//! [`interruptible`]); the grid of responses, its checks and the cost budget (lifted by
//! `force`) are gravkernel's ([`SweepGrid`], [`Budget`]).

use crate::convert::{field_points_from_py, resolution_from_py, setup_from_py};
use crate::errors::{errors_class, interruptible, interruptible_with_progress, KernelError};
use gravkernel::limits::Budget;
use gravkernel::with_threads;
use gravkernel::{Complex64, Engine, Mode, Response, ResponseGrid, SampledMode, Sweep, SweepGrid};
use numpy::{PyArray1, PyArray2, PyArray3, PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Per-bar coefficients and the detector response for every configuration, harmonic and d0.
///
/// Returns a dict of arrays: `bar_coefficients` (distance, bar, n = 0..angles/2), and, with
/// shape (configuration, harmonic, distance): `coefficient`, `gamma`, `velocity` (complex),
/// `force_amplitude`, `force_phase`, `displacement_amplitude`, `power` (real); and
/// `static_force` (configuration, distance): the n = 0 modal force of the turning bars, N. With
/// `error_bar` `"full"` (or `"roundoff"`: without the embedded-rule quadrature indicator), also
/// the numerical error bar ([`gravkernel::ErrorBar`]) and its round-off part, each
/// (configuration, harmonic, distance): `gamma_error`, `gamma_roundoff`.
///
/// `mode` names the detector mode (`bending1` by default; `bending2`, `bending3`,
/// `translation`, `rotation`), or `mode_samples = (x, U)` gives a sampled shape. For any mode
/// but `bending1`, `gamma` uses that mode's modal mass and the resonance keys (`velocity`,
/// `displacement_amplitude`, `power`) are left out: they need that mode's own Q and frequency.
#[pyfunction]
#[pyo3(signature = (setup, d0, resolution, configs, harmonics, threads=None, progress=None, mode=None, mode_samples=None, force=false, error_bar=None))]
#[allow(clippy::too_many_arguments)]
pub fn sweep<'py>(
    py: Python<'py>,
    setup: &Bound<'py, PyAny>,
    d0: PyReadonlyArray1<'py, f64>,
    resolution: &Bound<'py, PyAny>,
    configs: Vec<String>,
    harmonics: Vec<usize>,
    threads: Option<usize>,
    progress: Option<Bound<'py, PyAny>>,
    mode: Option<&str>,
    mode_samples: Option<(PyReadonlyArray1<'py, f64>, PyReadonlyArray1<'py, f64>)>,
    force: bool,
    error_bar: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    let quadrature = match error_bar {
        None => None,
        Some("full") => Some(true),
        Some("roundoff") => Some(false),
        Some(other) => {
            return Err(KernelError(gravkernel::Error::Invalid {
                field: format!("error_bar = {other:?}"),
                reason: "use 'full', 'roundoff' or None".into(),
            })
            .into())
        }
    };
    let setup = setup_from_py(setup)?;
    let mode = mode_from_py(&setup, mode, mode_samples)?;
    let resolution = resolution_from_py(resolution)?;
    let run = SweepRun::compute(
        py,
        SweepRequest {
            setup,
            resolution,
            mode,
            distances: d0.as_slice()?,
            configs: &configs,
            harmonics: &harmonics,
            threads,
            force,
            quadrature,
        },
        progress.as_ref(),
    )?;
    let SweepRun {
        engine,
        sweep,
        responses,
        bar,
        ..
    } = run;
    let out = grid_dict(py, &engine, &sweep, &responses)?;
    if let Some(bar) = bar {
        let shape = responses.shape;
        let grid_array = |values: Vec<f64>| PyArray1::from_vec(py, values).reshape(shape);
        out.set_item("gamma_error", grid_array(bar.error)?)?;
        out.set_item("gamma_roundoff", grid_array(bar.roundoff)?)?;
    }
    Ok(out)
}

/// What a sweep is asked for, converted from Python.
pub(crate) struct SweepRequest<'a> {
    pub setup: gravkernel::Setup,
    pub resolution: gravkernel::Resolution,
    pub mode: Mode,
    pub distances: &'a [f64],
    pub configs: &'a [String],
    pub harmonics: &'a [usize],
    pub threads: Option<usize>,
    pub force: bool,
    /// `None`: no error bar; `Some(true)`: the full bar; `Some(false)`: round-off and aliasing.
    pub quadrature: Option<bool>,
}

/// A sweep's results: the coefficients, the responses on the grid and (when asked for) the
/// error bar.
pub(crate) struct SweepRun {
    pub engine: Engine,
    pub grid: SweepGrid,
    pub sweep: Sweep,
    pub responses: ResponseGrid,
    pub bar: Option<gravkernel::ErrorBar>,
}

impl SweepRun {
    /// Runs `request` with the GIL released, interruptible, reporting to `progress`.
    pub(crate) fn compute(
        py: Python<'_>,
        request: SweepRequest<'_>,
        progress: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let SweepRequest {
            setup,
            resolution,
            mode,
            distances,
            configs,
            harmonics,
            threads,
            force,
            quadrature,
        } = request;
        let grid = SweepGrid::new(&setup, &resolution, configs, harmonics, distances)
            .map_err(KernelError)?;
        let budget = Budget::forced(force);
        let engine = Engine::for_distances(setup, resolution, &mode, budget, grid.distances.len())
            .map_err(KernelError)?;
        let sweep = interruptible_with_progress(py, progress, |cancel, counters| {
            counters
                .total
                .store(grid.distances.len(), std::sync::atomic::Ordering::Relaxed);
            with_threads(threads, || {
                engine.sweep_cancellable(&grid.distances, cancel, |done, _| {
                    counters
                        .done
                        .store(done, std::sync::atomic::Ordering::Relaxed);
                    std::ops::ControlFlow::Continue(())
                })
            })
            .and_then(|r| r)
        })?;
        // The responses first: an overflowing response is the error to report, before the
        // round-off scale of the same overflowing terms.
        let responses = grid.responses(&sweep, &mode).map_err(KernelError)?;
        let bar = match quadrature {
            Some(quadrature) => Some(interruptible(py, |cancel| {
                with_threads(threads, || {
                    engine.error_bar(&grid, &sweep, &responses, &mode, quadrature, cancel)
                })
                .and_then(|r| r)
            })?),
            None => None,
        };
        Ok(Self {
            engine,
            grid,
            sweep,
            responses,
            bar,
        })
    }
}

/// The dict of arrays [`sweep`] returns.
fn grid_dict<'py>(
    py: Python<'py>,
    engine: &Engine,
    sweep: &Sweep,
    grid: &ResponseGrid,
) -> PyResult<Bound<'py, PyDict>> {
    let responses = &grid.responses;
    let complex = |f: fn(&Response) -> Complex64| -> PyResult<Bound<'py, PyArray3<Complex64>>> {
        PyArray1::from_vec(py, responses.iter().map(f).collect()).reshape(grid.shape)
    };
    let real = |f: fn(&Response) -> f64| -> PyResult<Bound<'py, PyArray3<f64>>> {
        PyArray1::from_vec(py, responses.iter().map(f).collect()).reshape(grid.shape)
    };
    let out = PyDict::new(py);
    let shape = [
        sweep.distances().len(),
        engine.setup().rotor_count(),
        engine.harmonics(),
    ];
    out.set_item(
        "bar_coefficients",
        PyArray1::from_vec(py, sweep.flat_coefficients()).reshape(shape)?,
    )?;
    out.set_item(
        "static_force",
        PyArray1::from_vec(py, grid.static_force.clone())
            .reshape([grid.shape[0], grid.shape[2]])?,
    )?;
    out.set_item("coefficient", complex(|r| r.coefficient)?)?;
    out.set_item("gamma", complex(|r| r.gamma)?)?;
    out.set_item("force_amplitude", real(|r| r.force_amplitude)?)?;
    out.set_item("force_phase", real(|r| r.force_phase)?)?;
    if grid.resonant {
        out.set_item("velocity", complex(|r| r.velocity)?)?;
        out.set_item(
            "displacement_amplitude",
            real(|r| r.displacement_amplitude)?,
        )?;
        out.set_item("power", real(|r| r.power)?)?;
    }
    Ok(out)
}

/// Modal force (N) of each bar over its own angle phi_j = 2 pi j / N at `d0`: shape (bar, N).
#[pyfunction]
#[allow(clippy::too_many_arguments)] // mirrors the Python keyword arguments one to one
#[pyo3(signature = (setup, d0, resolution, threads=None, mode=None, mode_samples=None, force=false))]
pub fn angular_samples<'py>(
    py: Python<'py>,
    setup: &Bound<'py, PyAny>,
    d0: f64,
    resolution: &Bound<'py, PyAny>,
    threads: Option<usize>,
    mode: Option<&str>,
    mode_samples: Option<(PyReadonlyArray1<'py, f64>, PyReadonlyArray1<'py, f64>)>,
    force: bool,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let setup = setup_from_py(setup)?;
    let resolution = resolution_from_py(resolution)?;
    let mode = mode_from_py(&setup, mode, mode_samples)?;
    let engine = Engine::for_distances(setup, resolution, &mode, Budget::forced(force), 1)
        .map_err(KernelError)?;
    let samples = interruptible(py, |cancel| {
        with_threads(threads, || engine.angular_samples_cancellable(d0, cancel)).and_then(|r| r)
    })?;
    PyArray2::from_vec2(py, &samples).map_err(|e| conversion_error_shape(&e))
}

/// Gravitational acceleration (m/s^2) at `points` (shape (N, 3), m) from every rotor at `d0`,
/// rotor k turned to `angles[k]` (rad, counter-clockwise from +x): shape (N, 3).
#[pyfunction]
#[pyo3(signature = (setup, d0, angles, points, resolution, threads=None))]
pub fn field<'py>(
    py: Python<'py>,
    setup: &Bound<'py, PyAny>,
    d0: f64,
    angles: Vec<f64>,
    points: numpy::PyReadonlyArray2<'py, f64>,
    resolution: &Bound<'py, PyAny>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let setup = setup_from_py(setup)?;
    let resolution = resolution_from_py(resolution)?;
    let pts = field_points_from_py(&points)?;
    let engine = Engine::new(setup, resolution).map_err(KernelError)?;
    let values = interruptible(py, |_| {
        with_threads(threads, || engine.field(d0, &angles, &pts)).and_then(|r| r)
    })?;
    let rows: Vec<Vec<f64>> = values.iter().map(|v| v.to_vec()).collect();
    PyArray2::from_vec2(py, &rows).map_err(|e| conversion_error_shape(&e))
}

/// The detector mode from its name (`bending1` when neither is given) or its samples.
pub(crate) fn mode_from_py(
    setup: &gravkernel::Setup,
    name: Option<&str>,
    samples: Option<(PyReadonlyArray1<'_, f64>, PyReadonlyArray1<'_, f64>)>,
) -> PyResult<Mode> {
    match (name, samples) {
        (Some(_), Some(_)) => Err(errors_class(
            "InvalidValueError",
            "give mode or mode_samples, not both".into(),
        )),
        (_, Some((x, u))) => {
            let (x, u) = (x.as_slice()?.to_vec(), u.as_slice()?.to_vec());
            let s = SampledMode::new(x, u, setup.detector.length).map_err(KernelError)?;
            Ok(Mode::Sampled(s))
        }
        (name, None) => {
            let mode = Mode::named(name.unwrap_or("bending1"), &setup.detector);
            Ok(mode.map_err(KernelError)?)
        }
    }
}

fn conversion_error_shape(e: &numpy::FromVecError) -> PyErr {
    pyo3::exceptions::PyRuntimeError::new_err(format!("internal shape error: {e}"))
}

/// What [`unresolved`] returns: the mask, the clearances and the spacing.
type Unresolved<'py> = (Bound<'py, PyArray3<bool>>, Bound<'py, PyArray3<f64>>, f64);

/// Where a turning point body passes the detector nearer than half its node spacing, so that
/// Gamma has no error bound ([`gravkernel::engine::error_bar::unresolved`]): a bool array
/// (configuration, harmonic, distance), the clearance of the closest turning point body there
/// (m, `inf` where none turns), and the detector's node spacing (m).
#[pyfunction]
pub fn unresolved<'py>(
    py: Python<'py>,
    setup: &Bound<'py, PyAny>,
    d0: Vec<f64>,
    resolution: &Bound<'py, PyAny>,
    configs: Vec<String>,
    harmonics: Vec<usize>,
) -> PyResult<Unresolved<'py>> {
    let setup = setup_from_py(setup)?;
    let resolution = resolution_from_py(resolution)?;
    // Not SweepGrid::new: that refuses a distance at which a body would hit the detector,
    // and the mask is asked about such distances too (a clearance below zero).
    let configurations = configs
        .iter()
        .map(|name| gravkernel::Configuration::parse(name, &setup))
        .collect::<Result<Vec<_>, _>>()
        .map_err(KernelError)?;
    let grid = SweepGrid {
        configurations,
        harmonics: harmonics.clone(),
        distances: d0.clone(),
    };
    let (mask, clearance, spacing) =
        gravkernel::engine::error_bar::unresolved(&setup, &resolution, &grid);
    let shape = [configs.len(), harmonics.len(), d0.len()];
    Ok((
        PyArray1::from_vec(py, mask).reshape(shape)?,
        PyArray1::from_vec(py, clearance).reshape(shape)?,
        spacing,
    ))
}
