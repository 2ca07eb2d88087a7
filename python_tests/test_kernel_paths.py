"""The fast and the plain kernel paths, and any thread count, give the same results (issue 3):
bitwise across thread counts, 1e-12 relative across code paths."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np

import gravpy

SCRIPT = (
    "import json, gravpy, numpy as np; "
    "r = gravpy.sweep(d0=[0.29, 0.4, 0.6], harmonics=[2, 4]); "
    "print(json.dumps([[z.real, z.imag] for z in r.gamma.ravel()]))"
)


def _gamma_with_kernel(path: str) -> np.ndarray:
    env = dict(os.environ, GRAVKERNEL_KERNEL=path)
    out = subprocess.run([sys.executable, "-c", SCRIPT], env=env, capture_output=True,
                         text=True, check=True).stdout
    pairs = np.asarray(json.loads(out))
    return pairs[:, 0] + 1j * pairs[:, 1]


def test_portable_and_fast_paths_agree_to_1e_12() -> None:
    fast = _gamma_with_kernel("avx512")  # falls back to the best supported path
    plain = _gamma_with_kernel("portable")
    assert np.max(np.abs(fast - plain) / np.abs(plain)) < 1e-12


def test_results_are_bitwise_identical_for_any_thread_count() -> None:
    runs = [gravpy.sweep(d0=[0.3, 0.5], threads=t).gamma for t in (1, 2, 3)]
    for r in runs[1:]:
        assert np.array_equal(r, runs[0])
