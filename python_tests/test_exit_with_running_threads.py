"""The interpreter exits cleanly while other threads are inside an engine call.

On CPython < 3.14 a thread that takes the GIL back once the interpreter is finalising is ended
with glibc's ``pthread_exit``, which unwinds through the extension with libgcc_s (pyo3 parks
the thread on the way). The wheel used to carry zig's own unwinder, which cannot take part in
that: SIGSEGV in 37 of 40 runs of the daemon case below, which now exits cleanly
(``scripts/zigcc-manylinux2014.sh``). A thread is still computing at exit when it is a
daemon, and when Ctrl-C cut its ``join`` short (CPython 3.9 to 3.12 then count it as
finished). The case exits at whatever point the threads have reached: building their
resolution, inside pyo3's first-use initialisation, or sweeping.
"""

from __future__ import annotations

import textwrap

import pytest

from _hostile import Job, run_all

#: Runs of each case, one after another (concurrent runs crashed less often): one crash in any
#: of them fails the test.
REPEATS = 4

LONG_SWEEP = ("gravpy.sweep(d0=[0.3, 0.4, 0.5], resolution=gravpy.Resolution.default()"
              ".replace(detector_length=gravpy.AxisRule(4000, 6), angles=512), force=True{extra})")

#: Two daemon threads are inside engine calls, most often a long sweep, when the main thread
#: exits. With ``progress``, they also take the GIL back for every progress report (a tqdm
#: bar).
DAEMONS = """
import sys, threading, time
import gravpy
computing = threading.Event()
def work():
    computing.set()
    {sweep}
threads = [threading.Thread(target=work, daemon=True) for _ in range(2)]
for t in threads:
    t.start()
computing.wait()
time.sleep(0.3)
print("exiting", flush=True)
sys.exit(0)
"""


@pytest.mark.parametrize("extra", ["", ", progress=True"],
                         ids=["plain", "with-progress"])
def test_exit_while_daemon_threads_compute(extra: str) -> None:
    script = textwrap.dedent(DAEMONS).format(sweep=LONG_SWEEP.format(extra=extra))
    outcomes = run_all({i: Job(script=script, timeout=20.0) for i in range(REPEATS)},
                       parallel=1)
    for outcome in outcomes.values():
        assert outcome.returncode == 0, outcome.describe()
        assert outcome.stdout == "exiting\n", outcome.describe()
        # Computing threads stop at exit; nothing waits for their sweeps to finish.
        assert outcome.elapsed < 10.0, outcome.describe()


#: An ``atexit`` function may still compute (on the finalising thread).
ATEXIT_COMPUTES = """
import atexit
def at_exit():
    import gravpy
    result = gravpy.sweep(d0=0.3, configs="CCW-CW", harmonics=2)
    print("at exit", bool(abs(result.gamma).max() > 0), flush=True)
atexit.register(at_exit)
import gravpy
"""


def test_an_atexit_function_may_still_compute() -> None:
    outcome = run_all({0: Job(script=textwrap.dedent(ATEXIT_COMPUTES), timeout=60.0)})[0]
    assert outcome.returncode == 0, outcome.describe()
    assert outcome.stdout == "at exit True\n", outcome.describe()


#: An ``atexit`` function stops a thread that sweeps in a loop and waits for it.
ATEXIT_JOINS = """
import atexit, threading
stop = threading.Event()
def work():
    import gravpy
    while not stop.is_set():
        gravpy.sweep(d0=0.3, configs="CCW-CW", harmonics=2)
worker = threading.Thread(target=work, daemon=True)
def at_exit():
    stop.set()
    worker.join()
    print("joined", flush=True)
atexit.register(at_exit)
import gravpy
worker.start()
import time
time.sleep(0.5)
"""


def test_an_atexit_function_may_stop_and_join_a_computing_thread() -> None:
    outcome = run_all({0: Job(script=textwrap.dedent(ATEXIT_JOINS), timeout=30.0)})[0]
    assert outcome.returncode == 0, outcome.describe()
    assert outcome.stdout == "joined\n", outcome.describe()
