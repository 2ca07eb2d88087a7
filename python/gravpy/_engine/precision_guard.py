"""The warnings and refusals a sweep's numerical error bar drives (docs/design.md, "Error
model"), run once over a whole sweep: also when chunks of it ran on an executor, whose
workers' warnings would not reach the caller from another process."""

from __future__ import annotations

from typing import Optional, Protocol

import numpy as np

from .arrays import ComplexArray, FloatArray, IntArray
from .caller_warnings import NumericalAccuracyWarning, warn_at_caller
from .error_bar import NOISE_CONTENT, RELATIVE_WARNING, harmonic_content, warn_unresolved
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
    unless forced, warn above the threshold. Entries without a bound (an infinite bar, warned
    about by :func:`~gravpy._engine.error_bar.warn_unresolved`) are left out."""
    with np.errstate(divide="ignore", invalid="ignore"):
        relative = np.where(np.isinf(error), 0.0, np.where(error > 0, error / np.abs(gamma), 0.0))
    far = roundoff >= 0.5 * error

    def where(index: tuple[int, ...]) -> str:
        i, j, k = index
        return f"{names[i]}, n = {harmonics[j]}, d0 = {float(d0[k]):g} m"

    # Refused: round-off at or above the value where it also swamps the rotors' harmonic
    # content (the far field). A harmonic that symmetry makes zero is zero within its bar, and
    # a quadrature indicator above the value comes from coarser rules (pessimistic before
    # they converge): both are warned about, not refused.
    noise = (relative >= 1.0) & far & (roundoff >= NOISE_CONTENT * content)
    if noise.any() and not force:
        at = tuple(int(x) for x in np.unravel_index(int(np.argmax(np.where(noise, relative, 0.0))),
                                                    relative.shape))
        raise GravpyError(
            f"d0 = {float(d0[at[2]]):g} m: the numerical error bar of Gamma ({where(at)}) is "
            f"{float(error[at]):.2e} kg/m^2, at least |Gamma| = {abs(complex(gamma[at])):.2e}: "
            "the result is noise from round-off (cancellation in the far field), below any "
            "precision; use a smaller d0, or pass --force (force=True) to report it anyway"
        )
    at = tuple(int(x) for x in np.unravel_index(int(np.argmax(relative)), relative.shape))
    rel = float(relative[at])
    if rel > RELATIVE_WARNING:
        cause = ("round-off (cancellation in the far field)" if far[at]
                 else "discretisation (the resolution has not converged)")
        status = (" (the value is noise)" if far[at] else " (the value may be noise)") if rel >= 1.0 else ""
        warn_at_caller(
            f"the numerical error bar of Gamma reaches {rel:.1e} of |Gamma| at {where(at)}{status}, "
            f"above the accuracy threshold {RELATIVE_WARNING:.0e}: mostly {cause}",
            NumericalAccuracyWarning,
        )
