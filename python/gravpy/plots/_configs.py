"""Which configurations a figure shows, and the same-direction phase reference the paper
measures phases from (Fig. 2c, Fig. 4)."""

from __future__ import annotations

from typing import Optional, Sequence

import numpy as np

from .._engine.arrays import ComplexArray, FloatArray
from .._engine.setups import Setup
from ..errors import ConfigurationError, MissingValueError

__all__ = ["same_direction", "circular_mean", "check_configs"]


def same_direction(setup: Setup) -> list[str]:
    """The configurations in which every rotor turns, all the same way."""
    n = setup.rotor_count
    return ["-".join(["CCW"] * n), "-".join(["CW"] * n)]


def circular_mean(values: ComplexArray, axis: int = 0) -> FloatArray:
    """The phase (rad) of the mean of unit phasors along ``axis``."""
    return np.asarray(np.angle(np.sum(values / np.abs(values), axis=axis)), dtype=np.float64)


def check_configs(setup: Setup, configs: Optional[Sequence[str]], default: list[str]) -> list[str]:
    names = list(configs) if configs is not None else default
    allowed = setup.configuration_names()
    for c in names:
        if c not in allowed:
            raise ConfigurationError(f"config = {c!r} is not allowed: this setup has {allowed}")
    if not names:
        raise MissingValueError("configs must not be empty")
    return names
