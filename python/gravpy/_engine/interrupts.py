"""Ctrl-C for computations on any thread.

Python runs signal handlers on the main thread only, so a sweep running on a worker thread
(a ``ThreadPoolExecutor``, a plain ``threading.Thread``) would never see Ctrl-C. On import,
:func:`install_sigint_handler` wraps Python's default SIGINT handler: it first calls
:func:`gravpy._gravpy.interrupt_all`, which makes every computation running in the
extension at that moment stop within milliseconds with ``KeyboardInterrupt``, and then raises
``KeyboardInterrupt`` in the main thread as the default handler does. A handler the program
installed itself is left alone (it may call ``interrupt_all`` too).

The handler also notes when this process last received Ctrl-C (:func:`interrupted_since`), so
that a worker process of an executor does not start the chunks that were queued for it before
the interrupt (:mod:`gravpy._engine.executors`): without that, a worker's queue keeps it busy
for a chunk or two after Ctrl-C.
"""

from __future__ import annotations

import signal
import threading
import time
from types import FrameType
from typing import Optional

from .. import _gravpy

__all__ = ["install_sigint_handler", "interrupt_all", "interrupted_since"]

#: Wall-clock time (``time.time()``) of the last Ctrl-C this process received; 0 for none.
_last_interrupt = 0.0


def interrupt_all() -> None:
    """Stop every computation of the extension running now, on every thread."""
    _gravpy.interrupt_all()


def interrupted_since(moment: float) -> bool:
    """Whether this process has received Ctrl-C after ``moment`` (a ``time.time()``)."""
    return _last_interrupt >= moment


def _on_sigint(signum: int, frame: Optional[FrameType]) -> None:
    global _last_interrupt
    _last_interrupt = time.time()
    _gravpy.interrupt_all()
    signal.default_int_handler(signum, frame)


def install_sigint_handler() -> bool:
    """Install the SIGINT handler described above, if SIGINT still has Python's default
    handler and this is the main thread; whether it was installed."""
    if threading.current_thread() is not threading.main_thread():
        return False
    if signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
        return False
    signal.signal(signal.SIGINT, _on_sigint)
    return True
