"""What a measurement's values may be, and the guard that keeps a G estimate finite
(:mod:`gravpy.analysis.estimate`): one absurd row (an amplitude of 1e308) made every product of
Eq. 2 infinite and the whole campaign's G NaN, reported with exit status 0."""

from __future__ import annotations

import math
from typing import Any

from ..errors import NumericalError, OutOfRangeError

__all__ = ["MEASUREMENT_MAXIMA", "check_finite", "check_ranges", "label_of"]

#: The largest value each measured quantity may have, with its unit: orders of magnitude
#: above any resonant detector (the paper's: v_b0 ~ 3e-8 m/s, Q ~ 4.5e4, f0 ~ 43 Hz), and low
#: enough that Eq. 2 and the relative uncertainties stay finite in floating point (a value of
#: 1e308 made every product inf and the whole campaign's G NaN).
MEASUREMENT_MAXIMA: dict[str, tuple[float, str]] = {
    "d0": (1e7, "m"),
    "amplitude": (1.0, "m/s"),
    "q": (1e12, ""),
    "f0_hz": (1e6, "Hz"),
    "amplitude_su": (1.0, "m/s"),
    "q_su": (1e12, ""),
    "f0_hz_su": (1e6, "Hz"),
    "d0_su": (1.0, "m"),
}

#: The fields that must be > 0, and those that must be >= 0 (their uncertainties).
_POSITIVE = ("d0", "amplitude", "q", "f0_hz")
_NON_NEGATIVE = ("amplitude_su", "q_su", "f0_hz_su", "d0_su")


def check_ranges(m: Any) -> None:
    """Raise :class:`~gravpy.errors.OutOfRangeError` naming the first field of the
    measurement ``m`` that is not finite or outside its range."""
    for name in _POSITIVE + _NON_NEGATIVE + ("phase_deg",):
        value = getattr(m, name)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise OutOfRangeError(f"{name} = {value!r} is not allowed: it must be a finite number")
    for name in _POSITIVE + _NON_NEGATIVE:
        value, (high, unit) = getattr(m, name), MEASUREMENT_MAXIMA[name]
        low_ok, low = (value > 0, "> 0") if name in _POSITIVE else (value >= 0, ">= 0")
        if not (low_ok and value <= high):
            raise OutOfRangeError(
                f"{name} = {value!r} is not allowed: it must be {low} and at most {high:g}"
                + (f" {unit}" if unit else "")
            )


def label_of(m: Any) -> str:
    """`` (label)`` of a measurement that has one, for messages."""
    return f" ({m.label})" if m.label else ""


def check_finite(what: str, values: dict[str, float], hint: str) -> None:
    """Raise :class:`~gravpy.errors.NumericalError` naming ``what`` and the first of
    ``values`` that is not a finite number."""
    for name, value in values.items():
        if not math.isfinite(value):
            raise NumericalError(f"{what}: {name} is {value:.6g}, not a finite number; {hint}")
