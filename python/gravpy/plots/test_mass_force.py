"""The force on a rigid test mass along its sensing axis over one turn of the rotor, and its
harmonics (a Newtonian calibrator's signal, docs/design.md#rigid-test-masses)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Optional

import numpy as np

from .._engine.arrays import FloatArray, IntArray
from .._engine.arguments import checked
from .._engine.resolution import Resolution
from .._engine.test_masses import TestMassSetup, test_mass_sweep
from .style import OKABE_ITO, Style, new_figure, subplot_axes
from ..errors import OutOfRangeError

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = ["TestMassForceData", "test_mass_force_data", "test_mass_force_figure"]


@dataclass(frozen=True)
class TestMassForceData:
    """The varying force on the test mass over one turn, and its harmonics.

    Attributes
    ----------
    setup : TestMassSetup
    d0 : float
        Distance, m.
    config : str
    turn_deg : ndarray
        The rotor's turned angle Omega t over one turn, degrees.
    force_x : ndarray
        F_x(t) - F_x,0 along the sensing axis, N: the sum of harmonics 1 .. max_harmonic.
    harmonics : ndarray of int
        1 .. max_harmonic.
    amplitude : ndarray, shape (harmonic, 3)
        |F_n| along x, y, z, N.
    error : ndarray, shape (harmonic, 3)
        The error bar of each amplitude, N.
    """

    __test__ = False

    setup: TestMassSetup
    d0: float
    config: str
    turn_deg: FloatArray
    force_x: FloatArray
    harmonics: IntArray
    amplitude: FloatArray
    error: FloatArray

    def records(self) -> list[dict[str, Any]]:
        """One row per harmonic: ``harmonic``, ``amplitude_x/y/z`` and ``error_x/y/z`` (N)."""
        return [
            {"harmonic": int(n), **{f"amplitude_{a}": float(v) for a, v in zip("xyz", amp)},
             **{f"error_{a}": float(v) for a, v in zip("xyz", err)}}
            for n, amp, err in zip(self.harmonics, self.amplitude, self.error)
        ]


@checked
def test_mass_force_data(
    setup: TestMassSetup,
    d0: float,
    config: Optional[str] = None,
    *,
    max_harmonic: int = 8,
    resolution: Optional[Resolution] = None,
    threads: Optional[int] = None,
) -> TestMassForceData:
    """The numbers of the figure: harmonics 1 .. ``max_harmonic`` of the force with their
    error bars, and F_x over one turn built from them.

    Parameters
    ----------
    setup : TestMassSetup
    d0 : float
        Distance, m.
    config : str, optional
        Configuration (default: the setup's first, all rotors counter-clockwise).
    max_harmonic : int
        Highest harmonic (the resolution's angles are raised to resolve it).
    resolution : Resolution, optional
        Default: :meth:`Resolution.test_mass`.
    threads : int, optional

    Returns
    -------
    TestMassForceData
    """
    if isinstance(max_harmonic, bool) or not isinstance(max_harmonic, int) or not 1 <= max_harmonic <= 1000:
        raise OutOfRangeError(f"max_harmonic = {max_harmonic!r} is not allowed: it must be an integer from 1 to 1000")
    res = resolution if resolution is not None else Resolution.test_mass()
    if 2 * max_harmonic >= res.angles:
        res = res.replace(angles=2 * max_harmonic + 2)
    name = config if config is not None else setup.configuration_names()[0]
    r = test_mass_sweep(setup, [float(d0)], [name], list(range(1, max_harmonic + 1)), res, threads)
    c = r.force[0, :, 0, :]  # (harmonic, 3)
    turn = np.linspace(0.0, 360.0, 721)
    n = np.arange(1, max_harmonic + 1)
    phase = np.exp(1j * np.outer(np.radians(turn), n))  # (angle, harmonic)
    force_x = 2.0 * np.real(phase @ c[:, 0])
    error = 2.0 * r.force_error[0, :, 0, :] if r.force_error is not None else np.zeros(c.shape)
    return TestMassForceData(setup, float(d0), name, turn, force_x, n.astype(np.int64),
                             2.0 * np.abs(c), error)


def test_mass_force_figure(
    setup: Optional[TestMassSetup] = None,
    d0: float = 1.0,
    config: Optional[str] = None,
    *,
    data: Optional[TestMassForceData] = None,
    **kwargs: Any,
) -> "Figure":
    """The force on the sensing axis over one turn (left) and its harmonics along x, y, z
    with their error bars (right, logarithmic).

    Parameters
    ----------
    setup, d0, config
        As :func:`test_mass_force_data` (``setup`` is needed unless ``data`` is given).
    data : TestMassForceData, optional
        Precomputed data.
    **kwargs
        Passed to :func:`test_mass_force_data`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    if data is None:
        if setup is None:
            raise OutOfRangeError("setup is missing: it must be a gravpy.TestMassSetup unless data is given")
        data = test_mass_force_data(setup, d0, config, **kwargs)
    d = data
    fig = new_figure(7.2, 2.8)
    left, right = subplot_axes(fig, 1, 2)
    with Style():
        left.plot(d.turn_deg, d.force_x * 1e12, color=OKABE_ITO["blue"])
        left.set_xlabel(r"rotor angle $\Omega t$ (deg)")
        left.set_ylabel(r"$F_x - F_{x,0}$ (pN)")
        left.set_xticks([0, 90, 180, 270, 360])
        left.set_title(f"{d.config}, d0 = {d.d0 * 1e3:g} mm")
        width = 0.26
        for k, (axis, colour) in enumerate(zip("xyz", ("blue", "vermillion", "bluish_green"))):
            amp = d.amplitude[:, k]
            shown = amp > 0
            right.bar(d.harmonics[shown] + (k - 1) * width, amp[shown] * 1e12, width=width,
                      yerr=d.error[shown, k] * 1e12, color=OKABE_ITO[colour], label=f"$|F_{axis}|$")
        right.set_yscale("log")
        right.set_xticks(d.harmonics)
        right.set_xlabel(r"harmonic $n$ (multiple of the rotation frequency)")
        right.set_ylabel(r"$|F_n|$ (pN)")
        right.legend(frameon=False, loc="upper right")
        right.grid(axis="x", visible=False)
    return fig
