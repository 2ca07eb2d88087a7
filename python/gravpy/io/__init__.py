"""The file layer: everything gravpy reads from or writes to disk, except figures (those are
drawn and saved by :mod:`gravpy.plots`).

- :mod:`.setup_file`: TOML setup files and the commented template (``gravpy setup --dump``);
- :mod:`.sweeps`: lock-in sweep CSV files (``gravpy fit-sdof``);
- :mod:`.measurements`: measurement CSV files (``gravpy estimate-g``);
- :mod:`.results`: a command's results as JSON, CSV or NetCDF, with the version, setup and
  resolution that produced them (``--out``);
- :mod:`.tables`, :mod:`.files`: the CSV reader and the file reading/writing behind them.

Modules here import :mod:`gravpy._engine` and :mod:`gravpy.analysis` (the data they read and
write), never :mod:`gravpy.plots` or :mod:`gravpy.cli`.
"""

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .measurements import read_measurements_csv, write_measurements_csv
    from .results import provenance, write_netcdf, write_results
    from .setup_file import load_setup, setup_template
    from .sweeps import read_sweep_csv, write_sweep_csv

#: Where each name lives, imported on first use (PEP 562): ``gravpy.io.results`` alone must
#: not pull in the measurement reader and with it the G estimate.
_LAZY = {
    "read_measurements_csv": ".measurements", "write_measurements_csv": ".measurements",
    "provenance": ".results", "write_results": ".results", "write_netcdf": ".results",
    "load_setup": ".setup_file", "setup_template": ".setup_file",
    "read_sweep_csv": ".sweeps", "write_sweep_csv": ".sweeps",
}


def __getattr__(name: str) -> Any:
    """The names of :data:`__all__`, imported when first used."""
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'gravpy.io' has no attribute {name!r}")
    value = getattr(importlib.import_module(module, __name__), name)
    globals()[name] = value
    return value

__all__ = [
    "load_setup",
    "setup_template",
    "read_sweep_csv",
    "write_sweep_csv",
    "read_measurements_csv",
    "write_measurements_csv",
    "provenance",
    "write_results",
    "write_netcdf",
]
