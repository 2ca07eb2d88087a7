"""Distance laws: the power-law fit |Gamma| = gamma / d0^a (paper Eq. 2, Table 2) and linear
phase interpolation (App. B)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, Union

import numpy as np
import numpy.typing as npt

from .. import _gravpy
from .._engine.arrays import FloatArray
from .._engine.arguments import checked, real_array
from ..errors import InvalidValueError, OutOfRangeError

__all__ = ["PowerLawFit", "fit_power_law", "interpolate_phase"]

FitMethod = Literal["nonlinear", "loglog"]


@dataclass(frozen=True)
class PowerLawFit:
    """y = gamma / d0**exponent, with R^2 computed on the linear scale.

    ``method`` is ``"nonlinear"`` (least squares on the linear scale, as MATLAB's ``power1``
    fit behind the paper's Table 2) or ``"loglog"`` (linear regression of log y on log d0).
    """

    gamma: float
    exponent: float
    r2: float
    method: str

    def __call__(self, d0: Union[float, FloatArray]) -> FloatArray:
        """The fitted law at ``d0``."""
        return np.asarray(self.gamma * real_array("d0", d0) ** (-self.exponent))


def _check(d0: FloatArray, y: FloatArray) -> None:
    if d0.ndim != 1 or d0.shape != y.shape or d0.size < 3:
        raise InvalidValueError(
            f"d0 and values must be 1-D of the same length >= 3, got {d0.shape} and {y.shape}"
        )
    if not (np.all(np.isfinite(d0)) and np.all(d0 > 0)):
        raise OutOfRangeError("d0 must be finite and > 0 m")
    # Distinct values counted on the sorted array: np.unique would import numpy.ma (a
    # noticeable share of `gravpy table2`'s start-up) for its masked-array check.
    if np.count_nonzero(np.diff(np.sort(d0))) + 1 < 3:
        raise InvalidValueError("d0 must hold at least 3 different distances for a power-law fit")
    if not (np.all(np.isfinite(y)) and np.all(y > 0)):
        raise OutOfRangeError("values must be finite and > 0 for a power-law fit")


@checked
def fit_power_law(
    d0: npt.ArrayLike, values: npt.ArrayLike, method: FitMethod = "nonlinear"
) -> PowerLawFit:
    """Fit ``values = gamma / d0**a``.

    Parameters
    ----------
    d0 : array_like
        Distances, m.
    values : array_like
        Positive amplitudes, e.g. ``abs(gamma)``.
    method : {"nonlinear", "loglog"}
        ``"nonlinear"``: least squares on the linear scale (the paper's Table 2), solved by
        variable projection from the log-log solution: gamma in closed form for each a, and a
        1-D root find for a (Brent's method; the same minimum as ``scipy.optimize.curve_fit``
        to 1e-9, without scipy). ``"loglog"``: ordinary least squares in log-log, which
        weights far distances more and gives visibly different exponents.

    Returns
    -------
    PowerLawFit
    """
    x = real_array("d0", d0)
    if np.iscomplexobj(values):
        raise InvalidValueError("values must be real amplitudes (take abs() of complex Gamma first)")
    y = real_array("values", values)
    _check(x, y)
    if method not in ("nonlinear", "loglog"):
        raise InvalidValueError(f"method = {method!r} is not allowed: use 'nonlinear' or 'loglog'")
    # The fit itself is gravkernel's (numerics::power_law), for Rust callers and Python alike.
    gamma, exponent, r2 = _gravpy.fit_power_law(x.tolist(), y.tolist(), method)
    return PowerLawFit(gamma=gamma, exponent=exponent, r2=r2, method=method)


@checked
def interpolate_phase(
    d0: npt.ArrayLike, phase: npt.ArrayLike, at: Union[float, npt.ArrayLike]
) -> FloatArray:
    """Linear interpolation of a phase (rad) in d0, unwrapped first so it never jumps by 2 pi.

    Parameters
    ----------
    d0 : array_like
        Distances of the samples, m (any order).
    phase : array_like
        Phases at ``d0``, rad.
    at : float or array_like
        Where to interpolate, m.

    Returns
    -------
    ndarray
        The interpolated phase, rad (unwrapped: it may lie outside -pi..pi).
    """
    x = real_array("d0", d0)
    phases = real_array("phase", phase)
    if x.ndim != 1 or x.shape != phases.shape or x.size == 0:
        raise InvalidValueError(f"d0 and phase must be 1-D of the same length, got {x.shape} and {phases.shape}")
    order = np.argsort(x)
    # Unwrap along increasing d0: unwrapping in the caller's order breaks for unsorted input.
    p = np.unwrap(phases[order])
    return np.asarray(np.interp(real_array("at", at), x[order], p))
