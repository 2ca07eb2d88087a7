"""The look of every figure: the Okabe-Ito palette, a colour and a marker per configuration,
the matplotlib style, and writing a figure to PNG, PDF or SVG.

matplotlib is imported only inside the functions, when a figure is drawn or saved.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any, Union

import numpy as np

from .._engine.arrays import FloatArray
from .._engine.arguments import checked
from .._gravpy import __version__
from .._optional import require
from ..io.files import atomic_path
from ..errors import InvalidValueError

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["OKABE_ITO", "config_color", "config_marker", "save_figure"]

#: The Okabe-Ito palette (Okabe & Ito 2008), safe for every common colour-vision deficiency.
OKABE_ITO: dict[str, str] = {
    "black": "#000000",
    "orange": "#E69F00",
    "sky_blue": "#56B4E9",
    "bluish_green": "#009E73",
    "yellow": "#F0E442",
    "blue": "#0072B2",
    "vermillion": "#D55E00",
    "reddish_purple": "#CC79A7",
}
GREY = "#7F7F7F"

# The paper's colours where it has them (Fig. 2: red/blue opposite, yellow/purple same
# direction), mapped to their Okabe-Ito neighbours; yellow becomes orange.
_CONFIG_COLORS = {
    "CCW-CW": OKABE_ITO["vermillion"],
    "CW-CCW": OKABE_ITO["blue"],
    "CCW-CCW": OKABE_ITO["orange"],
    "CW-CW": OKABE_ITO["reddish_purple"],
    "CCW-off": OKABE_ITO["bluish_green"],
    "CW-off": OKABE_ITO["sky_blue"],
    "off-CCW": OKABE_ITO["black"],
    "off-CW": GREY,
}
_CYCLE = [OKABE_ITO[k] for k in ("vermillion", "blue", "orange", "reddish_purple",
                                 "bluish_green", "sky_blue", "black")] + [GREY]
_MARKERS = ["o", "s", "^", "v", "D", "<", ">", "P", "X", "h"]
_CONFIG_MARKERS = {name: _MARKERS[i] for i, name in enumerate(_CONFIG_COLORS)}

#: Line styles of the harmonics (the paper's Fig. 2: n = 2 solid, n = 4 dashed).
HARMONIC_STYLES: dict[int, Any] = {2: "-", 4: "--", 6: "-.", 8: ":"}

#: The style of every figure (matplotlib rcParams; typed Any for matplotlib's literal keys).
RC: Any = {
    "font.size": 8.5,
    "axes.labelsize": 8.5,
    "axes.titlesize": 9.0,
    "legend.fontsize": 7.5,
    "xtick.labelsize": 7.5,
    "ytick.labelsize": 7.5,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "grid.linewidth": 0.5,
    "lines.linewidth": 1.4,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "pdf.fonttype": 42,
    "svg.fonttype": "none",
}

_SAVE_SUFFIXES = (".png", ".pdf", ".svg")


@checked
def config_color(config: str, index: int = 0) -> str:
    """The colour of a configuration in every figure.

    Parameters
    ----------
    config : str
        Configuration name, e.g. ``"CW-CCW"``.
    index : int
        Its position among the plotted configurations; picks a palette colour for names
        outside the paper's eight.

    Returns
    -------
    str
        A hex colour from the Okabe-Ito palette (or grey).
    """
    return _CONFIG_COLORS.get(config, _CYCLE[index % len(_CYCLE)])


def config_marker(config: str, index: int = 0) -> str:
    """The matplotlib marker of a configuration in every figure.

    Parameters
    ----------
    config : str
        Configuration name.
    index : int
        Its position among the plotted configurations (for names outside the paper's eight).

    Returns
    -------
    str
        A matplotlib marker code.
    """
    return _CONFIG_MARKERS.get(config, _MARKERS[index % len(_MARKERS)])


def new_figure(width: float, height: float) -> "Figure":
    """A figure rendered by Agg, outside pyplot (no global state, no display).

    Every figure starts here, so a missing matplotlib is reported here: an ``ImportError``
    whose message is the install hint (``pip install plot`` (``pip install ".[plot]"`` in a checkout)).
    """
    matplotlib = require_matplotlib()
    from matplotlib.figure import Figure

    with matplotlib.rc_context(RC):
        fig = Figure(figsize=(width, height), layout="constrained")
    return fig


class Style:
    """Context manager applying the gravpy style while artists are created."""

    def __enter__(self) -> None:
        import matplotlib

        self._ctx = matplotlib.rc_context(RC)
        self._ctx.__enter__()

    def __exit__(self, *exc: Any) -> None:
        self._ctx.__exit__(*exc)


@checked
def save_figure(fig: "Figure", path: Union[str, Path], *, dpi: int = 300) -> Path:
    """Write a figure as PNG, PDF or SVG, chosen by the file's suffix.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    path : str or Path
        Ends in ``.png`` (raster, ``dpi``), ``.pdf`` or ``.svg`` (vector).
    dpi : int
        Resolution of PNG output.

    Returns
    -------
    Path
        The written file.
    """
    if not hasattr(fig, "savefig"):
        raise TypeError(f"fig = {fig!r:.60} is not allowed: it must be a matplotlib Figure")
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in _SAVE_SUFFIXES:
        raise InvalidValueError(f"path = {str(p)!r} is not allowed: it must end in .png, .pdf or .svg")
    if p.parent and not p.parent.exists():
        raise InvalidValueError(f"path = {str(p)!r}: the directory {str(p.parent)!r} does not exist")
    matplotlib = require_matplotlib()
    metadata: dict[str, Any] = {"Creator": f"gravpy {__version__}"} if suffix != ".svg" else {}
    # Fixed timestamps: the same figure gives the same file (the committed docs figures).
    if suffix == ".pdf":
        metadata["CreationDate"] = None
    if suffix == ".svg":
        metadata["Date"] = None
    # Into a temporary file renamed onto ``p``: a failed save leaves the previous figure.
    with matplotlib.rc_context(RC), atomic_path(p, what="figure") as tmp:
        fig.savefig(tmp, dpi=dpi, metadata=metadata, format=suffix[1:])
    return p


def require_matplotlib() -> Any:
    """matplotlib, or an ``ImportError`` naming the ``plot`` extra that installs it."""
    return require("matplotlib", extra="plot", what="figures")


def subplot_axes(fig: "Figure", nrows: int, ncols: int, **kwargs: Any) -> list["Axes"]:
    """A grid of axes in the gravpy style, row by row (``kwargs`` as ``Figure.subplots``)."""
    with Style():
        grid = fig.subplots(nrows, ncols, squeeze=False, **kwargs)
    return [ax for row in grid for ax in row]


def mm(x: Union[float, FloatArray]) -> Any:
    """Metres as millimetres, the unit of the figures' distance axes."""
    return np.asarray(x) * 1e3
