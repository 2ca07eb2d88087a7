"""Thread safety and determinism: concurrent Python threads, worker-thread counts, progress."""

from __future__ import annotations

import dataclasses
from concurrent.futures import ThreadPoolExecutor
from typing import Any, Optional

import numpy as np
import pytest

import gravpy
from gravpy import Resolution, Setup, SweepResult

FIELDS = ("coefficient", "gamma", "velocity", "power", "static_force", "bar_coefficients")


def _jobs(paper: Setup) -> list[dict[str, Any]]:
    """Eight different sweeps (setups, distances, harmonics, resolutions, thread counts)."""
    heavy = paper.replace(bars=tuple(dataclasses.replace(b, mass=2 * b.mass) for b in paper.bars))
    coarse = Resolution.default().replace(angles=32)
    threads: list[Optional[int]] = [None, 1, 2, None, 1, 2, None, 2]
    jobs = []
    for i in range(8):
        jobs.append(
            dict(
                setup=heavy if i % 3 == 2 else paper,
                d0=[0.3 + 0.01 * i, 0.41, 0.52 + 0.005 * i, 0.6],
                harmonics=[2, 4] if i % 2 else [2, 4, 6],
                resolution=coarse if i % 4 == 3 else None,
                threads=threads[i],
            )
        )
    return jobs


def _run(job: dict[str, Any]) -> SweepResult:
    return gravpy.sweep(**job)


def _assert_identical(a: SweepResult, b: SweepResult) -> None:
    assert a.configs == b.configs
    np.testing.assert_array_equal(a.d0, b.d0)
    for name in FIELDS:
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)


def test_sweeps_from_eight_python_threads_match_serial(paper: Setup) -> None:
    jobs = _jobs(paper)
    serial = [_run(job) for job in jobs]
    with ThreadPoolExecutor(max_workers=8) as pool:
        concurrent = list(pool.map(_run, jobs))
    for a, b in zip(serial, concurrent):
        _assert_identical(a, b)
    # The jobs really differ (a mix-up between threads would be visible).
    gammas = [r.gamma[:, :2, :].tobytes() for r in serial]
    assert len(set(gammas)) == len(gammas)


def test_same_sweep_from_eight_threads_at_once(paper: Setup) -> None:
    job = dict(setup=paper, d0=[0.3, 0.35, 0.4, 0.5, 0.6], harmonics=[2, 4])
    reference = _run(job)
    with ThreadPoolExecutor(max_workers=8) as pool:
        results = list(pool.map(lambda _: _run(job), range(8)))
    for r in results:
        _assert_identical(r, reference)


@pytest.mark.parametrize("threads", [1, 2, 3, 8])
def test_worker_threads_do_not_change_results(paper: Setup, threads: int) -> None:
    d0 = np.linspace(0.3, 0.6, 7)
    reference = gravpy.sweep(paper, d0, harmonics=[2, 4], threads=1)
    _assert_identical(gravpy.sweep(paper, d0, harmonics=[2, 4], threads=threads), reference)


def test_progress_bar_does_not_change_results(paper: Setup, capsys: pytest.CaptureFixture[str]) -> None:
    d0 = [0.3, 0.4, 0.5]
    _assert_identical(
        gravpy.sweep(paper, d0, harmonics=[2], progress=True),
        gravpy.sweep(paper, d0, harmonics=[2]),
    )


def test_distance_forms_are_equivalent(paper: Setup) -> None:
    scalar = gravpy.sweep(paper, 0.3, harmonics=[2])
    listed = gravpy.sweep(paper, [0.3], harmonics=[2])
    array = gravpy.sweep(paper, np.array([0.3]), harmonics=[2])
    _assert_identical(scalar, listed)
    _assert_identical(scalar, array)
    assert scalar.gamma.shape == (8, 1, 1)
    # Each distance is computed independently of the others on the grid.
    grid = gravpy.sweep(paper, [0.6, 0.3, 0.45], harmonics=[2])
    np.testing.assert_array_equal(grid.gamma[:, :, 1], scalar.gamma[:, :, 0])


def test_records_match_arrays(paper_sweep: SweepResult) -> None:
    records = paper_sweep.records()
    assert len(records) == paper_sweep.gamma.size
    for rec in records:
        i, j = paper_sweep.index(rec["config"], rec["harmonic"])
        k = int(np.flatnonzero(paper_sweep.d0 == rec["d0"])[0])
        assert rec["power"] == paper_sweep.power[i, j, k]
        assert rec["gamma_abs"] == abs(paper_sweep.gamma[i, j, k])
