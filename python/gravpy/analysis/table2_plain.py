"""Table 2 without numpy, for the command line: ``gravpy table2`` imports neither numpy nor
scipy on this path, which is most of its start-up (docs/design.md, "The Python layer").

The sweep with its error bar, the precision guard's decision and the power-law fits are the
extension's (``_gravpy.table2``); the checks before it, the warnings and the refusal are the
same functions as those of :func:`gravpy.table2` (:mod:`gravpy._engine.limits`,
:mod:`gravpy._engine.accuracy`), so both paths give the same rows, warnings and errors.
"""

from __future__ import annotations

import math
from typing import Optional, Sequence

from .. import _gravpy
from .._engine.accuracy import accuracy_warning, noise_refusal, unresolved_warning
from .._engine.caller_warnings import NumericalAccuracyWarning, warn_at_caller
from .._engine.limits import check_cost, checked_harmonics, forced
from .._engine.progress_bar import distance_progress
from .._engine.resolution import Resolution
from .._engine.setups import Setup
from ..errors import GravpyError

__all__ = ["PAPER_TABLE2", "PlainRow", "table2_distances", "table2_rows"]

#: The paper's Table 2: exponent a of |Gamma| = gamma / d0^a per (configuration, harmonic).
#: The single-bar column applies to all four single-bar configurations.
PAPER_TABLE2: dict[tuple[str, int], float] = {
    **{(c, 2): a for c, a in [("CCW-CW", 4.35), ("CW-CCW", 4.35), ("CCW-CCW", 4.65), ("CW-CW", 4.65)]},
    **{(c, 4): a for c, a in [("CCW-CW", 5.83), ("CW-CCW", 5.83), ("CCW-CCW", 5.78), ("CW-CW", 5.78)]},
    **{(c, 2): 4.35 for c in ["CCW-off", "CW-off", "off-CCW", "off-CW"]},
    **{(c, 4): 5.83 for c in ["CCW-off", "CW-off", "off-CCW", "off-CW"]},
}

#: One row: (configuration, harmonic, exponent, gamma, R^2).
PlainRow = tuple[str, int, float, float, float]


def table2_distances(d0_min: float, d0_max: float, count: int) -> list[float]:
    """``count`` distances from ``d0_min`` to ``d0_max``, m, rounded to 1e-12 m: the same
    floats as ``numpy.round(numpy.linspace(d0_min, d0_max, count), 12)`` (the steps
    ``start + i * step``, the last one ``stop``, each rounded half to even at 1e-12)."""
    step = (d0_max - d0_min) / (count - 1)
    values = [d0_min + i * step for i in range(count)]
    values[-1] = d0_max
    # numpy.round scales, rounds and scales back: a value whose scaled form overflows stays
    # infinite (and is then refused by name, as d0).
    scaled = [v * 1e12 for v in values]
    return [(round(s) if math.isfinite(s) else s) / 1e12 for s in scaled]


def table2_rows(setup: Setup, d0: Sequence[float], resolution: Resolution, method: str,
                threads: Optional[int], force: bool, configs: Optional[Sequence[str]] = None,
                harmonics: Sequence[int] = (2, 4), progress: bool = False) -> Optional[list[PlainRow]]:
    """The rows of Table 2 for ``configs`` (default: all of the setup's) and ``harmonics``,
    with the warnings and the refusal of :func:`gravpy.sweep`'s error bar; ``None`` when some
    power-law fit fails (the caller then takes the general path, which words that error)."""
    if isinstance(configs, str):  # one name, not its characters
        configs = [configs]
    names = list(configs) if configs is not None else setup.configuration_names()
    forcing = force or forced()
    # In the sweep's order: the cost first, then the harmonics and threads.
    if not force:
        check_cost(setup, resolution, len(d0))
    harmonics = checked_harmonics(harmonics, resolution.angles, threads)
    d0 = [float(d) for d in d0]
    with distance_progress(progress, len(d0)) as callback:
        # The extension's own budget stays on, as for gravpy.sweep (force lifts the Python
        # layer's check above only).
        out = _gravpy.table2(setup.to_dict(), d0, resolution.to_dict(), names, harmonics, method,
                             threads, callback, False)
    if out["rows"] is None:
        # A fit failed: the general path words it, after the same warnings (given once, there).
        return None

    def place(flat: int) -> tuple[str, int, float]:
        k, d = divmod(flat, len(d0))
        i, j = divmod(k, len(harmonics))
        return names[i], harmonics[j], d0[d]

    unresolved = out["unresolved"]
    if unresolved is not None:
        count, flat, clearance, spacing = unresolved
        warn_at_caller(unresolved_warning(*place(flat), count, len(names) * len(harmonics) * len(d0),
                                          clearance, spacing), NumericalAccuracyWarning)
    noise, warning = out["noise"], out["warning"]
    if noise is not None and not forcing:
        flat, _, _, error, gamma_abs = noise
        raise GravpyError(noise_refusal(*place(flat), error, gamma_abs))
    if warning is not None:
        flat, relative, roundoff_dominated, _, _ = warning
        warn_at_caller(accuracy_warning(*place(flat), relative, roundoff_dominated),
                       NumericalAccuracyWarning)
    rows: Optional[list[PlainRow]] = out["rows"]
    return rows
