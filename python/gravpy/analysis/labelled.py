"""The analysis results as labelled data: the ``xarray.Dataset`` and ``pandas.DataFrame`` of
the uncertainty studies (QMC and linear), the G estimate and Table 2. Each result's
``to_xarray()`` and ``to_dataframe()`` document what they hold; the helpers (optional imports,
provenance attributes, NetCDF form) are :mod:`gravpy._engine.labelled`'s."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Mapping, Sequence

import numpy as np

from .._engine.labelled import dataframe, dataset, grid_coords, provenance_attrs, split_complex, variable

if TYPE_CHECKING:
    import pandas
    import xarray

# The results are typed Any here: importing their modules, even for type checking only, would
# close an import cycle (they import this module when converted).

__all__ = [
    "dataframe",
    "split_complex",
    "input_unit",
    "uncertainty_dataset",
    "uncertainty_attrs",
    "linear_uncertainty_dataset",
    "linear_uncertainty_attrs",
    "estimate_dataset",
    "estimate_dataframe",
    "table2_dataset",
    "table2_dataframe",
]

GRID = ("config", "harmonic", "d0")


def input_unit(name: str) -> str:
    """The unit of an uncertain input's field (UDUNITS): ``degree`` for an angle
    (``*_deg``), ``kg`` for a mass, ``m`` for every other (length) field."""
    if name.endswith("_deg"):
        return "degree"
    if name.endswith(".mass"):
        return "kg"
    return "m"


def _input_coords(inputs: Sequence[Any]) -> dict[str, Any]:
    names = [i.name for i in inputs]
    return {
        "input": variable(("input",), np.asarray(names, dtype=object), "1",
                          "uncertain model input (the setup field perturbed)"),
        "input_group": variable(("input",), np.asarray([i.group for i in inputs], dtype=object), "1",
                                "the Table 1 row the input belongs to"),
        "input_units": variable(("input",), np.asarray([input_unit(n) for n in names], dtype=object),
                                "1", "unit of the input (and of its standard uncertainty)"),
        "input_standard_uncertainty": variable(
            ("input",), [i.standard_uncertainty for i in inputs], None,
            "standard uncertainty of the input, in the unit of input_units (which differs "
            "from input to input, so there is no units attribute)"),
    }


def uncertainty_attrs(r: Any) -> dict[str, Any]:
    """The provenance of a QMC result: setup, resolution, samples and seed."""
    return provenance_attrs(r.setup, r.resolution, method="sobol_qmc", samples=r.samples, seed=r.seed)


def uncertainty_dataset(r: Any) -> "xarray.Dataset":
    """The Dataset of :meth:`gravpy.UncertaintyResult.to_xarray` (documented there)."""
    coords = {
        **grid_coords(r.configs, r.harmonics, r.d0),
        **_input_coords(r.inputs),
        "sample": variable(("sample",), np.arange(r.samples, dtype=np.int32), "1", "Sobol point index"),
    }
    shares = ("input",) + GRID
    data = {
        "deviates": variable(("sample", "input"), r.deviates, "1",
                             "standard normal deviate of each input (perturbation = deviate x SU)"),
        "gamma_samples": variable(("sample",) + GRID, r.gamma_samples, "kg m-2", "Gamma of each sample"),
        "nominal": variable(GRID, r.nominal, "kg m-2", "Gamma of the unperturbed setup"),
        "mean": variable(GRID, r.mean, "kg m-2", "mean Gamma over the samples"),
        "gamma_abs": variable(GRID, r.gamma_abs, "kg m-2", "mean |Gamma| over the samples"),
        "gamma_rel_su": variable(GRID, r.gamma_rel_su, "1",
                                 "standard uncertainty of |Gamma| relative to gamma_abs"),
        "phase_su_deg": variable(GRID, r.phase_su_deg, "degree", "standard uncertainty of arg Gamma"),
        "abs_shares": variable(shares, r.abs_shares, "1", "first-order variance share of |Gamma|"),
        "phase_shares": variable(shares, r.phase_shares, "1", "first-order variance share of arg Gamma"),
        "abs_linear_r2": variable(GRID, r.abs_linear_r2, "1",
                                  "variance of |Gamma| the linear model explains"),
        "phase_linear_r2": variable(GRID, r.phase_linear_r2, "1",
                                    "variance of arg Gamma the linear model explains"),
    }
    return dataset(data, coords, uncertainty_attrs(r))


def linear_uncertainty_attrs(r: Any) -> dict[str, Any]:
    """The provenance of a linear (GUM) result: setup, resolution, step and evaluations."""
    return provenance_attrs(r.setup, r.resolution, method="linear_gum", step=r.step,
                            evaluations=r.evaluations)


def linear_uncertainty_dataset(r: Any) -> "xarray.Dataset":
    """The Dataset of :meth:`gravpy.LinearUncertaintyResult.to_xarray` (documented there)."""
    coords = {**grid_coords(r.configs, r.harmonics, r.d0), **_input_coords(r.inputs)}
    per_input = ("input",) + GRID
    data = {
        "nominal": variable(GRID, r.nominal, "kg m-2", "Gamma of the unperturbed setup"),
        "abs_sensitivity": variable(per_input, r.abs_sensitivity, "kg m-2 per input unit",
                                    "sensitivity coefficient d|Gamma|/dx_i (x_i in input_units)"),
        "phase_sensitivity": variable(per_input, r.phase_sensitivity, "rad per input unit",
                                      "sensitivity coefficient d arg Gamma/dx_i (x_i in input_units)"),
        "abs_contribution": variable(per_input, r.abs_contribution, "1",
                                     "contribution |c_i| u_i to the SU of |Gamma|, relative to |Gamma|"),
        "phase_contribution": variable(per_input, r.phase_contribution, "degree",
                                       "contribution |c_i| u_i to the SU of arg Gamma"),
        "gamma_rel_su": variable(GRID, r.gamma_rel_su, "1",
                                 "combined standard uncertainty of |Gamma|, relative to it"),
        "phase_su_deg": variable(GRID, r.phase_su_deg, "degree",
                                 "combined standard uncertainty of arg Gamma"),
    }
    return dataset(data, coords, linear_uncertainty_attrs(r))


def _estimate_summary(e: Any) -> dict[str, Any]:
    """The combined values of a G estimate (``to_dict`` without the measurements)."""
    return {k: v for k, v in e.to_dict().items() if k != "measurements"}


#: The combined values of a G estimate: (key of ``GEstimate.to_dict``, units, long name).
_SUMMARY = (
    ("g", "m3 kg-1 s-2", "inverse-variance weighted G"),
    ("g_su_statistical", "m3 kg-1 s-2", "statistical standard uncertainty of G"),
    ("g_su_systematic", "m3 kg-1 s-2", "systematic standard uncertainty of G (fully correlated)"),
    ("g_su", "m3 kg-1 s-2", "combined standard uncertainty of G"),
    ("k", "1", "coverage factor of the band"),
    ("band_low", "m3 kg-1 s-2", "lower end of the k-sigma band"),
    ("band_high", "m3 kg-1 s-2", "upper end of the k-sigma band"),
    ("chi2_reduced", "1", "reduced chi^2 of the single values about the mean"),
    ("relative_spread_percent", "percent", "standard deviation of the single values / mean"),
    ("deviation_from_codata_percent", "percent", "G / reference - 1"),
)

#: Per measurement: (key of ``GValue.to_dict``, variable name, units, long name).
_PER_MEASUREMENT = (
    ("g", "g_single", "m3 kg-1 s-2", "G from this measurement, |v_b0 omega0 / (Q Gamma)|"),
    ("phase_difference_deg", "phase_difference_deg", "degree", "measured minus model phase"),
    ("gamma_abs", "gamma_abs", "kg m-2", "model |Gamma| at the measurement's d0"),
    ("gamma_phase_deg", "gamma_phase_deg", "degree", "model arg Gamma at the measurement's d0"),
    ("exponent", "exponent", "1", "local power-law exponent a of |Gamma|"),
    ("statistical_rel_su", "statistical_rel_su", "1", "relative statistical SU of g_single"),
    ("systematic_rel_su", "systematic_rel_su", "1", "relative systematic SU of g_single"),
    ("combined_rel_su", "combined_rel_su", "1", "relative combined SU of g_single"),
)


def _estimate_attrs(e: Any) -> dict[str, Any]:
    return provenance_attrs(e.setup, e.resolution, reference_g=e.reference)


def estimate_dataset(e: Any) -> "xarray.Dataset":
    """The Dataset of :meth:`gravpy.GEstimate.to_xarray` (documented there)."""
    records = [v.to_dict() for v in e.values]
    ms = [v.measurement for v in e.values]
    index = ("measurement",)
    coords = {
        "measurement": variable(index, np.arange(len(ms), dtype=np.int32), "1", "measurement index"),
        "label": variable(index, np.asarray([m.label for m in ms], dtype=object), "1", "measurement label"),
        "config": variable(index, np.asarray([m.config for m in ms], dtype=object), "1",
                           "rotation configuration"),
        "harmonic": variable(index, np.asarray([m.harmonic for m in ms], dtype=np.int32), "1",
                             "harmonic n"),
        "d0": variable(index, [m.d0 for m in ms], "m", "distance of the measurement"),
    }
    data: dict[str, Any] = {
        name: variable(index, [r[key] for r in records], units, long_name)
        for key, name, units, long_name in _PER_MEASUREMENT
    }
    data.update({
        "amplitude": variable(index, [m.amplitude for m in ms], "m s-1", "fitted |v_b0|"),
        "q": variable(index, [m.q for m in ms], "1", "fitted quality factor Q"),
        "f0_hz": variable(index, [m.f0_hz for m in ms], "Hz", "fitted resonance frequency"),
    })
    summary = _estimate_summary(e)
    for key, units, long_name in _SUMMARY:
        value = summary[key]
        data[key] = variable((), value if math.isfinite(value) else np.nan, units, long_name)
    return dataset(data, coords, _estimate_attrs(e))


def estimate_dataframe(e: Any) -> "pandas.DataFrame":
    """The DataFrame of :meth:`gravpy.GEstimate.to_dataframe` (documented there)."""
    attrs = {**_estimate_attrs(e), **_estimate_summary(e)}
    return dataframe([v.to_dict() for v in e.values], attrs)


def _table2_attrs(t: Any) -> dict[str, Any]:
    return provenance_attrs(t.setup, t.resolution, fit_method=t.method, d0_m=[float(d) for d in t.d0])


def table2_dataset(t: Any, paper: Mapping[tuple[str, int], float]) -> "xarray.Dataset":
    """The Dataset of :meth:`gravpy.Table2.to_xarray` (documented there); ``paper``: the
    paper's exponents by (configuration, harmonic)."""
    configs = list(dict.fromkeys(r.config for r in t))
    harmonics = list(dict.fromkeys(r.harmonic for r in t))
    shape = (len(configs), len(harmonics))
    cells = {name: np.full(shape, np.nan) for name in ("exponent", "gamma", "r2", "paper_exponent")}
    for r in t:
        i, j = configs.index(r.config), harmonics.index(r.harmonic)
        cells["exponent"][i, j], cells["gamma"][i, j], cells["r2"][i, j] = r.exponent, r.gamma, r.r2
        cells["paper_exponent"][i, j] = paper.get((r.config, r.harmonic), np.nan)
    # No d0 dimension: no variable runs over the distances; they are an attribute (d0_m).
    coords = {k: v for k, v in grid_coords(configs, harmonics, t.d0).items() if k != "d0"}
    grid = ("config", "harmonic")
    data = {
        "exponent": variable(grid, cells["exponent"], "1", "power-law exponent a of |Gamma| = gamma / d0^a"),
        "gamma": variable(grid, cells["gamma"], "kg m^(exponent-2)", "power-law prefactor gamma"),
        "r2": variable(grid, cells["r2"], "1", "coefficient of determination R^2 of the fit"),
        "paper_exponent": variable(grid, cells["paper_exponent"], "1",
                                   "the paper's Table 2 exponent (NaN where it has none)"),
    }
    return dataset(data, coords, _table2_attrs(t))


def table2_dataframe(t: Any) -> "pandas.DataFrame":
    """The DataFrame of :meth:`gravpy.Table2.to_dataframe` (documented there)."""
    rows = [{"config": r.config, "harmonic": r.harmonic, "exponent": r.exponent, "gamma": r.gamma,
             "r2": r.r2} for r in t]
    return dataframe(rows, _table2_attrs(t))
