"""The interpreter exits cleanly while other threads are inside an engine call.

On CPython < 3.14 a thread that asks for the GIL once the interpreter is finalising is ended
with ``pthread_exit``, which unwound through the extension and crashed the distributed wheel
(SIGSEGV in 37 of 40 runs of the daemon case below, before gravpy's ``atexit`` hook:
``crates/gravpy/src/shutdown.rs``). A thread is still computing at exit when it is a daemon,
and when Ctrl-C cut its ``join`` short (CPython 3.9 to 3.12 then count it as
finished).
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

#: Two daemon threads are inside a long sweep when the main thread exits. With ``progress``,
#: they also take the GIL back for every progress report (a tqdm bar).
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


#: An ``atexit`` function registered before gravpy's own hook runs after it, on the
#: finalising thread: it may still compute.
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
