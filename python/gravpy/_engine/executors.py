"""Scale-out: map a picklable function over chunks of work, locally or on an executor.

The quasi-Monte Carlo of :mod:`gravpy.analysis.uncertainty` and sweeps over many distances split their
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

A chunk runs as the caller's code would: inside the caller's :func:`~gravpy._engine.limits.forcing`
block (``--force``) when there is one, and, in another process, with its warnings recorded
there and issued again in the caller's process, in chunk order, where the caller's warning
filters see them (instead of going to the worker's stderr).
"""

from __future__ import annotations

import importlib
import os
import pickle
import time
import warnings
from typing import TYPE_CHECKING, Any, Callable, Generic, Optional, Sequence, TypeVar, Union

from .interrupts import interrupted_since
from .limits import forced, forcing
from ..errors import InvalidValueError, OutOfRangeError

__all__ = ["ExecutorLike", "is_dask_client", "check_executor", "map_chunks", "chunked"]

T = TypeVar("T")
R = TypeVar("R")

if TYPE_CHECKING:
    # At run time concurrent.futures is imported only once an executor is given: a local
    # sweep (every CLI command without --workers) does without it.
    import concurrent.futures

#: What ``executor=`` accepts: ``None`` (local), a ``concurrent.futures.Executor`` or a
#: ``dask.distributed.Client`` (typed loosely: dask is an optional dependency).
ExecutorLike = Union[None, "concurrent.futures.Executor", Any]


def is_dask_client(executor: object) -> bool:
    """True for a ``dask.distributed.Client`` (recognised without importing dask)."""
    module = type(executor).__module__ or ""
    return module.split(".")[0] == "distributed" and hasattr(executor, "gather")


def check_executor(executor: object) -> None:
    """Raise ``TypeError`` unless ``executor`` is something :func:`map_chunks` runs on."""
    if executor is None:
        return
    import concurrent.futures

    if isinstance(executor, concurrent.futures.Executor):
        return
    if is_dask_client(executor):
        return
    raise TypeError(
        f"executor = {executor!r} is not allowed: it must be None, a "
        "concurrent.futures.Executor or a dask.distributed.Client"
    )


def chunked(count: int, chunk_size: int) -> list[range]:
    """Split ``range(count)`` into consecutive ranges of at most ``chunk_size``."""
    if isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1:
        raise OutOfRangeError(f"chunk_size = {chunk_size!r} is not allowed: it must be an integer >= 1")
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
    check_executor(executor)
    weights = list(sizes) if sizes is not None else [1] * len(chunks)
    if len(weights) != len(chunks):
        raise InvalidValueError(f"sizes has {len(weights)} entries for {len(chunks)} chunks")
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
        import concurrent.futures

        assert isinstance(executor, concurrent.futures.Executor)
        return _map_futures(fn, chunks, executor, bar, weights)
    finally:
        bar.close()


#: A warning recorded in a worker: (message or its text, category, filename, lineno).
_Warning = tuple[Union[Warning, str], type[Warning], str, int]


class _Chunk(Generic[T, R]):
    """``fn`` as a task (picklable when ``fn`` is), run as the caller would run it.

    - Not started in a process that received Ctrl-C after the task was submitted
      (:func:`gravpy._engine.interrupts.interrupted_since`): the chunks an executor had
      already queued for a worker then end at once with ``KeyboardInterrupt``, instead of
      each running to its end. Work submitted after the interrupt runs as usual.
    - Inside a :func:`~gravpy._engine.limits.forcing` block when the caller was in one: an
      executor's worker (a thread or another process) does not see the caller's context.
    - In a process other than the caller's, with its warnings recorded and returned, so that
      :func:`_reissue` warns with them in the caller's process. In the caller's own process (a
      thread pool) warnings go through its filters as they are: ``catch_warnings`` changes
      process-wide state and is not safe on a second thread.
    """

    def __init__(self, fn: Callable[[T], R], submitted: float) -> None:
        self.fn, self.submitted = fn, submitted
        self.force, self.caller = forced(), os.getpid()

    def __call__(self, chunk: T) -> tuple[R, list[_Warning]]:
        if interrupted_since(self.submitted):
            raise KeyboardInterrupt
        with forcing(self.force):
            if os.getpid() == self.caller:
                return self.fn(chunk), []
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")  # the caller's filters decide
                value = self.fn(chunk)
        out: list[_Warning] = []
        seen: set[tuple[str, type[Warning], str, int]] = set()
        for w in caught:
            message, category = _picklable(w.message, w.category)
            key = (str(message), category, w.filename, w.lineno)
            if key not in seen:  # a warning raised on every sample of a chunk travels once
                seen.add(key)
                out.append((message, category, w.filename, w.lineno))
        return value, out


def _picklable(message: Union[Warning, str],
               category: type[Warning]) -> tuple[Union[Warning, str], type[Warning]]:
    """The warning and its category, as they can travel: a warning whose state does not
    pickle goes as its text (the caller's ``warn_explicit`` builds it of its category again),
    a category that does not pickle (a local class) as UserWarning. Otherwise the whole chunk
    would fail to return."""
    if not _pickles(category):
        return str(message), UserWarning
    return (message if _pickles(message) else str(message)), category


def _pickles(value: object) -> bool:
    try:
        pickle.dumps(value)
    except Exception:  # whatever a foreign __reduce__ raises
        return False
    return True


def _reissue(parts: list[tuple[R, list[_Warning]]]) -> list[R]:
    """The chunks' values; their workers' warnings issued here, in chunk order. One registry
    for the call: under the "default" action a warning every chunk raised shows once, as it
    would have had the chunks run here."""
    registry: dict[Any, Any] = {}
    for _, caught in parts:
        for message, category, filename, lineno in caught:
            warnings.warn_explicit(message, category, filename, lineno, registry=registry)
    return [value for value, _ in parts]


def _map_futures(
    fn: Callable[[T], R],
    chunks: Sequence[T],
    executor: concurrent.futures.Executor,
    bar: Any,
    weights: list[int],
) -> list[R]:
    import concurrent.futures

    task = _Chunk(fn, time.time())
    futures = [executor.submit(task, c) for c in chunks]
    index = {f: i for i, f in enumerate(futures)}
    try:
        for f in concurrent.futures.as_completed(futures):
            f.result()  # raise a worker's error as soon as it arrives
            bar.update(weights[index[f]])
        return _reissue([f.result() for f in futures])
    except BaseException:
        for f in futures:
            f.cancel()
        raise


def _map_dask(
    fn: Callable[[T], R], chunks: Sequence[T], client: Any, bar: Any, weights: list[int]
) -> list[R]:
    distributed: Any = importlib.import_module("distributed")
    task = _Chunk(fn, time.time())
    # pure=False: never deduplicate or cache chunks by their arguments' hash.
    futures = [client.submit(task, c, pure=False) for c in chunks]
    index = {f.key: i for i, f in enumerate(futures)}
    try:
        for f in distributed.as_completed(futures):
            f.result()
            bar.update(weights[index[f.key]])
        results: list[tuple[R, list[_Warning]]] = client.gather(futures)
        return _reissue(results)
    except BaseException:
        client.cancel(futures)
        raise
