"""The reach of a campaign for a Yukawa term: the |alpha| excluded at each range lambda, with
G fitted (docs/design.md#yukawa-reach), and any published limits from a CSV beside it."""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Optional, Sequence, Union

import numpy as np

from .._engine.arguments import checked
from .._engine.arrays import FloatArray
from .._engine.resolution import Resolution
from .._engine.setups import Setup
from ..analysis.yukawa_reach import YukawaReach, yukawa_reach
from ..errors import InvalidValueError
from .style import GREY, OKABE_ITO, Style, new_figure, subplot_axes

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = ["YukawaData", "yukawa_data", "yukawa_figure", "read_limit_csv"]


@dataclass(frozen=True)
class YukawaData:
    """The reach and the limits to draw beside it.

    Attributes
    ----------
    reach : YukawaReach
    overlays : list of (label, ranges, alphas)
        Limits read from CSV files (:func:`read_limit_csv`).
    """

    reach: YukawaReach
    overlays: list[tuple[str, FloatArray, FloatArray]] = field(default_factory=list)

    def records(self) -> list[dict[str, Any]]:
        """The reach's rows (``range_m``, ``alpha``, ``limited_by``)."""
        return self.reach.records()


def read_limit_csv(path: Union[str, Path]) -> tuple[FloatArray, FloatArray]:
    """A limit curve from a CSV file with the columns ``range_m`` and ``alpha`` (a header
    line; ``#`` lines are comments).

    Parameters
    ----------
    path : str or Path
        The CSV file.

    Returns
    -------
    ranges, alphas : ndarray
        Ranges in m and |alpha|, each finite and > 0; a bad file raises ``ValueError``
        naming it and the row.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise InvalidValueError(f"{p}: cannot be read as a UTF-8 CSV file ({e.__class__.__name__})") from None
    rows = list(csv.DictReader(line for line in text.splitlines() if not line.lstrip().startswith("#")))
    if not rows or rows[0].keys() < {"range_m", "alpha"}:
        raise InvalidValueError(f"{p}: needs a header with the columns range_m and alpha, and at least one row")
    ranges, alphas = [], []
    for i, row in enumerate(rows, start=2):
        try:
            r, a = float(row["range_m"]), float(row["alpha"])
        except (TypeError, ValueError):
            raise InvalidValueError(f"{p}: row {i}: range_m and alpha must be numbers") from None
        if not (math.isfinite(r) and r > 0 and math.isfinite(a) and a > 0):
            raise InvalidValueError(f"{p}: row {i}: range_m = {r!r} and alpha = {a!r} must be finite and > 0")
        ranges.append(r)
        alphas.append(a)
    return np.asarray(ranges), np.asarray(alphas)


@checked
def yukawa_data(
    setup: Optional[Setup] = None,
    d0: Optional[Sequence[float]] = None,
    *,
    overlay: Sequence[Union[str, Path]] = (),
    ranges: Optional[Sequence[float]] = None,
    resolution: Optional[Resolution] = None,
    threads: Optional[int] = None,
    **kwargs: Any,
) -> YukawaData:
    """The reach of :func:`gravpy.analysis.yukawa_reach.yukawa_reach` and the limit curves of
    the CSV files ``overlay``.

    Parameters
    ----------
    setup : Setup, optional
        The experiment (default: the paper's).
    d0 : sequence of float, optional
        Distances measured, m.
    overlay : sequence of str or Path
        CSV files of limit curves (:func:`read_limit_csv`).
    ranges : sequence of float, optional
        lambda, m.
    resolution : Resolution, optional
    threads : int, optional
    **kwargs
        Passed to :func:`gravpy.analysis.yukawa_reach.yukawa_reach`.

    Returns
    -------
    YukawaData
    """
    curves = [(Path(p).stem, *read_limit_csv(p)) for p in overlay]
    reach = yukawa_reach(setup, d0, ranges=ranges, resolution=resolution, threads=threads, **kwargs)
    return YukawaData(reach, curves)


def yukawa_figure(setup: Optional[Setup] = None, *, data: Optional[YukawaData] = None, **kwargs: Any) -> "Figure":
    """The |alpha| a campaign excludes against the range lambda (log-log), the excluded region
    shaded, with any overlaid limits.

    Parameters
    ----------
    setup : Setup, optional
        As :func:`yukawa_data`.
    data : YukawaData, optional
        Precomputed data.
    **kwargs
        Passed to :func:`yukawa_data`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    d = data if data is not None else yukawa_data(setup, **kwargs)
    r = d.reach
    fig = new_figure(4.2, 3.2)
    (ax,) = subplot_axes(fig, 1, 1)
    with Style():
        reached = np.isfinite(r.alpha)
        ax.loglog(r.ranges[reached], r.alpha[reached], color=OKABE_ITO["blue"], label="this campaign")
        if np.any(reached):
            top = max(float(np.max(r.alpha[reached])), 1.0) * 10
            ax.fill_between(r.ranges[reached], r.alpha[reached], top, color=OKABE_ITO["blue"], alpha=0.15,
                            linewidth=0)
        for (label, lam, alpha), colour in zip(d.overlays, ("vermillion", "bluish_green", "orange", "reddish_purple")):
            ax.loglog(lam, alpha, color=OKABE_ITO[colour], linestyle="--", label=label)
        best_range, best_alpha = r.best()
        if math.isfinite(best_alpha):
            ax.plot([best_range], [best_alpha], "o", color=OKABE_ITO["blue"], markersize=3)
            ax.annotate(f"|α| = {best_alpha:.2g} at λ = {best_range:.2g} m", (best_range, best_alpha),
                        textcoords="offset points", xytext=(4, -10), fontsize=6.5, color=GREY)
        ax.set_xlabel(r"range $\lambda$ (m)")
        ax.set_ylabel(r"$|\alpha|$ excluded" + f" (k = {r.k:g}, G free)")
        ax.legend(frameon=False, loc="upper right")
    return fig
