"""The paper's derived results: Table 2, the harmonic spectrum (Fig. 2a) and the energy
comparison of App. C."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Iterable, List, Optional, Sequence

import numpy as np
import numpy.typing as npt

from .. import _gravpy
from .._engine.arrays import FloatArray
from .._engine.arguments import checked, real_array
from .._engine.limits import MAX_D0_COUNT, check_harmonic
from .fits import FitMethod, fit_power_law
from .table2_plain import PAPER_TABLE2, table2_rows
from .._engine.resolution import Resolution
from .._engine.setups import Setup, paper_setup
from .._engine.sweep import sweep

if TYPE_CHECKING:
    import pandas
    import xarray

__all__ = [
    "TABLE2_DISTANCES",
    "PAPER_TABLE2",
    "Table2Row",
    "Table2",
    "table2",
    "SpectrumLine",
    "spectrum",
    "gravitational_wave_power",
]

#: Distances of the Table 2 fit: 300 to 600 mm in 10 mm steps (the paper: "between 300 and
#: 600 mm"; its exact grid is not given).
TABLE2_DISTANCES: npt.NDArray[np.float64] = np.round(np.linspace(0.300, 0.600, 31), 12)

@dataclass(frozen=True)
class Table2Row:
    """One cell of Table 2: the power law |Gamma| = gamma / d0^exponent."""

    config: str
    harmonic: int
    exponent: float
    gamma: float
    r2: float


class Table2(List[Table2Row]):
    """The rows of :func:`table2`, with what they were fitted from.

    A list of :class:`Table2Row` (code that treats the table as a list keeps working) that
    also converts as a whole: :meth:`to_xarray` and :meth:`to_dataframe`.

    Parameters
    ----------
    rows : iterable of Table2Row
        One per (configuration, harmonic).
    setup : Setup
        The setup.
    resolution : Resolution
        The resolution of the sweep.
    d0 : array_like
        Distances of the fit, m.
    method : {"nonlinear", "loglog"}
        The fit.

    Attributes
    ----------
    setup, resolution, method
        As the parameters.
    d0 : ndarray
        Distances of the fit, m.
    """

    def __init__(self, rows: Iterable[Table2Row], *, setup: Setup, resolution: Resolution,
                 d0: npt.ArrayLike, method: FitMethod) -> None:
        super().__init__(rows)
        self.setup = setup
        self.resolution = resolution
        self.d0 = np.array(d0, dtype=np.float64)
        self.method = method

    def to_xarray(self) -> "xarray.Dataset":
        """The table as a labelled ``xarray.Dataset`` (needs the ``xarray`` extra).

        Returns
        -------
        xarray.Dataset
            Dimensions ``config`` and ``harmonic``; variables ``exponent`` (a), ``gamma``
            (the prefactor, kg m^(a-2)), ``r2`` and ``paper_exponent`` (the paper's a, NaN
            where it has none), each with ``units`` and ``long_name``; attributes
            ``gravpy_version``, ``setup`` and ``resolution`` (JSON), ``fit_method`` and
            ``d0_m`` (JSON: the distances of the fit, m).

        Raises
        ------
        gravpy._optional.MissingDependencyError
            An ImportError with the hint ``pip install xarray`` (``pip install ".[xarray]"`` in a checkout) when xarray is missing.
        """
        from . import labelled

        return labelled.table2_dataset(self, PAPER_TABLE2)

    def to_dataframe(self) -> "pandas.DataFrame":
        """The table as a tidy ``pandas.DataFrame`` (needs the ``pandas`` extra).

        Returns
        -------
        pandas.DataFrame
            One row per (configuration, harmonic): ``config``, ``harmonic``, ``exponent``,
            ``gamma`` and ``r2`` (the rows of ``gravpy table2 --out FILE.csv``); the
            provenance of :meth:`to_xarray` in ``DataFrame.attrs``.

        Raises
        ------
        gravpy._optional.MissingDependencyError
            An ImportError with the hint ``pip install pandas`` (``pip install ".[pandas]"`` in a checkout) when pandas is missing.
        """
        from . import labelled

        return labelled.table2_dataframe(self)


@checked
def table2(
    setup: Optional[Setup] = None,
    *,
    d0: Optional[npt.ArrayLike] = None,
    resolution: Optional[Resolution] = None,
    configs: Optional[Sequence[str]] = None,
    harmonics: Sequence[int] = (2, 4),
    method: FitMethod = "nonlinear",
    threads: Optional[int] = None,
    progress: bool = False,
    force: bool = False,
) -> Table2:
    """Power-law fits of |Gamma| over d0 for every configuration and harmonic (Table 2).

    Each bar is computed once per distance; all configurations come from superposition.

    Parameters
    ----------
    setup : Setup, optional
        The paper's setup when omitted.
    d0 : array_like, optional
        Distances of the fit, m (default: :data:`TABLE2_DISTANCES`, 300..600 mm).
    resolution : Resolution, optional
        Numerical resolution (default: :meth:`Resolution.default`).
    configs : sequence of str, optional
        Configurations (default: all of the setup's).
    harmonics : sequence of int
        Harmonics n.
    method : {"nonlinear", "loglog"}
        The fit (:func:`gravpy.fit_power_law`; the paper's is ``"nonlinear"``).
    threads : int, optional
        Worker threads.
    progress : bool
        Show a progress bar.
    force : bool
        Compute even when the cost estimate is over the budget (see :func:`gravpy.sweep`).

    Returns
    -------
    Table2
        A list of :class:`Table2Row`, one per (configuration, harmonic), configurations
        first; ``to_xarray()`` and ``to_dataframe()`` convert it as a whole.
    """
    distances = TABLE2_DISTANCES if d0 is None else real_array("d0", d0)
    setup = setup if setup is not None else paper_setup()
    resolution = resolution if resolution is not None else Resolution.default()
    if distances.ndim == 1 and 0 < distances.size <= MAX_D0_COUNT:  # else the sweep words it
        # The extension's Table 2 (sweep, error bar, guard and fits in one call), which the
        # command line also runs, so both give the same bits.
        plain = table2_rows(setup, distances.tolist(), resolution, method, threads, force,
                            configs=configs, harmonics=harmonics, progress=progress)
        if plain is not None:
            rows = [Table2Row(*row) for row in plain]
            return Table2(rows, setup=setup, resolution=resolution,
                          d0=np.ascontiguousarray(distances, dtype=np.float64), method=method)
    return general_table2(setup, distances, resolution, configs, harmonics, method, threads,
                          progress, force)


def general_table2(setup: Setup, distances: FloatArray, resolution: Resolution,
                   configs: Optional[Sequence[str]], harmonics: Sequence[int], method: FitMethod,
                   threads: Optional[int], progress: bool, force: bool) -> Table2:
    """:func:`table2` through a sweep and :func:`gravpy.fit_power_law` per row: where the
    extension's Table 2 does not apply (a fit that fails, a count over the cap), this words
    the error as the sweep and the fit do."""
    result = sweep(
        setup,
        distances,
        configs=configs,
        harmonics=harmonics,
        resolution=resolution,
        threads=threads,
        progress=progress,
        force=force,
    )
    rows = []
    for i, config in enumerate(result.configs):
        for j, n in enumerate(result.harmonics.tolist()):
            fit = fit_power_law(result.d0, np.abs(result.gamma[i, j]), method=method)
            rows.append(Table2Row(config, n, fit.exponent, fit.gamma, fit.r2))
    return Table2(rows, setup=result.setup, resolution=result.resolution, d0=result.d0, method=method)


@dataclass(frozen=True)
class SpectrumLine:
    """Harmonic n of the modal force: amplitude |F_n| (N) and its ratio to the static |F_0|."""

    harmonic: int
    amplitude: float
    ratio: float


@checked
def spectrum(
    setup: Optional[Setup] = None,
    d0: float = 0.3,
    config: str = "CCW-CW",
    *,
    max_harmonic: int = 16,
    resolution: Optional[Resolution] = None,
    threads: Optional[int] = None,
) -> list[SpectrumLine]:
    """Amplitudes of harmonics 0..max_harmonic and their ratio to the static value (Fig. 2a).

    Parameters
    ----------
    setup : Setup, optional
        The paper's setup when omitted.
    d0 : float
        Distance, m.
    config : str
        Configuration.
    max_harmonic : int
        Highest harmonic n.
    resolution : Resolution, optional
        Numerical resolution.
    threads : int, optional
        Worker threads.

    Returns
    -------
    list of SpectrumLine
        n = 0 (the static modal force |F_0|, ratio 1) to ``max_harmonic``.
    """
    angles = (resolution if resolution is not None else Resolution.default()).angles
    check_harmonic("max_harmonic", max_harmonic, angles)
    result = sweep(
        setup,
        [d0],
        configs=[config],
        harmonics=range(1, max_harmonic + 1),
        resolution=resolution,
        threads=threads,
        # Its lines are ratios to the static force, and odd lines of symmetric bars are zero:
        # a spectrum reports them as computed rather than refusing them as noise.
        error_bar=False,
    )
    static = abs(float(result.static_force[0, 0]))
    lines = [SpectrumLine(0, static, 1.0)]
    for j, n in enumerate(result.harmonics.tolist()):
        amp = float(result.force_amplitude[0, j, 0])
        lines.append(SpectrumLine(n, amp, amp / static))
    return lines


@checked
def gravitational_wave_power(
    setup: Optional[Setup] = None, bar: int = 0, omega: Optional[float] = None
) -> float:
    """GW luminosity 32/5 G/c^5 Omega^6 I_z^2 of one bar (paper App. C, Eq. 5), W.

    Parameters
    ----------
    setup : Setup, optional
        The paper's setup when omitted.
    bar : int
        Index of the rotor (bars first, then bodies).
    omega : float, optional
        Rotation rate Omega, rad/s; default half the detector's resonance, the paper's n = 2
        excitation.

    Returns
    -------
    float
        The luminosity, W (paper: about 4.2e-43 W).
    """
    s = setup if setup is not None else paper_setup()
    w = omega if omega is not None else 0.5 * s.angular_frequency
    return _gravpy.gravitational_wave_power(s.to_dict(), bar, float(w))
