"""The precision guard's thresholds and the wording of its refusal and warnings (docs/design.md,
"Error model"), shared by every path that reports them: the sweep's guard over its arrays and
the command line's Table 2, which runs without numpy. The decisions and the thresholds are
gravkernel's (``precision_verdict``, the no-bound mask); this module words them."""

from __future__ import annotations

from .. import _gravpy

__all__ = ["NOISE_CONTENT", "RELATIVE_WARNING", "noise_refusal", "accuracy_warning",
           "unresolved_warning"]

#: Relative error bar of |Gamma| above which a sweep warns (NumericalAccuracyWarning; on the
#: CLI a "gravpy: warning:" line); at or above 1 the result is refused as noise unless forced.
RELATIVE_WARNING: float = _gravpy.RELATIVE_WARNING

#: A result at or below its error bar is refused as noise only where the round-off is also at
#: least this fraction of the rotors' harmonic content (the far field, where every harmonic
#: drowns): a harmonic that symmetry makes zero is then reported as zero within its bar.
NOISE_CONTENT: float = _gravpy.NOISE_CONTENT


def _where(name: str, n: int, d0: float) -> str:
    return f"{name}, n = {n}, d0 = {d0:g} m"


def noise_refusal(name: str, n: int, d0: float, error: float, gamma_abs: float) -> str:
    """The refusal of a value at or below its error bar that is round-off noise."""
    return (
        f"d0 = {d0:g} m: the numerical error bar of Gamma ({_where(name, n, d0)}) is "
        f"{error:.2e} kg/m^2, at least |Gamma| = {gamma_abs:.2e}: "
        "the result is noise from round-off (cancellation in the far field), below any "
        "precision; use a smaller d0, or pass --force (force=True) to report it anyway"
    )


def accuracy_warning(name: str, n: int, d0: float, relative: float, roundoff_dominated: bool) -> str:
    """The warning of the value with the largest relative error bar, above the threshold."""
    cause = ("round-off (cancellation in the far field)" if roundoff_dominated
             else "discretisation (the resolution has not converged)")
    status = ""
    if relative >= 1.0:
        status = " (the value is noise)" if roundoff_dominated else " (the value may be noise)"
    return (
        f"the numerical error bar of Gamma reaches {relative:.1e} of |Gamma| at "
        f"{_where(name, n, d0)}{status}, above the accuracy threshold {RELATIVE_WARNING:.0e}: "
        f"mostly {cause}"
    )


def unresolved_warning(name: str, n: int, d0: float, count: int, size: int, clearance: float,
                       spacing: float) -> str:
    """The warning of values without an error bound: a point body nearer the detector than
    half its node spacing."""
    return (
        f"Gamma has no numerical error bound (its accuracy is unknown) at {name}, "
        f"n = {n}, d0 = {d0:g} m ({count} of {size} values): a point body passes "
        f"{1e3 * clearance:.3g} mm from the detector, nearer than half its node spacing "
        f"({1e3 * spacing:.3g} mm), which cannot resolve it; use more detector_length cells or "
        "a higher order (--detector-cells, --detector-order), or a larger d0"
    )
