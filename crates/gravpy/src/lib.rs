//! `gravpy._gravpy`: the pyo3 extension. Conversions and error mapping only: each function
//! reads its arguments, calls gravkernel, and hands the result back as Python objects.

mod compute;
mod convert;
mod dynamics;
mod embedding;
mod errors;
mod table2;
mod test_mass;

use convert::{resolution_from_py, setup_from_py, to_py};
use errors::{conversion_error, interruptible, KernelError};
use gravkernel::engine::rotor_gravitational_wave_power;
use gravkernel::{Resolution, Setup, SetupSpec};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use pythonize::depythonize;

/// The paper's setup (Table S1, Sec. 3) as a setup dict.
#[pyfunction]
fn paper_setup(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    to_py(py, &SetupSpec::from_setup(&Setup::paper()))
}

/// Parses a TOML setup file's text and validates it; returns the setup dict.
#[pyfunction]
fn parse_setup<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    let spec = SetupSpec::from_toml_str(text).map_err(KernelError)?;
    build_either(py, &spec)?;
    to_py(py, &spec)
}

/// Validates a setup dict; raises `ValueError` naming the field.
#[pyfunction]
fn validate_setup(setup: &Bound<'_, PyAny>) -> PyResult<()> {
    let spec: SetupSpec = depythonize(setup).map_err(|e| conversion_error("setup", e))?;
    build_either(setup.py(), &spec)
}

/// Validates `spec` as a beam's setup or, with `[detector] kind = "test-mass"`, a test
/// mass's, watching for Ctrl-C.
fn build_either(py: Python<'_>, spec: &SetupSpec) -> PyResult<()> {
    if spec.is_test_mass() {
        interruptible(py, |cancel| spec.build_test_mass_cancellable(cancel)).map(|_| ())
    } else {
        interruptible(py, |cancel| spec.build_cancellable(cancel)).map(|_| ())
    }
}

/// The setup dict written as TOML.
#[pyfunction]
fn setup_to_toml(setup: &Bound<'_, PyAny>) -> PyResult<String> {
    let spec: SetupSpec = depythonize(setup).map_err(|e| conversion_error("setup", e))?;
    build_either(setup.py(), &spec)?;
    Ok(spec.to_toml_string().map_err(KernelError)?)
}

/// Point masses of each rotor (bars first, then bodies) under `resolution`, a cylinder's
/// holes included: what the engine holds against its caps and budget.
#[pyfunction]
fn rotor_point_counts(
    setup: &Bound<'_, PyAny>,
    resolution: &Bound<'_, PyAny>,
) -> PyResult<Vec<usize>> {
    let (setup, resolution) = (setup_from_py(setup)?, resolution_from_py(resolution)?);
    Ok((0..setup.rotor_count())
        .map(|k| setup.point_count(k, &resolution.bar, &resolution.body))
        .collect())
}

/// Raises `ValueError` if any bar would hit the detector at `d0` (m).
#[pyfunction]
fn check_distance(setup: &Bound<'_, PyAny>, d0: f64) -> PyResult<()> {
    Ok(setup_from_py(setup)?
        .check_distance(d0)
        .map_err(KernelError)?)
}

/// Smallest d0 (m) at which each bar clears the detector.
#[pyfunction]
fn min_distances(setup: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    Ok(setup_from_py(setup)?.min_distances())
}

/// Gap (m) between each rotor's swept volume and the detector's box at each distance,
/// (rotor, distance): bars first, then bodies; negative where they overlap.
#[pyfunction]
fn clearances(setup: &Bound<'_, PyAny>, distances: Vec<f64>) -> PyResult<Vec<Vec<f64>>> {
    let s = setup_from_py(setup)?;
    Ok((0..s.rotor_count())
        .map(|r| distances.iter().map(|&d0| s.clearance(r, d0)).collect())
        .collect())
}

/// The paper's resolution (App. B: 396 points per bar, 64 angles, 576 3D detector nodes).
#[pyfunction]
fn paper_resolution(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    to_py(py, &Resolution::paper())
}

/// The default resolution, converged to better than 1e-4 in Gamma.
#[pyfunction]
fn default_resolution(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    to_py(py, &Resolution::converged())
}

/// Validates a resolution dict.
#[pyfunction]
fn validate_resolution(resolution: &Bound<'_, PyAny>) -> PyResult<()> {
    resolution_from_py(resolution).map(|_| ())
}

/// The configuration names for `bars` rotors, in the paper's order (at most `MAX_ROTORS`).
#[pyfunction]
fn configuration_names(bars: usize) -> PyResult<Vec<String>> {
    Ok(gravkernel::all_names(bars).map_err(KernelError)?)
}

/// Stops every computation running in this process (on any thread) with `KeyboardInterrupt`;
/// `gravpy`'s SIGINT handler calls it. Computations started afterwards run normally.
#[pyfunction]
fn interrupt_all() {
    gravkernel::cancel::interrupt_all();
}

/// The caps on user-controlled counts and the default cost budget, by name.
#[pyfunction]
fn limits(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    use gravkernel::limits::*;
    let out = PyDict::new(py);
    out.set_item("max_rotors", MAX_ROTORS)?;
    out.set_item("max_distances", MAX_DISTANCES)?;
    out.set_item("max_angles", MAX_ANGLES)?;
    out.set_item("max_harmonics", MAX_HARMONICS)?;
    out.set_item("max_grid_responses", MAX_GRID_RESPONSES)?;
    out.set_item("max_body_points", MAX_BODY_POINTS)?;
    out.set_item("max_detector_nodes", MAX_DETECTOR_NODES)?;
    out.set_item("max_mode_samples", MAX_MODE_SAMPLES)?;
    out.set_item("max_field_points", MAX_FIELD_POINTS)?;
    out.set_item("max_threads", MAX_THREADS)?;
    out.set_item("default_interaction_budget", DEFAULT_INTERACTION_BUDGET)?;
    Ok(out)
}

/// Derived detector properties of a setup: angular frequency (used and model), modal mass,
/// linear density, time constant.
#[pyfunction]
fn detector_properties<'py>(
    py: Python<'py>,
    setup: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = setup_from_py(setup)?.detector;
    let out = PyDict::new(py);
    out.set_item("angular_frequency", d.angular_frequency())?;
    out.set_item("model_angular_frequency", d.model_angular_frequency())?;
    out.set_item("modal_mass", d.modal_mass())?;
    out.set_item("linear_density", d.linear_density())?;
    out.set_item("time_constant", d.time_constant())?;
    Ok(out)
}

/// Gravitational-wave power (W) of rotor `bar` (bars first, then bodies) turning at `omega`
/// (rad/s), paper App. C.
#[pyfunction]
fn gravitational_wave_power(setup: &Bound<'_, PyAny>, bar: usize, omega: f64) -> PyResult<f64> {
    let setup = setup_from_py(setup)?;
    Ok(rotor_gravitational_wave_power(&setup, bar, omega).map_err(KernelError)?)
}

/// The power-law fit y = gamma x^-a (`method` "nonlinear" or "loglog"): (gamma, a, R^2).
#[pyfunction]
fn fit_power_law(x: Vec<f64>, y: Vec<f64>, method: &str) -> PyResult<(f64, f64, f64)> {
    let method = convert::fit_method(method)?;
    let fit = gravkernel::fit_power_law(&x, &y, method).map_err(KernelError)?;
    Ok((fit.gamma, fit.exponent, fit.r2))
}

/// The extension module.
#[pymodule]
fn _gravpy(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("G_CODATA_2018", gravkernel::G_CODATA_2018)?;
    m.add(
        "RELATIVE_WARNING",
        gravkernel::engine::precision_guard::RELATIVE_WARNING,
    )?;
    m.add(
        "NOISE_CONTENT",
        gravkernel::engine::precision_guard::NOISE_CONTENT,
    )?;
    m.add_function(wrap_pyfunction!(paper_setup, m)?)?;
    m.add_function(wrap_pyfunction!(parse_setup, m)?)?;
    m.add_function(wrap_pyfunction!(validate_setup, m)?)?;
    m.add_function(wrap_pyfunction!(setup_to_toml, m)?)?;
    m.add_function(wrap_pyfunction!(check_distance, m)?)?;
    m.add_function(wrap_pyfunction!(min_distances, m)?)?;
    m.add_function(wrap_pyfunction!(clearances, m)?)?;
    m.add_function(wrap_pyfunction!(rotor_point_counts, m)?)?;
    m.add_function(wrap_pyfunction!(paper_resolution, m)?)?;
    m.add_function(wrap_pyfunction!(default_resolution, m)?)?;
    m.add_function(wrap_pyfunction!(validate_resolution, m)?)?;
    m.add_function(wrap_pyfunction!(configuration_names, m)?)?;
    m.add_function(wrap_pyfunction!(interrupt_all, m)?)?;
    m.add_function(wrap_pyfunction!(limits, m)?)?;
    m.add_function(wrap_pyfunction!(detector_properties, m)?)?;
    m.add_function(wrap_pyfunction!(gravitational_wave_power, m)?)?;
    m.add_function(wrap_pyfunction!(fit_power_law, m)?)?;
    m.add_function(wrap_pyfunction!(compute::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(test_mass::test_mass_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(test_mass::test_mass_response, m)?)?;
    m.add_function(wrap_pyfunction!(test_mass::test_mass_properties, m)?)?;
    m.add_function(wrap_pyfunction!(test_mass::test_mass_resolution, m)?)?;
    m.add_function(wrap_pyfunction!(test_mass::test_mass_check_distance, m)?)?;
    m.add_function(wrap_pyfunction!(compute::unresolved, m)?)?;
    m.add_function(wrap_pyfunction!(table2::table2, m)?)?;
    m.add_function(wrap_pyfunction!(table2::precision_verdict, m)?)?;
    m.add_function(wrap_pyfunction!(compute::angular_samples, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::phase_transfer, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::simulate_jitter, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::modal_response, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::energy_flow, m)?)?;
    m.add_function(wrap_pyfunction!(compute::field, m)?)?;
    m.add_function(wrap_pyfunction!(embedding::modal_forces, m)?)?;
    m.add_function(wrap_pyfunction!(embedding::rotor_series, m)?)?;
    m.add_function(wrap_pyfunction!(embedding::series_interpolation_error, m)?)?;
    m.add_function(wrap_pyfunction!(embedding::body_field, m)?)?;
    Ok(())
}
