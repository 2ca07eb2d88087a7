//! The rigid test mass exposed to Python: its sweep of force and torque with error bars, its
//! suspended response and its properties (gravkernel's [`TestMassEngine`]).

use crate::convert::resolution_from_py;
use crate::errors::{conversion_error, interruptible, interruptible_with_progress, KernelError};
use gravkernel::limits::Budget;
use gravkernel::setup::TestMassSetup;
use gravkernel::{
    with_threads, Complex64, Configuration, SetupSpec, Suspension, TestMassEngine, TestMassResponse,
};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use pythonize::depythonize;
use std::sync::atomic::Ordering;

/// A validated test-mass setup from its dict form (`[detector] kind = "test-mass"`).
pub fn test_mass_setup_from_py(spec: &Bound<'_, PyAny>) -> PyResult<TestMassSetup> {
    let parsed: SetupSpec = depythonize(spec).map_err(|e| conversion_error("setup", e))?;
    interruptible(spec.py(), |cancel| {
        parsed.build_test_mass_cancellable(cancel)
    })
}

/// The six coefficients c_n (force x, y, z in N, then torque about the centre of mass in N m)
/// for every configuration, harmonic and d0, with their error bars.
///
/// Returns a dict: `force`, `torque` complex (configuration, harmonic, distance, 3);
/// `force_error`, `torque_error` real, the same shape, when `error_estimate`;
/// `rotor_coefficients` complex (distance, rotor, 6, harmonic n = 0..angles/2).
#[pyfunction]
#[pyo3(signature = (setup, d0, resolution, configs, harmonics, threads=None, progress=None, force=false, error_estimate=true))]
#[allow(clippy::too_many_arguments)]
pub fn test_mass_sweep<'py>(
    py: Python<'py>,
    setup: &Bound<'py, PyAny>,
    d0: Vec<f64>,
    resolution: &Bound<'py, PyAny>,
    configs: Vec<String>,
    harmonics: Vec<usize>,
    threads: Option<usize>,
    progress: Option<Bound<'py, PyAny>>,
    force: bool,
    error_estimate: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let setup = test_mass_setup_from_py(setup)?;
    let resolution = resolution_from_py(resolution)?;
    let rotors = setup.rotor_count();
    let parsed: Vec<Configuration> = configs
        .iter()
        .map(|c| Configuration::parse_for_rotors(c, rotors))
        .collect::<gravkernel::Result<_>>()
        .map_err(KernelError)?;
    if parsed.is_empty() || harmonics.is_empty() || d0.is_empty() {
        return Err(KernelError(gravkernel::Error::Invalid {
            field: "configs, harmonics and d0".into(),
            reason: "each must name at least one value".into(),
        })
        .into());
    }
    let engine = TestMassEngine::with_budget(setup, resolution, Budget::forced(force))
        .map_err(KernelError)?;
    engine.check_cost(d0.len()).map_err(KernelError)?;
    let sweep = interruptible_with_progress(py, progress.as_ref(), |cancel, counters| {
        counters.total.store(d0.len(), Ordering::Relaxed);
        with_threads(threads, || {
            engine.sweep_cancellable(&d0, error_estimate, cancel, |done, _| {
                counters.done.store(done, Ordering::Relaxed);
                std::ops::ControlFlow::Continue(())
            })
        })
        .and_then(|r| r)
    })?;
    let shape = [parsed.len(), harmonics.len(), d0.len(), 3];
    let cells = shape.iter().product::<usize>();
    let (mut force_c, mut torque_c) = (Vec::with_capacity(cells), Vec::with_capacity(cells));
    let (mut force_e, mut torque_e) = (Vec::with_capacity(cells), Vec::with_capacity(cells));
    for config in &parsed {
        for &n in &harmonics {
            for i in 0..d0.len() {
                let c = sweep
                    .configuration_coefficients(config, i, n)
                    .map_err(KernelError)?;
                force_c.extend_from_slice(&c[..3]);
                torque_c.extend_from_slice(&c[3..]);
                if let Some(e) = sweep
                    .configuration_errors(config, i, n)
                    .map_err(KernelError)?
                {
                    force_e.extend_from_slice(&e[..3]);
                    torque_e.extend_from_slice(&e[3..]);
                }
            }
        }
    }
    let out = PyDict::new(py);
    out.set_item("force", PyArray1::from_vec(py, force_c).reshape(shape)?)?;
    out.set_item("torque", PyArray1::from_vec(py, torque_c).reshape(shape)?)?;
    if sweep.has_errors() {
        out.set_item(
            "force_error",
            PyArray1::from_vec(py, force_e).reshape(shape)?,
        )?;
        out.set_item(
            "torque_error",
            PyArray1::from_vec(py, torque_e).reshape(shape)?,
        )?;
    }
    let harmonics_stored = engine.resolution().angles / 2 + 1;
    let flat: Vec<Complex64> = sweep
        .coefficients()
        .iter()
        .flat_map(|per_rotor| {
            per_rotor
                .iter()
                .flat_map(|six| six.iter().flatten().copied())
        })
        .collect();
    out.set_item(
        "rotor_coefficients",
        PyArray1::from_vec(py, flat).reshape([d0.len(), rotors, 6, harmonics_stored])?,
    )?;
    Ok(out)
}

/// The motion of the test mass for coefficients `coefficients` (rows of six: force, then
/// torque) at harmonics `harmonics` (one per row) of a rotor at `rotor_frequency` (Hz), on
/// a pendulum of `pendulum_frequency` (Hz, 0: free) and `quality_factor`: a dict of
/// `displacement` (rows, 3), m, and `angle` (rows, 3), rad, complex coefficients.
#[pyfunction]
#[pyo3(signature = (setup, coefficients, harmonics, rotor_frequency, pendulum_frequency=0.0, quality_factor=f64::INFINITY))]
pub fn test_mass_response<'py>(
    py: Python<'py>,
    setup: &Bound<'py, PyAny>,
    coefficients: PyReadonlyArray2<'py, Complex64>,
    harmonics: Vec<usize>,
    rotor_frequency: f64,
    pendulum_frequency: f64,
    quality_factor: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let setup = test_mass_setup_from_py(setup)?;
    let c = coefficients.as_array();
    if c.ncols() != 6 || c.nrows() != harmonics.len() {
        return Err(KernelError(gravkernel::Error::Invalid {
            field: "coefficients".into(),
            reason: format!(
                "shape {:?}: one row of six (force, torque) per harmonic ({} harmonics)",
                c.shape(),
                harmonics.len()
            ),
        })
        .into());
    }
    let suspension = Suspension {
        resonance_frequency: pendulum_frequency,
        quality_factor,
    };
    let (mut displacement, mut angle) = (Vec::new(), Vec::new());
    for (row, &n) in c.rows().into_iter().zip(&harmonics) {
        let six: [Complex64; 6] = std::array::from_fn(|k| row[k]);
        let r = TestMassResponse::new(&setup.test_mass, &six, n, rotor_frequency, suspension)
            .map_err(KernelError)?;
        displacement.extend_from_slice(&r.displacement);
        angle.extend_from_slice(&r.angle);
    }
    let rows = harmonics.len();
    let out = PyDict::new(py);
    out.set_item(
        "displacement",
        PyArray1::from_vec(py, displacement).reshape([rows, 3])?,
    )?;
    out.set_item("angle", PyArray1::from_vec(py, angle).reshape([rows, 3])?)?;
    Ok(out)
}

/// The test mass's mass, volume, density, principal moments of inertia, half extents, and
/// each rotor's smallest clear d0 (m).
#[pyfunction]
pub fn test_mass_properties<'py>(
    py: Python<'py>,
    setup: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let setup = test_mass_setup_from_py(setup)?;
    let t = &setup.test_mass;
    let out = PyDict::new(py);
    out.set_item("mass", t.mass)?;
    out.set_item("volume", t.volume())?;
    out.set_item("density", t.density())?;
    out.set_item("moments_of_inertia", t.moments_of_inertia().to_vec())?;
    out.set_item("half_extents", t.half_extents().to_vec())?;
    out.set_item(
        "min_distances",
        (0..setup.rotor_count())
            .map(|k| setup.min_distance(k).max(0.0))
            .collect::<Vec<f64>>(),
    )?;
    Ok(out)
}

/// The default resolution of a test mass (10 Gauss points per axis, 32 angles).
#[pyfunction]
pub fn test_mass_resolution(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    crate::convert::to_py(py, &gravkernel::Resolution::test_mass())
}

/// Raises `ValueError` if a rotor would touch the test mass at `d0` (m).
#[pyfunction]
pub fn test_mass_check_distance(setup: &Bound<'_, PyAny>, d0: f64) -> PyResult<()> {
    Ok(test_mass_setup_from_py(setup)?
        .check_distance(d0)
        .map_err(KernelError)?)
}
