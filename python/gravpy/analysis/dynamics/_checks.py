"""Argument checks shared by the dynamics modules: a one-line error naming the argument
(:class:`~gravpy.errors.ArgumentTypeError` for a wrong type, else
:class:`~gravpy.errors.OutOfRangeError`; both are ``ValueError``)."""

from __future__ import annotations

import math
from typing import Optional

import numpy as np

from ...errors import ArgumentTypeError, OutOfRangeError


def checked_real(name: str, value: object, *, positive: bool = False, allow_zero: bool = False) -> float:
    """``value`` as a finite float (``> 0`` with ``positive``, ``>= 0`` with ``allow_zero`` too)."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ArgumentTypeError(f"{name} = {value!r} is not allowed: it must be a real number")
    v = float(value)
    if not math.isfinite(v):
        raise OutOfRangeError(f"{name} = {v} is not allowed: it must be finite")
    if positive and not (v > 0 or (allow_zero and v == 0)):
        bound = ">= 0" if allow_zero else "> 0"
        raise OutOfRangeError(f"{name} = {v} is not allowed: it must be {bound}")
    return v


def checked_integer(name: str, value: object, lo: int, hi: Optional[int] = None) -> int:
    """``value`` as an int from ``lo`` to ``hi`` (no upper bound when ``hi`` is None)."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ArgumentTypeError(f"{name} = {value!r} is not allowed: it must be an integer")
    v = int(value)
    if v < lo or (hi is not None and v > hi):
        upper = f" and <= {hi}" if hi is not None else ""
        raise OutOfRangeError(f"{name} = {v} is not allowed: it must be an integer >= {lo}{upper}")
    return v
