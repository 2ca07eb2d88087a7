"""The warnings and refusals a sweep's numerical error bar drives (docs/design.md, "Error
model"), run once over a whole sweep: also when chunks of it ran on an executor, whose
workers' warnings would not reach the caller from another process."""

from __future__ import annotations

from typing import Optional, Protocol

import numpy as np

from .arrays import ComplexArray, FloatArray, IntArray
from .caller_warnings import NumericalAccuracyWarning, warn_at_caller
from .. import _gravpy
from .accuracy import accuracy_warning, noise_refusal
from .error_bar import harmonic_content, warn_unresolved
from .resolution import Resolution
from .setups import Setup
from ..errors import GravpyError

__all__ = ["check_precision"]


class _Sweep(Protocol):
    """What the checks read of a :class:`~gravpy._engine.sweep.SweepResult`."""

    @property
    def setup(self) -> Setup: ...
    @property
    def resolution(self) -> Resolution: ...
    @property
    def configs(self) -> tuple[str, ...]: ...
    @property
    def harmonics(self) -> IntArray: ...
    @property
    def d0(self) -> FloatArray: ...
    @property
    def coefficient(self) -> ComplexArray: ...
    @property
    def gamma(self) -> ComplexArray: ...
    @property
    def bar_coefficients(self) -> ComplexArray: ...
    @property
    def gamma_error(self) -> Optional[FloatArray]: ...
    @property
    def gamma_roundoff(self) -> Optional[FloatArray]: ...


def check_precision(result: _Sweep, error_estimate: bool, tolerance: float,
                     force: bool) -> None:
    """The warnings and refusals the error bar drives, once for the whole sweep: no bound
    (:func:`~gravpy._engine.error_bar.warn_unresolved`), then the opt-in full estimate's
    tolerance or the default precision guard (the guard below)."""
    error, roundoff = result.gamma_error, result.gamma_roundoff
    if error is None or roundoff is None:
        return
    names, harmonics = list(result.configs), [int(n) for n in result.harmonics]
    if np.isinf(error).any():
        warn_unresolved(result.setup.to_dict(), result.d0, result.resolution, names, harmonics)
    if error_estimate:
        with np.errstate(divide="ignore", invalid="ignore"):
            relative = np.where(np.isinf(error), 0.0, error / np.abs(result.gamma))
        worst = float(np.max(relative))
        if worst > tolerance:
            warn_at_caller(
                f"estimated relative error of Gamma is {worst:.2e}, above the tolerance "
                f"{tolerance:.0e}: refine the resolution",
                NumericalAccuracyWarning,
            )
        return
    content = harmonic_content(result.gamma, result.coefficient, result.bar_coefficients, names)
    _guard(names, harmonics, result.d0, result.gamma, error, roundoff, content, force)


def _guard(names: list[str], harmonics: list[int], d0: FloatArray, gamma: ComplexArray,
           error: FloatArray, roundoff: FloatArray, content: FloatArray, force: bool) -> None:
    """The default-on precision guard (docs/design.md, "Error model"): refuse round-off noise
    unless forced, warn above the threshold. The decision is gravkernel's
    (``precision_verdict``); entries without a bound (an infinite bar, warned about by
    :func:`~gravpy._engine.error_bar.warn_unresolved`) are left out."""
    gamma_abs = np.abs(gamma)
    noise, warning = _gravpy.precision_verdict(
        np.ascontiguousarray(gamma_abs, dtype=np.float64), np.ascontiguousarray(error, dtype=np.float64),
        np.ascontiguousarray(roundoff, dtype=np.float64), np.ascontiguousarray(content, dtype=np.float64),
    )

    def place(flat: int) -> tuple[str, int, float, tuple[int, ...]]:
        at = tuple(int(x) for x in np.unravel_index(flat, gamma_abs.shape))
        return names[at[0]], harmonics[at[1]], float(d0[at[2]]), at

    if noise is not None and not force:
        name, n, distance, at = place(noise[0])
        raise GravpyError(noise_refusal(name, n, distance, float(error[at]), float(gamma_abs[at])))
    if warning is not None:
        name, n, distance, _ = place(warning[0])
        warn_at_caller(accuracy_warning(name, n, distance, warning[1], warning[2]),
                       NumericalAccuracyWarning)
