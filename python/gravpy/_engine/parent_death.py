"""A worker process that ends when the process that started it ends, however that one ends.

A process pool's workers outlive their parent when it dies without stopping them: killed
(SIGKILL, the out-of-memory killer), or hung up (SIGHUP when its terminal closes). They are
then adopted by init and keep computing chunks nobody will read, and multiprocessing's
resource tracker waits for them. :func:`die_with_parent`, called first in a worker (a pool's
``initializer``), makes the kernel send the worker SIGTERM when its parent ends (Linux:
``prctl(PR_SET_PDEATHSIG)``); where that is not available, a daemon thread polls the parent's
process id instead. Either way the worker's SIGTERM has its default action, so it ends at once,
also inside a long call into the extension.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import signal
import sys
import threading
import time

__all__ = ["die_with_parent"]

#: prctl option: the signal this process receives when its parent ends (linux/prctl.h).
_PR_SET_PDEATHSIG = 1
#: How often the fallback thread checks that the parent is still there, s.
_POLL_SECONDS = 0.25


def _parent_death_signal(sig: int) -> bool:
    """Ask the kernel for ``sig`` when the parent ends; whether that is supported here."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or None, use_errno=True)
        return int(libc.prctl(_PR_SET_PDEATHSIG, sig, 0, 0, 0)) == 0
    except (OSError, AttributeError):
        return False


def _watch(parent: int) -> None:
    while os.getppid() == parent:
        time.sleep(_POLL_SECONDS)
    os.kill(os.getpid(), signal.SIGTERM)


def die_with_parent(parent: int) -> None:
    """End this process (SIGTERM) when the process ``parent`` is no longer its parent.

    Linux sends the signal when the *thread* that started the worker ends: call it in the
    workers of a pool whose processes the main thread starts (the CLI's), not in those of a
    pool a short-lived thread fills.

    Parameters
    ----------
    parent : int
        The parent's process id, as the parent saw it (``os.getpid()`` there, passed in the
        pool's ``initargs``): a parent that died before this call is then noticed too.
    """
    # The default action: a handler would run only between bytecodes, never during a long
    # call into the extension.
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if not _parent_death_signal(signal.SIGTERM):
        threading.Thread(target=_watch, args=(parent,), name="gravpy-parent-watch", daemon=True).start()
    # The parent may have ended before the request above: then no signal comes.
    if os.getppid() != parent:
        os.kill(os.getpid(), signal.SIGTERM)
