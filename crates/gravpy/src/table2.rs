//! `table2` and `precision_verdict`: the paper's Table 2 in one call, as plain Python values.
//!
//! The command line's `gravpy table2` runs on these without importing numpy: the sweep with its
//! error bar, the precision guard's decision and the power-law fits are gravkernel's, and the
//! result is lists and tuples of floats. The Python API's sweep asks the same guard
//! (`precision_verdict`) about its arrays.

use crate::compute::{mode_from_py, SweepRequest, SweepRun};
use crate::convert::{fit_method, resolution_from_py, setup_from_py};
use crate::errors::KernelError;
use gravkernel::engine::{precision_verdict as verdict_of, Flagged};
use gravkernel::fit_power_law;
use numpy::{PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A flagged value as Python sees it: (flat index, relative bar, round-off dominated).
type FlaggedTuple = (usize, f64, bool);

fn as_tuple(f: Option<Flagged>) -> Option<FlaggedTuple> {
    f.map(|f| (f.index, f.relative, f.roundoff_dominated))
}

/// The precision guard over a sweep's arrays (all of one shape): `(noise, warning)`, each
/// `None` or `(flat index, relative bar, round-off dominated)`
/// ([`gravkernel::precision_verdict`]).
#[pyfunction]
pub fn precision_verdict(
    gamma_abs: PyReadonlyArrayDyn<'_, f64>,
    error: PyReadonlyArrayDyn<'_, f64>,
    roundoff: PyReadonlyArrayDyn<'_, f64>,
    content: PyReadonlyArrayDyn<'_, f64>,
) -> PyResult<(Option<FlaggedTuple>, Option<FlaggedTuple>)> {
    let shape = gamma_abs.shape().to_vec();
    for (name, a) in [
        ("error", &error),
        ("roundoff", &roundoff),
        ("content", &content),
    ] {
        if a.shape() != shape.as_slice() {
            return Err(KernelError(gravkernel::Error::Invalid {
                field: name.into(),
                reason: format!("shape {:?} differs from gamma's {shape:?}", a.shape()),
            })
            .into());
        }
    }
    let (g, e, r, c) = (
        gamma_abs.as_array(),
        error.as_array(),
        roundoff.as_array(),
        content.as_array(),
    );
    let flat = |a: numpy::ndarray::ArrayViewD<'_, f64>| a.iter().copied().collect::<Vec<f64>>();
    let v = verdict_of(&flat(g), &flat(e), &flat(r), &flat(c));
    Ok((as_tuple(v.noise), as_tuple(v.warning)))
}

/// Table 2: the sweep of `configs` x `harmonics` over `d0` with its error bar, the guard's
/// decision and a power-law fit of |Gamma| over d0 per (configuration, harmonic).
///
/// Returns a dict of plain values: `rows`, a list of `(config, n, exponent, gamma, r2)` in
/// configuration-then-harmonic order, or `None` when some fit fails (the caller then takes
/// the general path, which words that error); `noise` and `warning`, each `None` or
/// `(flat index, relative bar, round-off dominated, error bar, |Gamma|)`; and `unresolved`,
/// `None` or `(count, first flat index, its clearance in m, the node spacing in m)`.
#[pyfunction]
#[pyo3(signature = (setup, d0, resolution, configs, harmonics, method, threads=None, progress=None, force=false))]
#[allow(clippy::too_many_arguments)] // mirrors gravpy.table2's keywords
pub fn table2<'py>(
    py: Python<'py>,
    setup: &Bound<'py, PyAny>,
    d0: Vec<f64>,
    resolution: &Bound<'py, PyAny>,
    configs: Vec<String>,
    harmonics: Vec<usize>,
    method: &str,
    threads: Option<usize>,
    progress: Option<Bound<'py, PyAny>>,
    force: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let method = fit_method(method)?;
    let setup = setup_from_py(setup)?;
    let mode = mode_from_py(&setup, None, None)?;
    let resolution = resolution_from_py(resolution)?;
    let run = SweepRun::compute(
        py,
        SweepRequest {
            setup,
            resolution,
            mode,
            distances: &d0,
            configs: &configs,
            harmonics: &harmonics,
            threads,
            force,
            quadrature: Some(true),
        },
        progress.as_ref(),
    )?;
    let Some(bar) = run.bar.as_ref() else {
        return Err(KernelError(gravkernel::Error::Internal(
            "the sweep returned no error bar".into(),
        ))
        .into());
    };
    let [_, nh, nd] = run.responses.shape;
    let gamma_abs: Vec<f64> = run
        .responses
        .responses
        .iter()
        .map(|r| r.gamma.norm())
        .collect();
    let verdict = verdict_of(&gamma_abs, &bar.error, &bar.roundoff, &bar.content);
    let detail = |f: Option<Flagged>| {
        f.map(|f| {
            (
                f.index,
                f.relative,
                f.roundoff_dominated,
                bar.error[f.index],
                gamma_abs[f.index],
            )
        })
    };
    // None when some fit fails: the caller then takes the general path, which words it.
    let rows: Option<Vec<_>> = configs
        .iter()
        .enumerate()
        .flat_map(|(c, name)| {
            harmonics
                .iter()
                .enumerate()
                .map(move |(j, &n)| (c, name, j, n))
        })
        .map(|(c, name, j, n)| {
            let start = (c * nh + j) * nd;
            fit_power_law(&run.grid.distances, &gamma_abs[start..start + nd], method)
                .ok()
                .map(|fit| (name.clone(), n, fit.exponent, fit.gamma, fit.r2))
        })
        .collect();
    let count = bar.unresolved.iter().filter(|u| **u).count();
    let unresolved = bar
        .unresolved
        .iter()
        .position(|u| *u)
        .map(|i| (count, i, bar.clearance[i], bar.spacing));
    let out = PyDict::new(py);
    out.set_item("rows", rows)?;
    out.set_item("noise", detail(verdict.noise))?;
    out.set_item("warning", detail(verdict.warning))?;
    out.set_item("unresolved", unresolved)?;
    Ok(out)
}
