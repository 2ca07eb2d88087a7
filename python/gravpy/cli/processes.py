"""The command's worker processes end with it: SIGTERM or SIGHUP (its terminal closed) to the
command ends its workers and exits with status 128 + the signal (143, 129); Ctrl-C or an error
stops them instead of waiting for their running chunks; the workers themselves leave SIGINT to
the main process, which stops them (so Ctrl-C in a terminal, sent to the whole group, prints
one line, not a traceback per worker), and end when the main process ends however it ends
(:func:`gravpy._engine.parent_death.die_with_parent`: also after SIGKILL)."""

from __future__ import annotations

import os
import signal
import sys
import threading
from types import FrameType, TracebackType
from typing import Any, Optional

__all__ = ["ignore_sigint", "worker_initializer", "install_sigterm_handler",
           "restore_sigterm_handler", "stop_workers", "StopWorkersOnError"]

#: Exit status after SIGTERM.
SIGTERM_STATUS = 128 + signal.SIGTERM
#: The signals that end the command and its workers at once: SIGTERM, and SIGHUP where there
#: is one (its default action would leave the workers running).
ENDING_SIGNALS = tuple(getattr(signal, name) for name in ("SIGTERM", "SIGHUP") if hasattr(signal, name))
#: What Ctrl-C prints, and the exit status after it (128 + SIGINT).
INTERRUPTED = "gravpy: interrupted"
INTERRUPTED_STATUS = 128 + signal.SIGINT


def ignore_sigint() -> None:
    """SIGINT is for the main process, which stops the worker."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def worker_initializer(parent: int) -> None:
    """Initializer of a worker process (``initargs=(os.getpid(),)``): SIGINT ignored, and the
    worker ends when ``parent``, the command, ends."""
    from .._engine.parent_death import die_with_parent

    ignore_sigint()
    die_with_parent(parent)


def stop_workers() -> None:
    """Terminate this process's worker processes (multiprocessing children) and reap them;
    multiprocessing's resource tracker exits by itself when this process ends."""
    # Looked up, not imported (this runs in a signal handler, and a command without workers
    # never imports multiprocessing, 15 ms of its start-up): not imported, no workers.
    active_children = getattr(sys.modules.get("multiprocessing"), "active_children", None)
    if active_children is None:  # not imported (or the signal came while it was imported)
        return
    children = active_children()
    for child in children:
        child.terminate()
    for child in children:
        child.join(timeout=0.5)
        if child.is_alive():
            child.kill()


def _quiet_manager_thread(args: Any) -> None:
    if args.thread is not None and "ExecutorManagerThread" in type(args.thread).__name__:
        return
    sys.__excepthook__(args.exc_type, args.exc_value, args.exc_traceback)


def _release_semaphores() -> None:
    """Unlink the semaphores of this process's pool queues and tell the resource tracker, as
    a normal exit does: after os._exit the tracker would find them and print a two-line
    "leaked semaphore objects" warning."""
    util = sys.modules.get("multiprocessing.util")
    run_finalizers = getattr(util, "_run_finalizers", None)
    if run_finalizers is not None:
        # The finalizers of priority >= 0: the semaphores' unlinking (priority 0) and the
        # queues' closing (10), not the joins of threads that may wait on dead workers.
        run_finalizers(0)


def _on_ending_signal(signum: int, frame: Optional[FrameType]) -> None:
    # The pool's manager thread finds its workers gone and may raise while this process
    # exits (seen under load: half a traceback of "Exception in thread Thread-1"): the command
    # is ending, so that thread's exception is not printed.
    threading.excepthook = _quiet_manager_thread
    stop_workers()
    _release_semaphores()
    sys.stderr.flush()
    # Not SystemExit: unwinding would wait for the workers' running chunks.
    os._exit(128 + signum)


def install_sigterm_handler() -> Any:
    """SIGTERM and SIGHUP end the command and its workers (main thread only; elsewhere a
    no-op). A SIGHUP that is ignored (``nohup``) is left so.

    Returns
    -------
    The previous handlers, for :func:`restore_sigterm_handler` (``None``: nothing installed).
    """
    previous = {}
    try:
        for sig in ENDING_SIGNALS:
            # An ignored hang-up stays ignored: `nohup gravpy ...` keeps running.
            if sig != signal.SIGTERM and signal.getsignal(sig) == signal.SIG_IGN:
                continue
            previous[sig] = signal.signal(sig, _on_ending_signal)
    except ValueError:  # not the main thread (gravpy.cli.main called from a thread)
        return None
    return previous


def restore_sigterm_handler(previous: Any) -> None:
    """Put back the handlers :func:`install_sigterm_handler` replaced."""
    if previous is not None:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


class StopWorkersOnError:
    """Exit callback for an ``ExitStack`` holding a process pool: when the block raises
    (Ctrl-C, an error), stop the pool's workers at once instead of waiting for them."""

    def __init__(self, pool: Any) -> None:
        self.pool = pool

    def __call__(self, exc_type: Optional[type[BaseException]], exc: Optional[BaseException],
                 tb: Optional[TracebackType]) -> bool:
        if exc_type is None:
            self.pool.shutdown(wait=True)
        elif issubclass(exc_type, KeyboardInterrupt):
            # Ctrl-C: stop the workers instead of waiting for their running chunks. The
            # pool's manager thread then finds them gone and, tripping over the futures
            # already cancelled, raises InvalidStateError (Python 3.11): the command is
            # ending, so that thread's exception is not printed.
            threading.excepthook = _quiet_manager_thread
            stop_workers()
            self.pool.shutdown(wait=True, cancel_futures=True)
        else:
            self.pool.shutdown(wait=False, cancel_futures=True)
            stop_workers()
        return False
