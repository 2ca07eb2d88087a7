"""Numerical error you can see: convergence studies over every resolution axis and the
exact-prism comparison (issue 4; the paper's App. B states its numerical error only as "far
below the measurement errors")."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Iterable, List, Optional, Sequence

import numpy as np

from .resolution import RESOLUTION_AXES, Resolution
from .arguments import checked
from .limits import max_harmonic
from .setups import Setup, paper_setup
from .sweep import sweep
from ..errors import InvalidValueError

if TYPE_CHECKING:
    import pandas
    import xarray

__all__ = ["ConvergenceRow", "ConvergenceStudy", "convergence_study"]


@dataclass(frozen=True)
class ConvergenceRow:
    """Largest relative change of Gamma when one resolution axis changes.

    ``axis`` is a resolution axis refined twofold, ``"coarsened"`` (every axis halved) or
    ``"prism"`` (the bars' exact closed form instead of point masses).
    """

    axis: str
    max_rel_change: float


class ConvergenceStudy(List[ConvergenceRow]):
    """The rows of :func:`convergence_study`, with what they were computed for.

    A list of :class:`ConvergenceRow` (code that treats the study as a list keeps working)
    that also converts as a whole: :meth:`to_xarray` and :meth:`to_dataframe`.

    Parameters
    ----------
    rows : iterable of ConvergenceRow
        One per change.
    setup : Setup
        The setup under study.
    resolution : Resolution
        The resolution under study (the base of every change).
    d0 : sequence of float
        Distances, m.
    configs : sequence of str
        Configurations.
    harmonics : sequence of int
        Harmonics n.

    Attributes
    ----------
    setup, resolution, d0, configs, harmonics
        As the parameters (``d0`` as a tuple of float, m).
    """

    def __init__(self, rows: Iterable[ConvergenceRow], *, setup: Setup, resolution: Resolution,
                 d0: Sequence[float], configs: Sequence[str], harmonics: Sequence[int]) -> None:
        super().__init__(rows)
        self.setup = setup
        self.resolution = resolution
        self.d0 = tuple(float(d) for d in d0)
        self.configs = tuple(configs)
        self.harmonics = tuple(int(n) for n in harmonics)

    def to_xarray(self) -> "xarray.Dataset":
        """The study as a labelled ``xarray.Dataset`` (needs the ``xarray`` extra).

        Returns
        -------
        xarray.Dataset
            Dimension ``axis`` (as the column of :meth:`to_dataframe` and the rows' field; the
            coordinate names the resolution axis refined twofold,
            ``"coarsened"`` or ``"prism"``), variable ``max_rel_change`` (relative, units
            ``"1"``); attributes: ``gravpy_version``, ``setup`` and ``resolution`` (JSON),
            ``d0_m``, ``configs`` and ``harmonics`` (JSON). Every variable has ``units`` and
            ``long_name``.

        Raises
        ------
        gravpy._optional.MissingDependencyError
            An ImportError with the hint ``pip install xarray`` (``pip install ".[xarray]"`` in a checkout) when xarray is missing.
        """
        from .labelled import convergence_dataset

        return convergence_dataset(self)

    def to_dataframe(self) -> "pandas.DataFrame":
        """The study as a tidy ``pandas.DataFrame`` (needs the ``pandas`` extra).

        Returns
        -------
        pandas.DataFrame
            One row per change, columns ``axis`` and ``max_rel_change`` (as ``gravpy
            convergence --json``); ``DataFrame.attrs`` holds the provenance of
            :meth:`to_xarray`.

        Raises
        ------
        gravpy._optional.MissingDependencyError
            An ImportError with the hint ``pip install pandas`` (``pip install ".[pandas]"`` in a checkout) when pandas is missing.
        """
        from .labelled import convergence_dataset_attrs, dataframe

        rows = [{"axis": r.axis, "max_rel_change": r.max_rel_change} for r in self]
        return dataframe(rows, convergence_dataset_attrs(self))


@checked
def convergence_study(
    setup: Optional[Setup] = None,
    d0: Sequence[float] = (0.3, 0.6),
    *,
    resolution: Optional[Resolution] = None,
    configs: Optional[Sequence[str]] = None,
    harmonics: Sequence[int] = (2, 4),
    threads: Optional[int] = None,
) -> ConvergenceStudy:
    """Refine each resolution axis twofold, one at a time, and report how much Gamma moves.

    Also reports the change when every axis is halved (the error estimate of
    :func:`gravpy.sweep`) and, for the bars, the change from point masses to the exact prism.

    Parameters
    ----------
    setup : Setup, optional
        The paper's setup when omitted.
    d0 : sequence of float
        Distances, m.
    resolution : Resolution, optional
        The resolution under study (default: :meth:`Resolution.default`).
    configs : sequence of str, optional
        Configurations (default: all).
    harmonics : sequence of int
        Harmonics.
    threads : int, optional
        Worker threads.

    Returns
    -------
    ConvergenceStudy
        A list of :class:`ConvergenceRow`, one per change: the largest relative change of
        Gamma over the grid; ``to_xarray()`` and ``to_dataframe()`` convert it as a whole.
    """
    s = setup if setup is not None else paper_setup()
    res = resolution if resolution is not None else Resolution.default()

    def gamma(r: Resolution, error_bar: bool = False) -> np.ndarray:
        # Only the resolution under study speaks through its error bar and guard: a variant is
        # a comparison, and the coarsened one's own bar (percents) is not the user's.
        return np.asarray(
            sweep(s, list(d0), configs=configs, harmonics=harmonics, resolution=r, threads=threads,
                  error_bar=error_bar).gamma
        )

    # Build (and so validate) every variant before computing anything.
    variants = [(axis, res.refined(axis)) for axis in RESOLUTION_AXES]
    coarse = res.coarsened()
    if max(harmonics, default=0) > max_harmonic(coarse.angles):
        # Half the angles would put a harmonic at or past the Nyquist harmonic (aliased):
        # the coarsened variant keeps the angles and halves the rest.
        coarse = coarse.replace(angles=res.angles)
    variants.append(("coarsened", coarse))
    if s.bars and res.bar_model == "points":
        variants.append(("prism", res.replace(bar_model="prism")))
    base = gamma(res, error_bar=True)
    driven = np.abs(base) > 0
    if not np.any(driven):
        raise InvalidValueError(
            f"Gamma is zero for harmonics {list(harmonics)} in this setup (half-turn-symmetric "
            "bodies drive even harmonics only): nothing to converge"
        )
    rows = []
    for name, r in variants:
        change = float(np.max(np.abs(gamma(r) - base)[driven] / np.abs(base)[driven]))
        rows.append(ConvergenceRow(name, change))
    return ConvergenceStudy(rows, setup=s, resolution=res, d0=list(d0),
                            configs=list(configs) if configs is not None else s.configuration_names(),
                            harmonics=list(harmonics))
