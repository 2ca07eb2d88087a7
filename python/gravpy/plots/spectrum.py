"""Paper Fig. 2a: the harmonic spectrum of the modal force."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Optional

import numpy as np

from .._engine.arrays import FloatArray, IntArray
from .._engine.arguments import checked
from .._engine.resolution import Resolution
from .._engine.setups import Setup, paper_setup
from ..analysis.paper import spectrum as paper_spectrum
from ._configs import check_configs
from .style import GREY, OKABE_ITO, Style, new_figure, subplot_axes
from ..errors import OutOfRangeError

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = ["SpectrumData", "spectrum_data", "spectrum_figure"]


@dataclass(frozen=True)
class SpectrumData:
    """Harmonic amplitudes of the modal force (paper Fig. 2a).

    Attributes
    ----------
    setup : Setup
    d0 : float
        Distance, m.
    config : str
    harmonics : ndarray of int
        0 .. max_harmonic.
    amplitude : ndarray
        |F_n| (N); n = 0 is the static modal force |F_0|.
    ratio : ndarray
        |F_n| / |F_0|, as :func:`gravpy.spectrum`.
    """

    setup: Setup
    d0: float
    config: str
    harmonics: IntArray
    amplitude: FloatArray
    ratio: FloatArray

    def records(self) -> list[dict[str, Any]]:
        """One row per harmonic: ``harmonic``, ``amplitude`` (N), ``ratio``."""
        return [{"harmonic": int(n), "amplitude": float(a), "ratio": float(r)}
                for n, a, r in zip(self.harmonics, self.amplitude, self.ratio)]


@checked
def spectrum_data(
    setup: Optional[Setup] = None,
    d0: float = 0.3,
    config: str = "CCW-CW",
    *,
    max_harmonic: int = 16,
    resolution: Optional[Resolution] = None,
    threads: Optional[int] = None,
) -> SpectrumData:
    """The numbers of Fig. 2a: :func:`gravpy.spectrum` as arrays.

    Parameters
    ----------
    setup : Setup, optional
        The paper's setup when omitted.
    d0 : float
        Distance, m (the paper: 300 mm).
    config : str
        Configuration (the paper: opposite rotation).
    max_harmonic : int
        Highest harmonic.
    resolution : Resolution, optional
    threads : int, optional

    Returns
    -------
    SpectrumData
    """
    s = setup if setup is not None else paper_setup()
    check_configs(s, [config], [])
    if isinstance(max_harmonic, bool) or not isinstance(max_harmonic, int) or max_harmonic < 1:
        raise OutOfRangeError(f"max_harmonic = {max_harmonic!r} is not allowed: it must be an integer >= 1")
    lines = paper_spectrum(s, d0, config, max_harmonic=max_harmonic, resolution=resolution,
                           threads=threads)
    return SpectrumData(
        s, float(d0), config,
        np.array([ln.harmonic for ln in lines], dtype=np.int64),
        np.array([ln.amplitude for ln in lines], dtype=np.float64),
        np.array([ln.ratio for ln in lines], dtype=np.float64),
    )


def spectrum_figure(
    setup: Optional[Setup] = None,
    d0: float = 0.3,
    config: str = "CCW-CW",
    *,
    log: bool = False,
    data: Optional[SpectrumData] = None,
    **kwargs: Any,
) -> "Figure":
    """Paper Fig. 2a: harmonic amplitudes |F_n| relative to the static value |F_0|.

    Parameters
    ----------
    setup, d0, config
        As :func:`spectrum_data`.
    log : bool
        Logarithmic amplitude axis (shows the decay of the even harmonics).
    data : SpectrumData, optional
        Precomputed data.
    **kwargs
        Passed to :func:`spectrum_data`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    d = data if data is not None else spectrum_data(setup, d0, config, **kwargs)
    fig = new_figure(3.6, 2.8)
    (ax,) = subplot_axes(fig, 1, 1)
    with Style():
        n = d.harmonics
        even = (n % 2 == 0) & (n > 0)
        ax.bar(n[n == 0], d.ratio[n == 0], color=GREY, width=0.7, label="static, n = 0")
        ax.bar(n[even], d.ratio[even], color=OKABE_ITO["blue"], width=0.7, label="even n")
        odd = n % 2 == 1
        if np.any(d.ratio[odd] > 1e-6):
            ax.bar(n[odd], d.ratio[odd], color=OKABE_ITO["vermillion"], width=0.7, label="odd n")
        for k, r in zip(n[even], d.ratio[even]):
            if r >= (1e-6 if log else 0.01):
                ax.annotate(f"{r:.3g}", (float(k), float(r)), textcoords="offset points",
                            xytext=(0, 2), ha="center", fontsize=6.5)
        if log:
            ax.set_yscale("log")
            positive = d.ratio[d.ratio > 0]
            ax.set_ylim(max(float(positive.min()) * 0.5, 1e-6), float(positive.max()) * 3)
        else:
            ax.set_ylim(0.0, float(d.ratio.max()) * 1.12)
        ax.set_xticks(n[::2] if n.size > 12 else n)
        ax.set_xlabel(r"harmonic $n$ (multiple of the rotation frequency $\Omega$)")
        ax.set_ylabel(r"$|F_n| \,/\, |F_0|$")
        ax.set_title(f"{d.config}, d0 = {d.d0 * 1e3:g} mm")
        ax.legend(frameon=False, loc="upper right")
        ax.grid(axis="x", visible=False)
    return fig
