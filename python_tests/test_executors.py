"""Scale-out: map_chunks and sweeps on executors give the local result, bit for bit, in order;
Ctrl-C cancels; a LocalCluster runs the same QMC as the local run."""

from __future__ import annotations

import concurrent.futures
import dataclasses
import multiprocessing
import threading
import warnings
from typing import Any, Iterator

import numpy as np
import pytest

import gravpy
from gravpy._engine import executors
from gravpy._engine.caller_warnings import NumericalAccuracyWarning
from gravpy._engine.sweep import chunked_sweep
from gravpy.analysis.uncertainty import model_uncertainty

from _support import COARSE, UnpicklableWarning, forced_in_worker, warn_in_worker, warn_unpicklably

SWEEP_FIELDS = ("coefficient", "gamma", "velocity", "force_amplitude", "force_phase",
                "static_force", "bar_coefficients", "d0")
QMC = dict(samples=16, d0=[0.30, 0.36, 0.42], configs=["CCW-CW", "CCW-CCW"], chunk_size=4)


def _same_sweep(a: gravpy.SweepResult, b: gravpy.SweepResult) -> None:
    for name in SWEEP_FIELDS:
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert a.configs == b.configs and np.array_equal(a.harmonics, b.harmonics)


@pytest.fixture(scope="module")
def local_qmc() -> gravpy.UncertaintyResult:
    return model_uncertainty(**QMC)  # type: ignore[arg-type]


def test_map_chunks_keeps_order_on_every_executor() -> None:
    chunks = [tuple(range(k, k + 3)) for k in range(0, 30, 3)]
    expected = [sum(c) for c in chunks]
    assert executors.map_chunks(sum, chunks) == expected
    with concurrent.futures.ThreadPoolExecutor(3) as pool:
        assert executors.map_chunks(sum, chunks, executor=pool, progress=True) == expected


def test_chunked() -> None:
    assert [list(r) for r in executors.chunked(5, 2)] == [[0, 1], [2, 3], [4]]
    assert executors.chunked(0, 3) == []
    with pytest.raises(ValueError, match="chunk_size"):
        executors.chunked(5, 0)


def test_rejects_what_is_not_an_executor() -> None:
    with pytest.raises(TypeError, match="executor"):
        executors.map_chunks(sum, [(1,)], executor="local")
    with pytest.raises(TypeError, match="executor"):
        model_uncertainty(samples=2, d0=[0.3], configs=["CCW-CW"], executor=4)


def test_forking_process_pool_works() -> None:
    """The extension builds fresh thread pools in a forked child (the parent's have no
    threads there), so the Linux default start method is fine."""
    gravpy.sweep(d0=[0.3], configs=["CCW-CW"], harmonics=[2])  # pools exist before the fork
    with concurrent.futures.ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("fork")) as pool:
        assert executors.map_chunks(sum, [(1, 2)], executor=pool) == [3]


def test_keyboard_interrupt_cancels_pending_chunks() -> None:
    ran: list[int] = []
    gate = threading.Event()

    def work(i: int) -> int:
        if i == 0:
            raise KeyboardInterrupt
        ran.append(i)
        gate.wait(5)
        return i

    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        with pytest.raises(KeyboardInterrupt):
            executors.map_chunks(work, list(range(20)), executor=pool)
        gate.set()
    # The one worker may have picked up chunk 1 before the cancel; none after it ran.
    assert ran in ([], [1]), ran


def test_local_keyboard_interrupt_propagates() -> None:
    def work(i: int) -> int:
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        executors.map_chunks(work, [1, 2], progress=True)


def test_sweep_on_threads_is_the_local_sweep() -> None:
    d0 = np.linspace(0.3, 0.6, 7)
    local = gravpy.sweep(d0=d0, resolution=COARSE)
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        split = chunked_sweep(d0=d0, resolution=COARSE, executor=pool, chunk_size=2)
        via_sweep = gravpy.sweep(d0=d0, resolution=COARSE, executor=pool, mode="bending2")
    _same_sweep(local, split)
    assert split.setup == local.setup and split.resolution == local.resolution
    # gravpy.sweep(executor=...) goes the same way and passes its options on.
    _same_sweep(gravpy.sweep(d0=d0, resolution=COARSE, mode="bending2"), via_sweep)
    assert via_sweep.mode == "bending2"


def test_qmc_on_a_spawned_process_pool_is_bit_identical(local_qmc: gravpy.UncertaintyResult) -> None:
    with concurrent.futures.ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        remote = model_uncertainty(executor=pool, **QMC)  # type: ignore[arg-type]
    assert np.array_equal(remote.gamma_samples, local_qmc.gamma_samples)
    assert np.array_equal(remote.gamma_rel_su, local_qmc.gamma_rel_su)


@pytest.fixture(scope="module")
def dask_client() -> Iterator[Any]:
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        yield client


def test_qmc_and_sweep_on_a_dask_local_cluster_are_bit_identical(
    dask_client: Any, local_qmc: gravpy.UncertaintyResult
) -> None:
    remote = model_uncertainty(executor=dask_client, progress=True, **QMC)  # type: ignore[arg-type]
    for f in dataclasses.fields(remote):
        a, b = getattr(remote, f.name), getattr(local_qmc, f.name)
        if isinstance(a, np.ndarray):
            assert np.array_equal(a, b), f.name
    d0 = np.linspace(0.3, 0.6, 5)
    _same_sweep(gravpy.sweep(d0=d0, resolution=COARSE),
                chunked_sweep(d0=d0, resolution=COARSE, executor=dask_client, chunk_size=2))


def _warnings_of(call: Any) -> tuple[list[str], Any]:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = call()
    return [str(w.message) for w in caught if issubclass(w.category, NumericalAccuracyWarning)], result


def _refusal_of(call: Any) -> str:
    with pytest.raises(gravpy.errors.GravpyError) as refused:
        call()
    return str(refused.value)


def test_the_error_bar_warns_and_refuses_once_whatever_ran_the_chunks() -> None:
    """The warnings and refusals of the error bar are the local sweep's, once for the whole
    sweep, when chunks of it ran elsewhere: in worker processes, a chunk's warning would not
    reach the caller, and each chunk would name its own worst entry."""
    d0 = np.linspace(0.3, 0.6, 7)
    local_warnings, local = _warnings_of(lambda: gravpy.sweep(d0=d0, resolution=COARSE))
    assert len(local_warnings) == 1  # the coarse resolution has not converged
    # Two distances in the far field's round-off noise. Which of them is the worst is the
    # noise's choice: order them so that it comes last, in the last chunk, where a guard that
    # ran per chunk would already have refused the other one.
    noise = [1e4, 2e4]
    first = _refusal_of(lambda: gravpy.sweep(d0=[0.3, *noise], configs=["CW-CCW"], harmonics=[2]))
    worst = next(d for d in noise if first.startswith(f"d0 = {d:g} m"))
    far = [0.3, *(d for d in noise if d != worst), worst]
    local_refusal = _refusal_of(lambda: gravpy.sweep(d0=far, configs=["CW-CCW"], harmonics=[2]))
    assert local_refusal == first
    forced_warnings, _ = _warnings_of(
        lambda: gravpy.sweep(d0=far, configs=["CW-CCW"], harmonics=[2], force=True))
    spawn = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(2, mp_context=spawn) as processes, \
            concurrent.futures.ThreadPoolExecutor(2) as threads:
        for pool in (processes, threads):
            split_warnings, split = _warnings_of(
                lambda: chunked_sweep(d0=d0, resolution=COARSE, executor=pool, chunk_size=2))
            assert split_warnings == local_warnings, pool
            assert np.array_equal(split.gamma_error, local.gamma_error), pool
            far_options: dict[str, Any] = dict(d0=far, configs=["CW-CCW"], harmonics=[2],
                                               executor=pool, chunk_size=1)
            assert _refusal_of(lambda: chunked_sweep(**far_options)) == local_refusal, pool
            forced_split, _ = _warnings_of(lambda: chunked_sweep(**far_options, force=True))
            assert forced_split == forced_warnings, pool


def test_chunked_sweep_checks_its_options_and_the_budget_before_sending_chunks() -> None:
    over_budget = gravpy.Resolution.default().replace(detector_length=gravpy.AxisRule(4000, 6),
                                                      angles=512)
    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        with pytest.raises(TypeError, match="eror_bar"):
            chunked_sweep(d0=[0.3, 0.4], resolution=COARSE, executor=pool, eror_bar=False)  # type: ignore[call-arg]
        with pytest.raises(gravpy.errors.ArgumentTypeError, match="error_estimate"):
            chunked_sweep(d0=[0.3, 0.4], resolution=COARSE, executor=pool, error_estimate="no")  # type: ignore[arg-type]
        with pytest.raises(gravpy.errors.TooLargeError, match="budget"):
            chunked_sweep(d0=[0.3] * 50, resolution=over_budget, executor=pool)


def test_force_reaches_the_qmc_workers(monkeypatch: pytest.MonkeyPatch) -> None:
    """``--force`` (a ``forcing`` block) holds in the executor's workers too: they run outside
    the caller's context (here threads, which see the lowered budget; processes alike)."""
    from gravpy._engine import limits

    monkeypatch.setattr(limits, "MAX_INTERACTIONS", 1.0)  # every sweep is over the budget
    options: dict[str, Any] = dict(samples=4, d0=[0.3], configs=["CCW-CW"], harmonics=[2],
                                   resolution=COARSE, chunk_size=2)
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        with pytest.raises(gravpy.errors.TooLargeError):
            model_uncertainty(**options, executor=pool)
        with limits.forcing():
            forced = model_uncertainty(**options, executor=pool)
    with limits.forcing():
        local = model_uncertainty(**options)
    assert np.array_equal(forced.gamma_samples, local.gamma_samples)


@pytest.fixture(scope="module")
def spawned_pool() -> Iterator[concurrent.futures.ProcessPoolExecutor]:
    with concurrent.futures.ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn")) as pool:
        yield pool


def test_a_forcing_block_reaches_worker_processes_and_threads(
        spawned_pool: concurrent.futures.ProcessPoolExecutor) -> None:
    """``--force`` (the caller's ``forcing`` block) holds in every chunk, whatever ran it:
    a worker process or an executor's thread sees neither the caller's context nor a
    monkeypatched budget (issue 23, item 9)."""
    from gravpy._engine import limits

    with concurrent.futures.ThreadPoolExecutor(1) as threads:
        for pool in (spawned_pool, threads):
            assert executors.map_chunks(forced_in_worker, [0, 1], executor=pool) == [False, False]
            with limits.forcing():
                assert executors.map_chunks(forced_in_worker, [0, 1], executor=pool) == [True, True], pool


def test_warnings_of_worker_processes_go_through_the_callers_filters(
        spawned_pool: concurrent.futures.ProcessPoolExecutor, capfd: pytest.CaptureFixture[str]) -> None:
    """A warning raised in a worker process is issued again in the caller's process, where
    its filters decide: recorded, turned into an error, or ignored; never printed raw on the
    worker's stderr (issue 23, item 9)."""
    capfd.readouterr()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        out = executors.map_chunks(warn_in_worker, ["first chunk", "second chunk"], executor=spawned_pool)
    assert out == ["first chunk", "second chunk"]
    assert [(w.category, str(w.message)) for w in caught] == [
        (UserWarning, "first chunk"), (UserWarning, "second chunk")]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(UserWarning, match="third chunk"):
            executors.map_chunks(warn_in_worker, ["third chunk"], executor=spawned_pool)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        executors.map_chunks(warn_in_worker, ["ignored chunk"], executor=spawned_pool)
    assert "chunk" not in capfd.readouterr().err


def test_worker_warnings_show_once_per_call_and_travel_even_unpicklable(
        spawned_pool: concurrent.futures.ProcessPoolExecutor) -> None:
    """Under the "default" action a warning that every chunk raises shows once, as it would
    locally; a warning that cannot be pickled arrives as its text, not as a failed chunk."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("default")
        executors.map_chunks(warn_in_worker, ["same"] * 3, executor=spawned_pool)
    assert [str(w.message) for w in caught] == ["same"]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert executors.map_chunks(warn_unpicklably, ["odd"], executor=spawned_pool) == ["odd"]
    assert [(w.category, str(w.message)) for w in caught] == [(UnpicklableWarning, "odd")]
