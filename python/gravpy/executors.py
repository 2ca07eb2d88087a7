"""Scale-out: map a picklable function over chunks of work, locally or on an executor.

The quasi-Monte Carlo of :mod:`gravpy.uncertainty` and sweeps over many distances split their
work into chunks and hand them to :func:`map_chunks`. Where the chunks run is the caller's
choice:

- ``executor=None`` (default): in this process, one chunk after the other; each chunk's sweep
  is parallel over all cores through rayon.
- a :class:`concurrent.futures.Executor` (``ProcessPoolExecutor``, ``ThreadPoolExecutor``; the
  extension releases the GIL, so threads work too);
- a ``dask.distributed.Client``: the same call then runs on a cluster.

Results come back in submission order whatever the completion order, and every chunk is a pure
function of its input, so the result is bit-identical whichever executor ran it. Ctrl-C
(``KeyboardInterrupt``) cancels the chunks that have not started and propagates.
"""

from __future__ import annotations

import concurrent.futures
import dataclasses
import importlib
from dataclasses import dataclass
from typing import Any, Callable, Optional, Sequence, TypeVar, Union

import numpy as np
import numpy.typing as npt

from .resolution import Resolution
from .setups import Setup, paper_setup
from .sweep import SweepResult
from .sweep import sweep as _sweep

__all__ = ["ExecutorLike", "is_dask_client", "map_chunks", "chunked", "sweep"]

T = TypeVar("T")
R = TypeVar("R")

#: What ``executor=`` accepts: ``None`` (local), a ``concurrent.futures.Executor`` or a
#: ``dask.distributed.Client`` (typed loosely: dask is an optional dependency).
ExecutorLike = Union[None, concurrent.futures.Executor, Any]


def is_dask_client(executor: object) -> bool:
    """True for a ``dask.distributed.Client`` (recognised without importing dask)."""
    module = type(executor).__module__ or ""
    return module.split(".")[0] == "distributed" and hasattr(executor, "gather")


def _check_executor(executor: object) -> None:
    if executor is None or isinstance(executor, concurrent.futures.Executor):
        return
    if is_dask_client(executor):
        return
    raise ValueError(
        f"executor = {executor!r} is not allowed: it must be None, a "
        "concurrent.futures.Executor or a dask.distributed.Client"
    )


def chunked(count: int, chunk_size: int) -> list[range]:
    """Split ``range(count)`` into consecutive ranges of at most ``chunk_size``."""
    if isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1:
        raise ValueError(f"chunk_size = {chunk_size!r} is not allowed: it must be an integer >= 1")
    return [range(i, min(i + chunk_size, count)) for i in range(0, count, chunk_size)]


def map_chunks(
    fn: Callable[[T], R],
    chunks: Sequence[T],
    *,
    executor: ExecutorLike = None,
    progress: bool = False,
    desc: str = "gravpy",
    sizes: Optional[Sequence[int]] = None,
    unit: str = "it",
) -> list[R]:
    """Apply ``fn`` to every chunk; results in the order of ``chunks``.

    Parameters
    ----------
    fn : callable
        A top-level (picklable) function of one chunk.
    chunks : sequence
        The chunks (picklable).
    executor : None, concurrent.futures.Executor or dask.distributed.Client
        Where to run: ``None`` runs in this process, one chunk at a time.
    progress : bool
        Show a tqdm progress bar.
    desc, unit : str
        Label and unit of the progress bar.
    sizes : sequence of int, optional
        Work units per chunk for the progress bar (default: 1 each).

    Returns
    -------
    list
        ``[fn(c) for c in chunks]``, whatever ran them.

    Raises
    ------
    KeyboardInterrupt
        On Ctrl-C, after cancelling the chunks not yet started.
    """
    _check_executor(executor)
    weights = list(sizes) if sizes is not None else [1] * len(chunks)
    if len(weights) != len(chunks):
        raise ValueError(f"sizes has {len(weights)} entries for {len(chunks)} chunks")
    from tqdm.auto import tqdm

    bar = tqdm(total=sum(weights), desc=desc, unit=unit, disable=not progress, leave=False)
    try:
        if executor is None:
            out: list[R] = []
            for chunk, w in zip(chunks, weights):
                out.append(fn(chunk))
                bar.update(w)
            return out
        if is_dask_client(executor):
            return _map_dask(fn, chunks, executor, bar, weights)
        assert isinstance(executor, concurrent.futures.Executor)
        return _map_futures(fn, chunks, executor, bar, weights)
    finally:
        bar.close()


def _map_futures(
    fn: Callable[[T], R],
    chunks: Sequence[T],
    executor: concurrent.futures.Executor,
    bar: Any,
    weights: list[int],
) -> list[R]:
    futures = [executor.submit(fn, c) for c in chunks]
    index = {f: i for i, f in enumerate(futures)}
    try:
        for f in concurrent.futures.as_completed(futures):
            f.result()  # raise a worker's error as soon as it arrives
            bar.update(weights[index[f]])
        return [f.result() for f in futures]
    except BaseException:
        for f in futures:
            f.cancel()
        raise


def _map_dask(
    fn: Callable[[T], R], chunks: Sequence[T], client: Any, bar: Any, weights: list[int]
) -> list[R]:
    distributed: Any = importlib.import_module("distributed")
    # pure=False: never deduplicate or cache chunks by their arguments' hash.
    futures = [client.submit(fn, c, pure=False) for c in chunks]
    index = {f.key: i for i, f in enumerate(futures)}
    try:
        for f in distributed.as_completed(futures):
            f.result()
            bar.update(weights[index[f.key]])
        results: list[R] = client.gather(futures)
        return results
    except BaseException:
        client.cancel(futures)
        raise


# --- sweeps on an executor ---------------------------------------------------------------


@dataclass(frozen=True)
class _SweepTask:
    """One chunk of distances of a sweep, in plain (picklable) form."""

    setup: dict[str, Any]
    resolution: dict[str, Any]
    d0: tuple[float, ...]
    configs: Optional[tuple[str, ...]]
    harmonics: tuple[int, ...]
    threads: Optional[int]
    options: dict[str, Any] = dataclasses.field(default_factory=dict)


def _sweep_worker(task: _SweepTask) -> SweepResult:
    """Run one chunk (top level, so every executor can pickle it)."""
    return _sweep(
        Setup.from_dict(task.setup),
        list(task.d0),
        configs=task.configs,
        harmonics=task.harmonics,
        resolution=Resolution.from_dict(task.resolution),
        threads=task.threads,
        **task.options,
    )


#: SweepResult fields whose distance axis is the first (all other arrays: the last).
_DISTANCE_FIRST = ("d0", "bar_coefficients")


def _concatenate(parts: list[SweepResult]) -> SweepResult:
    first = parts[0]
    changes: dict[str, Any] = {}
    for f in dataclasses.fields(SweepResult):
        value = getattr(first, f.name)
        if f.name == "harmonics" or not isinstance(value, np.ndarray):
            continue
        axis = 0 if f.name in _DISTANCE_FIRST else -1
        changes[f.name] = np.concatenate([getattr(p, f.name) for p in parts], axis=axis)
    return dataclasses.replace(first, **changes)


def sweep(
    setup: Optional[Setup] = None,
    d0: Union[float, Sequence[float], npt.NDArray[np.float64]] = 0.3,
    *,
    configs: Optional[Sequence[str]] = None,
    harmonics: Sequence[int] = (2, 4),
    resolution: Optional[Resolution] = None,
    executor: ExecutorLike = None,
    chunk_size: int = 4,
    threads: Optional[int] = None,
    progress: bool = False,
    **options: Any,
) -> SweepResult:
    """:func:`gravpy.sweep` with the distances split into chunks run on ``executor``.

    Parameters are those of :func:`gravpy.sweep` (further keyword ``options`` are passed on
    to it), plus ``executor`` (see :func:`map_chunks`) and ``chunk_size`` (distances per
    chunk). With ``executor=None`` this
    is exactly :func:`gravpy.sweep`. Every distance is computed independently, so the result
    is bit-identical to the local sweep. ``threads`` is per chunk (default: 1 on an executor,
    where the workers already use the cores; all cores locally).
    """
    s = setup if setup is not None else paper_setup()
    r = resolution if resolution is not None else Resolution.default()
    distances = np.atleast_1d(np.asarray(d0, dtype=np.float64))
    if executor is None:
        return _sweep(
            s, distances, configs=configs, harmonics=harmonics, resolution=r,
            threads=threads, progress=progress, **options,
        )
    _check_executor(executor)
    if distances.ndim != 1 or distances.size == 0:
        raise ValueError(
            f"d0 must be a number or a non-empty 1-D sequence of m, got shape {distances.shape}"
        )
    ranges = chunked(int(distances.size), chunk_size)
    tasks = [
        _SweepTask(
            setup=s.to_dict(),
            resolution=r.to_dict(),
            d0=tuple(float(x) for x in distances[rg.start : rg.stop]),
            configs=tuple(configs) if configs is not None else None,
            harmonics=tuple(int(n) for n in harmonics),
            threads=threads if threads is not None else 1,
            options=dict(options),
        )
        for rg in ranges
    ]
    parts = map_chunks(
        _sweep_worker, tasks, executor=executor, progress=progress,
        desc="gravpy sweep", sizes=[len(rg) for rg in ranges], unit="d0",
    )
    result = _concatenate(parts)
    # The parts rebuilt setup and resolution from dicts: hand back the caller's objects.
    return dataclasses.replace(result, setup=s, resolution=r)
