"""A command's results as files, with their provenance: JSON (everything), CSV (its table,
after ``#`` comment lines recording the gravpy version, the command, the setup and the
resolution) or NetCDF (its labelled result, :func:`write_netcdf`), chosen by the suffix of
``--out``."""

from __future__ import annotations

import io
import json
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any, Optional, Union

from .._engine.resolution import Resolution
from .._engine.setups import Setup

if TYPE_CHECKING:
    from .._engine.test_masses import TestMassSetup
from .._gravpy import __version__
from .files import PathLike, atomic_path, write_text
from .._engine.arguments import checked
from .._optional import require
from ..errors import ArgumentTypeError, InvalidValueError

__all__ = [
    "NETCDF_FORMATS",
    "RESULT_FORMATS",
    "TABLE_KEYS",
    "json_safe",
    "provenance",
    "write_netcdf",
    "write_results",
]

#: What ``--out`` writes unless a command writes the file itself.
RESULT_FORMATS = (".json", ".csv")
#: What ``--out`` also writes for a command whose result converts to an ``xarray.Dataset``
#: (``force``, ``table2``, ``convergence``, ``uncertainty``, ``estimate-g``).
NETCDF_FORMATS = (".nc",)
#: Keys holding a command's table, in the order ``--out FILE.csv`` looks for one.
TABLE_KEYS = ("rows", "results", "measurements", "values")


def provenance(setup: Union[Setup, "TestMassSetup"], resolution: Resolution) -> dict[str, Any]:
    """What produced a result: the gravpy version, the setup and the resolution.

    Parameters
    ----------
    setup : Setup or TestMassSetup
    resolution : Resolution

    Returns
    -------
    dict
        ``gravpy_version``, ``setup`` and ``resolution`` (as dicts), the ``meta`` of
        ``--json`` and of :func:`write_results`.
    """
    return {"gravpy_version": __version__, "setup": setup.to_dict(), "resolution": resolution.to_dict()}


def json_safe(value: Any) -> Any:
    """JSON-safe copy: numpy scalars and arrays as Python values, complex numbers as
    ``{"re", "im"}``, NaN and infinities as null.

    Parameters
    ----------
    value : Any
        Nested dicts, lists, tuples, numpy values and scalars.

    Returns
    -------
    Any
        The same structure of plain Python values.
    """
    if isinstance(value, dict):
        return {str(k): json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    np = sys.modules.get("numpy")  # without numpy loaded, no value is a numpy object
    if np is not None and isinstance(value, np.ndarray):
        return json_safe(value.tolist())
    if np is not None and isinstance(value, np.generic):
        return json_safe(value.item())
    if isinstance(value, complex):
        return {"re": json_safe(value.real), "im": json_safe(value.imag)}
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _table(out: dict[str, Any]) -> Optional[list[dict[str, Any]]]:
    for key in TABLE_KEYS:
        rows = out.get(key)
        if isinstance(rows, list) and rows and all(isinstance(r, dict) for r in rows):
            return rows
    return None


def _cell(value: Any) -> str:
    v = json_safe(value)
    if v is None:
        return ""
    if isinstance(v, (dict, list)):
        return json.dumps(v, separators=(",", ":"))
    if isinstance(v, float):
        return repr(v)
    return str(v)


def _compact(value: Any) -> str:
    return json.dumps(json_safe(value), separators=(",", ":"))


def write_results(path: str, out: dict[str, Any], meta: dict[str, Any], *, what: str = "path") -> None:
    """Write a command's results to ``path``: JSON or CSV, chosen by the suffix.

    Parameters
    ----------
    path : str
        ``.json``: the command's output (what ``--json`` prints) with ``meta``; NaN is written
        as null. ``.csv``: its table (the first of the keys :data:`TABLE_KEYS` that holds a
        list of records; a command without one gives a single row of its scalar fields),
        after ``#`` comment lines recording the gravpy version, the command, the other
        fields, the setup and the resolution (as JSON). Nested values are JSON in their cell.
    out : dict
        What the command returned.
    meta : dict
        ``gravpy_version``, ``command``, ``setup`` and ``resolution`` (:func:`provenance`).
    what : str
        What names the file in an error message (the command line passes ``"--out"``).
    """
    if Path(path).suffix.lower() == ".json":
        write_text(path, json.dumps(json_safe({**out, "meta": meta}), indent=2, allow_nan=False) + "\n",
                   what=what)
        return
    rows = _table(out)
    in_table = {next(k for k in TABLE_KEYS if out.get(k) is rows)} if rows else set()
    if rows is None:
        scalars = {k: v for k, v in out.items() if not isinstance(v, (dict, list))}
        if not scalars:
            raise InvalidValueError(f"{what} {path}: these results have no table; write .json")
        rows = [scalars]
        in_table = set(scalars)
    columns: list[str] = []
    for r in rows:
        columns += [c for c in r if c not in columns]
    text = io.StringIO(newline="")
    text.write(f"# gravpy {meta.get('gravpy_version', __version__)}\n")
    if "command" in meta:
        text.write(f"# command: {meta['command']}\n")
    for k, v in out.items():
        if k not in in_table and k != "meta":
            text.write(f"# {k}: {_compact(v)}\n")
    for k in ("setup", "resolution"):
        if k in meta:
            text.write(f"# {k}: {_compact(meta[k])}\n")
    import csv  # only for CSV output

    w = csv.writer(text)
    w.writerow(columns)
    for r in rows:
        w.writerow([_cell(r.get(c)) for c in columns])
    write_text(path, text.getvalue(), newline="", what=what)


@checked
def write_netcdf(path: PathLike, dataset: Any, *, command: Optional[str] = None, what: str = "path") -> None:
    """Write a labelled result to a NetCDF file, atomically (as every file gravpy writes).

    NetCDF3 through xarray's ``scipy`` engine, so that no netCDF4 library is needed; complex
    variables are split into ``_real`` and ``_imag`` parts first (NetCDF has no complex
    type), and the ``command`` that produced the result joins the provenance attributes.

    Parameters
    ----------
    path : str or Path
        The file (``.nc``).
    dataset : xarray.Dataset
        What ``to_xarray()`` of a result returned.
    command : str, optional
        The command line, stored as the ``command`` attribute.
    what : str
        What names the file in an error message (the command line passes ``"--out"``).

    Raises
    ------
    gravpy.errors.ArgumentTypeError
        When ``dataset`` is not an ``xarray.Dataset``.
    gravpy.errors.OutputFileError
        ``path PATH: cannot write it (reason)``; the previous file, if any, is intact.
    gravpy._optional.MissingDependencyError
        An ImportError with the hint ``pip install xarray`` (``pip install ".[xarray]"`` in a checkout) when xarray is missing.
    """
    xr = require("xarray", extra="xarray", what="NetCDF output", verb="needs")
    if not isinstance(dataset, xr.Dataset):
        raise ArgumentTypeError(
            f"dataset = {type(dataset).__name__} is not allowed: it must be an xarray.Dataset "
            "(what a result's to_xarray() returns)"
        )
    from .._engine.labelled import split_complex  # only for NetCDF output

    ds = split_complex(dataset)
    if command is not None:
        # A file name that is not UTF-8 reaches argv as surrogate escapes: keep them visible.
        ds.attrs["command"] = command.encode("utf-8", "backslashreplace").decode("utf-8")
    with atomic_path(path, what=what) as tmp:
        ds.to_netcdf(tmp, engine="scipy")
