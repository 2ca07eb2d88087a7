"""The setup fields an uncertain input can name (``"detector.length"``, ``"bars[1].x"``,
``"misalignment_deg"``), and a setup with them perturbed: the model inputs of
:mod:`gravpy.analysis.uncertainty` and :mod:`gravpy.analysis.linear_uncertainty`."""

from __future__ import annotations

import copy
import re
from typing import Any, Optional, Sequence
from ..errors import InvalidValueError, OutOfRangeError

__all__ = ["locate_input", "perturbed_setup"]

_DETECTOR_FIELDS = ("length", "width", "height", "mass")
_BAR_FIELDS = (
    "length", "width", "height", "mass", "x", "z",
    "phase_offset_deg", "eccentricity_x", "eccentricity_y",
)
_TOP_FIELDS = ("misalignment_deg",)
_NAME = re.compile(r"^(?:detector\.(\w+)|bars\[(\d+)\]\.(\w+)|(\w+))$")


def locate_input(name: str, n_bars: int) -> tuple[Optional[int], str, str]:
    """(bar index or None, part, field) of an input name; ValueError when it is not a
    perturbable setup field."""
    m = _NAME.match(name)
    if m is None:
        raise InvalidValueError(f"input name {name!r} is not allowed: use 'detector.<field>', "
                         f"'bars[<i>].<field>' or {list(_TOP_FIELDS)}")
    det, bar, bar_field, top = m.groups()
    if det is not None:
        if det not in _DETECTOR_FIELDS:
            raise InvalidValueError(f"input {name!r}: detector field must be one of {list(_DETECTOR_FIELDS)} "
                             "(resonance frequency, stiffness and Q are measured and kept fixed)")
        return None, "detector", det
    if bar is not None:
        i = int(bar)
        if i >= n_bars:
            raise OutOfRangeError(f"input {name!r}: bar index must be from 0 to {n_bars - 1}")
        if bar_field not in _BAR_FIELDS:
            raise InvalidValueError(f"input {name!r}: bar field must be one of {list(_BAR_FIELDS)}")
        return i, "bars", bar_field
    if top not in _TOP_FIELDS:
        raise InvalidValueError(f"input name {name!r} is not allowed: use 'detector.<field>', "
                         f"'bars[<i>].<field>' or {list(_TOP_FIELDS)}")
    return None, "", top


def perturbed_setup(
    setup: dict[str, Any], names: Sequence[str], deltas: Sequence[float]
) -> dict[str, Any]:
    """A copy of a setup in dict form with ``deltas`` added to the fields ``names``."""
    out = copy.deepcopy(setup)
    n_bars = len(out["bars"])
    for name, delta in zip(names, deltas):
        bar, part, field = locate_input(name, n_bars)
        target = out["bars"][bar] if bar is not None else (out[part] if part else out)
        target[field] = float(target.get(field, 0.0)) + float(delta)
    return out
