"""gravpy keeps working in a process forked after it was used (multiprocessing's default
start method on Linux), instead of waiting forever on thread pools that the fork left
without threads (issue 8)."""

from __future__ import annotations

import multiprocessing as mp
import sys

import numpy as np
import pytest

import gravpy


def _gamma(d0: float) -> complex:
    r = gravpy.sweep(d0=[d0], configs=["CCW-CW"], harmonics=[2],
                     resolution=gravpy.Resolution.paper())
    return complex(r.gamma[0, 0, 0])


@pytest.mark.skipif(sys.platform != "linux", reason="fork is the Linux default")
def test_a_forked_child_computes_the_same_numbers() -> None:
    parent = _gamma(0.3)  # the parent has built its pools before the fork
    ctx = mp.get_context("fork")
    with ctx.Pool(2) as pool:
        result = pool.map_async(_gamma, [0.3, 0.4])
        children = result.get(timeout=60)
    assert children[0] == parent
    assert np.isfinite(children[1])
