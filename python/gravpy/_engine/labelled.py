"""Results as labelled data (``to_xarray()``, ``to_dataframe()``): the optional imports with
their install hint, the provenance as NetCDF-storable attributes, complex variables split into
real parts for NetCDF, and the datasets of the engine's own results (sweeps, convergence
studies). The analysis results build theirs in :mod:`gravpy.analysis.labelled`.

xarray and pandas are optional extras (``pip install xarray``, ``pip install pandas``; in a
gravpy checkout ``pip install ".[xarray]"``, ``".[pandas]"``); they are imported here, inside the functions, so that ``import gravpy`` never pays for them.
"""

from __future__ import annotations

import json
import math
from typing import TYPE_CHECKING, Any, Mapping, Optional, Sequence

import numpy as np

from .._gravpy import __version__
from .._optional import require
from .resolution import Resolution
from .setups import Setup

if TYPE_CHECKING:
    import pandas
    import xarray

# The results are typed Any here: importing their modules, even for type checking only, would
# close an import cycle (they import this module when converted).

__all__ = [
    "xarray_module",
    "pandas_module",
    "attribute",
    "provenance_attrs",
    "variable",
    "dataset",
    "dataframe",
    "split_complex",
    "grid_coords",
    "sweep_dataset",
    "convergence_dataset",
    "convergence_dataset_attrs",
]

#: Attribute marking a variable that :func:`split_complex` made from a complex one.
COMPLEX_PART = "complex_part"


def xarray_module() -> Any:
    """``import xarray``, or a :class:`~gravpy._optional.MissingDependencyError` with the hint
    ``to_xarray() needs xarray: pip install xarray (in a gravpy checkout: pip install ".[xarray]")``."""
    return require("xarray", extra="xarray", what="to_xarray()", verb="needs")


def pandas_module() -> Any:
    """``import pandas``, or a :class:`~gravpy._optional.MissingDependencyError` with the hint
    ``to_dataframe() needs pandas: pip install pandas (in a gravpy checkout: pip install ".[pandas]")``."""
    return require("pandas", extra="pandas", what="to_dataframe()", verb="needs")


def _plain(value: Any) -> Any:
    """JSON-ready copy: numpy values as Python ones, tuples as lists, NaN/inf as null."""
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, np.generic):
        return _plain(value.item())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def attribute(value: Any) -> Any:
    """``value`` in a form a NetCDF attribute can hold and give back unchanged: a string, an
    int or a float as it is (a boolean as 0 or 1), anything else (a sequence, a dict) as a
    JSON string (NetCDF would give a one-element array back as a number).

    Parameters
    ----------
    value : Any
        A scalar, a sequence or a (nested) dict.

    Returns
    -------
    str, int or float
    """
    if isinstance(value, (bool, np.bool_, int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value)
    if isinstance(value, str):
        return value
    return json.dumps(_plain(value), separators=(",", ":"))


def provenance_attrs(setup: Optional[Setup], resolution: Optional[Resolution],
                     **extra: Any) -> dict[str, Any]:
    """What produced a result, as Dataset attributes NetCDF can store.

    The same record as the ``meta`` of ``--json`` (:func:`gravpy.io.provenance`): the gravpy
    version, and the setup and resolution as JSON strings (``Setup.from_dict(json.loads(...))``
    rebuilds them), plus ``extra`` (each through :func:`attribute`).

    Parameters
    ----------
    setup : Setup or None
        The setup (left out when ``None``).
    resolution : Resolution or None
        The resolution (left out when ``None``).
    **extra
        Further fields (a fit method, a seed, ...).

    Returns
    -------
    dict
        ``gravpy_version``, ``setup``, ``resolution`` and the ``extra`` keys.
    """
    attrs: dict[str, Any] = {"gravpy_version": __version__}
    if setup is not None:
        attrs["setup"] = attribute(setup.to_dict())
    if resolution is not None:
        attrs["resolution"] = attribute(resolution.to_dict())
    for key, value in extra.items():
        if value is not None:
            attrs[key] = attribute(value)
    return attrs


def variable(dims: Sequence[str], values: Any, units: Optional[str], long_name: str,
             **attrs: Any) -> tuple[tuple[str, ...], Any, dict[str, Any]]:
    """One Dataset variable as xarray takes it: ``(dims, values, attrs)`` with ``units`` and
    ``long_name`` (and ``attrs``) in its attributes.

    Parameters
    ----------
    dims : sequence of str
        Its dimensions, in the order of the axes of ``values``.
    values : array_like
        Its values.
    units : str or None
        UDUNITS spelling (``"kg m-2"``, ``"m s-1"``; ``"1"`` for a plain number). ``None``
        leaves the attribute out, for values whose unit differs along the variable (say so in
        ``long_name``): CF allows no per-element unit, and a placeholder is not one.
    long_name : str
        What it is, in words.
    **attrs
        Further attributes.

    Returns
    -------
    tuple
    """
    unit = {} if units is None else {"units": units}
    return tuple(dims), np.asarray(values), {**unit, "long_name": long_name, **attrs}


def dataset(data_vars: Mapping[str, Any], coords: Mapping[str, Any],
            attrs: Mapping[str, Any]) -> "xarray.Dataset":
    """An ``xarray.Dataset`` of ``data_vars`` (``None`` values left out), ``coords`` and
    ``attrs``; the import hint when xarray is missing."""
    xr = xarray_module()
    ds: "xarray.Dataset" = xr.Dataset({k: v for k, v in data_vars.items() if v is not None},
                                      coords=dict(coords), attrs=dict(attrs))
    return ds


def dataframe(rows: Sequence[Mapping[str, Any]], attrs: Mapping[str, Any]) -> "pandas.DataFrame":
    """A ``pandas.DataFrame`` of ``rows`` (one record each) with ``attrs``; the import hint when
    pandas is missing."""
    pd = pandas_module()
    frame: "pandas.DataFrame" = pd.DataFrame.from_records(list(rows))
    frame.attrs.update(attrs)
    return frame


def split_complex(ds: "xarray.Dataset") -> "xarray.Dataset":
    """``ds`` with each complex variable ``x`` replaced by ``x_real`` and ``x_imag`` (float64,
    the same attributes, and ``complex_part = "real"`` or ``"imag"``): NetCDF has no complex
    type. ``ds.x_real + 1j * ds.x_imag`` gives the complex values back exactly.

    Parameters
    ----------
    ds : xarray.Dataset

    Returns
    -------
    xarray.Dataset
        A new Dataset; ``ds`` is not changed.
    """
    out = ds.copy()
    for name in [str(n) for n in ds.data_vars]:
        var = ds[name]
        if not np.iscomplexobj(var.values):
            continue
        for part, values in (("real", var.real), ("imag", var.imag)):
            piece = values.astype(np.float64)
            piece.attrs = {**var.attrs, "long_name": f"{var.attrs.get('long_name', name)} ({part} part)",
                           COMPLEX_PART: part}
            out[f"{name}_{part}"] = piece
        out = out.drop_vars(name)
    return out


# --- the engine's results ----------------------------------------------------------------


def grid_coords(configs: Sequence[str], harmonics: Any, d0: Any) -> dict[str, Any]:
    """The coordinates of the (configuration, harmonic, distance) grid."""
    return {
        "config": variable(("config",), np.asarray(list(configs), dtype=object), "1",
                           "rotation configuration (each bar's sense, CCW or CW, or off)"),
        "harmonic": variable(("harmonic",), np.asarray(harmonics, dtype=np.int32), "1",
                             "harmonic n of the rotation (the bars turn at omega0 / n)"),
        "d0": variable(("d0",), np.asarray(d0, dtype=np.float64), "m",
                       "distance from the detector axis to the rotation centres"),
    }


def sweep_dataset(result: Any) -> "xarray.Dataset":
    """The Dataset of :meth:`gravpy.SweepResult.to_xarray` (documented there)."""
    grid = ("config", "harmonic", "d0")
    r = result
    rotor_harmonics = np.arange(r.bar_coefficients.shape[2], dtype=np.int32)
    coords = {
        **grid_coords(r.configs, r.harmonics, r.d0),
        "rotor": variable(("rotor",), np.arange(r.bar_coefficients.shape[1], dtype=np.int32), "1",
                          "rotor index (the setup's bars first, then its bodies)"),
        "rotor_harmonic": variable(("rotor_harmonic",), rotor_harmonics, "1",
                                   "harmonic of one rotor's own angle, 0 to angles/2"),
    }
    optional = {
        "velocity": None if r.velocity is None else variable(
            grid, r.velocity, "m s-1", "bending velocity phasor at resonance v_b0 = G Q Gamma / omega0"),
        "displacement_amplitude": None if r.displacement_amplitude is None else variable(
            grid, r.displacement_amplitude, "m", "displacement amplitude at resonance |v_b0| / omega0"),
        "power": None if r.power is None else variable(
            grid, r.power, "W", "power the detector takes up at resonance"),
        "gamma_error": None if r.gamma_error is None else variable(
            grid, r.gamma_error, "kg m-2", "numerical error bar of Gamma"),
        "gamma_roundoff": None if r.gamma_roundoff is None else variable(
            grid, r.gamma_roundoff, "kg m-2", "round-off part of the error bar of Gamma"),
    }
    data = {
        "coefficient": variable(grid, r.coefficient, "N",
                                "Fourier coefficient c_n of the modal force (|F_n| = 2 |c_n|)"),
        "gamma": variable(grid, r.gamma, "kg m-2", "model coefficient Gamma = 2 c_n / (G m*)"),
        "force_amplitude": variable(grid, r.force_amplitude, "N", "modal force amplitude |F_n|"),
        # Degrees, under the name of the JSON and DataFrame column, so all three agree.
        "force_phase_deg": variable(grid, np.degrees(r.force_phase), "degree", "modal force phase arg c_n"),
        "static_force": variable(("config", "d0"), r.static_force, "N",
                                 "static (n = 0) modal force of the turning bars"),
        "bar_coefficients": variable(("d0", "rotor", "rotor_harmonic"), r.bar_coefficients, "N",
                                     "each rotor's Fourier coefficients over its own angle"),
        **optional,
    }
    return dataset(data, coords, provenance_attrs(r.setup, r.resolution, detector_mode=r.mode))


def convergence_dataset(study: Any) -> "xarray.Dataset":
    """The Dataset of :meth:`gravpy.ConvergenceStudy.to_xarray` (documented there)."""
    # "axis", as the rows' field, the DataFrame column and ``gravpy convergence --json``.
    changes = np.asarray([row.axis for row in study], dtype=object)
    coords = {"axis": variable(("axis",), changes, "1",
                               "what changed: a resolution axis refined twofold, 'coarsened' "
                               "(every axis halved) or 'prism' (the bars' exact closed form)")}
    data = {"max_rel_change": variable(("axis",), [row.max_rel_change for row in study], "1",
                                       "largest relative change of Gamma over the grid")}
    return dataset(data, coords, convergence_dataset_attrs(study))


def convergence_dataset_attrs(study: Any) -> dict[str, Any]:
    """The provenance of a convergence study: setup, resolution and the grid it covered."""
    return provenance_attrs(study.setup, study.resolution, d0_m=list(study.d0),
                            configs=list(study.configs), harmonics=list(study.harmonics))
