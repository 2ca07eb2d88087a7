"""Hostile cases, signals and leaks (issue 11, "What to build" 3): Ctrl-C ends any computation
within SIGNAL_LATENCY of the signal (CLI with or without progress, --json, no terminal; the
API in the main thread, in ThreadPoolExecutor workers, in plain threads, with a process
pool; ``--workers``); SIGTERM takes the workers with it; thread pools stay bounded.

Every child starts with SIGINT reset to the default action (``preexec_fn``), in its own
session (so its whole process group can be inspected and, at the end, killed). The latency
is measured from sending the signal to the child's exit. A child counts as computing once it
has used BUSY_CPU_SECONDS of CPU time, well past its imports.
"""

from __future__ import annotations

import json
import os
import pty
import signal
import subprocess
import sys
import tempfile
import textwrap
import threading
import time
from pathlib import Path
from typing import IO, Any, Optional

import pytest

from _hostile import (
    FORCE_OPTION,
    INTERRUPTED,
    SIGNAL_LATENCY,
    Job,
    child_env,
    probe,
    probe_result,
    reset_sigint,
    run,
)

#: CPU time after which a child is surely past start-up and inside its computation.
BUSY_CPU_SECONDS = 1.0
#: The same for a worker process (spawned: it imports gravpy, then computes).
WORKER_BUSY_SECONDS = 0.8
#: After the main process is gone, its workers and resource tracker have this long to go.
GROUP_GRACE = 2.0
#: The thread counts the pool test sweeps with: threads=1..THREAD_COUNTS, twice.
THREAD_COUNTS = 64
#: Extra OS threads that sweep(threads=n) for n = 1..THREAD_COUNTS may leave: e.g. an LRU of
#: four pools of at most 64 threads each, plus slack. Unbounded caching leaves 2 080.
MAX_EXTRA_THREADS = 1024

_TICKS = os.sysconf("SC_CLK_TCK")


def _stat(pid: int) -> Optional[list[str]]:
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()
    except OSError:
        return None


def _cpu_seconds(pid: int) -> float:
    fields = _stat(pid)
    return 0.0 if fields is None else (int(fields[11]) + int(fields[12])) / _TICKS


def _group(pgid: int) -> list[tuple[int, str]]:
    """(pid, state) of every process in the process group."""
    out = []
    for name in os.listdir("/proc"):
        if name.isdigit():
            fields = _stat(int(name))
            if fields is not None and int(fields[2]) == pgid:
                out.append((int(name), fields[0]))
    return out


def _alive(pgid: int) -> list[tuple[int, str]]:
    """Members of the group that are not zombies (a zombie has ended and waits for init)."""
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return []
    return [(pid, state) for pid, state in _group(pgid) if state != "Z"]


def _supported(option: str, command: str) -> bool:
    """Whether ``gravpy COMMAND`` has ``option`` (the long jobs pass the cost-estimate
    override when there is one, so that a time budget does not refuse them)."""
    return option in run(Job(args=(command, "--help"))).stdout


@pytest.fixture(scope="module")
def force_table2() -> tuple[str, ...]:
    return (FORCE_OPTION,) if _supported(FORCE_OPTION, "table2") else ()


@pytest.fixture(scope="module")
def force_uncertainty() -> tuple[str, ...]:
    return (FORCE_OPTION,) if _supported(FORCE_OPTION, "uncertainty") else ()


def _nohup() -> None:
    """As ``nohup`` starts a command: SIGHUP ignored (and SIGINT at the default)."""
    reset_sigint()
    signal.signal(signal.SIGHUP, signal.SIG_IGN)


class Child:
    """A long job in its own session with SIGINT at the default; output to files."""

    def __init__(self, argv: list[str], *, stderr_terminal: bool = False, nohup: bool = False) -> None:
        self.out: IO[bytes] = tempfile.TemporaryFile()
        self.err: IO[bytes] = tempfile.TemporaryFile()
        self.master: Optional[int] = None
        stderr: Any = self.err
        if stderr_terminal:
            self.master, slave = pty.openpty()
            stderr = slave
        self.process = subprocess.Popen(
            argv, stdin=subprocess.DEVNULL, stdout=self.out, stderr=stderr, env=child_env(),
            preexec_fn=_nohup if nohup else reset_sigint, start_new_session=True,
        )
        if stderr_terminal:
            os.close(slave)
            threading.Thread(target=self._drain_terminal, daemon=True).start()
        self.pgid = self.process.pid

    def _drain_terminal(self) -> None:
        assert self.master is not None
        while True:
            try:
                chunk = os.read(self.master, 4096)
            except OSError:
                return
            if not chunk:
                return
            self.err.write(chunk)

    def wait_busy(self, cpu: float = BUSY_CPU_SECONDS, workers: int = 0, timeout: float = 60.0) -> None:
        """Until the main process has used ``cpu`` seconds of CPU time and ``workers`` other
        processes of its group have used WORKER_BUSY_SECONDS each."""
        start = time.perf_counter()
        while time.perf_counter() - start < timeout:
            assert self.process.poll() is None, f"ended before the signal: {self.text()}"
            others = [pid for pid, _ in _group(self.pgid) if pid != self.process.pid]
            busy = sum(_cpu_seconds(pid) >= WORKER_BUSY_SECONDS for pid in others)
            if _cpu_seconds(self.process.pid) >= cpu and busy >= workers:
                return
            time.sleep(0.05)
        raise AssertionError(f"never got busy: {self.text()}")

    def signal(self, sig: int, *, group: bool = False, limit: float = 3 * SIGNAL_LATENCY) -> float:
        """Send ``sig`` (to the whole group: as a terminal's Ctrl-C does); the seconds until
        the main process exits (``inf`` if it has not after ``limit``)."""
        start = time.perf_counter()
        if group:
            os.killpg(self.pgid, sig)
        else:
            self.process.send_signal(sig)
        while time.perf_counter() - start < limit:
            if self.process.poll() is not None:
                return time.perf_counter() - start
            time.sleep(0.005)
        return float("inf")

    def survivors(self, grace: float = GROUP_GRACE) -> list[tuple[int, str]]:
        """What is left of the group after ``grace`` seconds (at once when nothing is)."""
        start = time.perf_counter()
        while time.perf_counter() - start < grace:
            left = _alive(self.pgid)
            if not left:
                return []
            time.sleep(0.05)
        return _alive(self.pgid)

    def text(self) -> str:
        self.err.seek(0)
        self.out.seek(0)
        return f"exit {self.process.poll()}, stderr {self.err.read()[-800:]!r}, stdout {self.out.read()[-300:]!r}"

    def stderr(self) -> str:
        self.err.seek(0)
        return self.err.read().decode("utf-8", "replace")

    def stdout(self) -> str:
        self.out.seek(0)
        return self.out.read().decode("utf-8", "replace")

    def close(self) -> None:
        try:
            os.killpg(self.pgid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        self.process.wait()
        if self.master is not None:
            try:
                os.close(self.master)
            except OSError:
                pass
        self.out.close()
        self.err.close()


@pytest.fixture()
def child_factory() -> Any:
    children: list[Child] = []

    def make(argv: list[str], **kw: Any) -> Child:
        c = Child(argv, **kw)
        children.append(c)
        return c

    yield make
    for c in children:
        c.close()


def _gravpy(*args: str) -> list[str]:
    return [sys.executable, "-m", "gravpy", *args]


TABLE2 = ("table2", "--resolution", "paper", "--d0-count", "10000")


# --- the CLI ------------------------------------------------------------------------------------

CLI_INTERRUPTS = {
    "table2-no-progress": (TABLE2 + ("--no-progress",), False),
    "table2-json": (TABLE2 + ("--json",), False),
    "table2-no-terminal": (TABLE2, False),
    "table2-progress-on-a-terminal": (TABLE2, True),
    "table2-one-thread": (TABLE2 + ("--no-progress", "--threads", "1"), False),
    "force-one-thread": (("force", "--d0", "0.3", "--d0", "0.31", "--detector-cells", "4000",
                          "--angles", "512", "--threads", "1", "--no-progress"), False),
}


@pytest.mark.parametrize("case", list(CLI_INTERRUPTS))
def test_ctrl_c_ends_the_cli_within_a_second(case: str, child_factory: Any, force_table2: tuple[str, ...]) -> None:
    args, terminal = CLI_INTERRUPTS[case]
    extra = force_table2 if args[0] in ("table2", "force") else ()
    c = child_factory(_gravpy(*args, *extra), stderr_terminal=terminal)
    c.wait_busy()
    latency = c.signal(signal.SIGINT, group=True)
    assert latency < SIGNAL_LATENCY, f"{latency:.2f} s: {c.text()}"
    assert c.process.returncode == 130, c.text()
    assert c.stderr().replace("\r", "").strip().splitlines()[-1:] == [INTERRUPTED], c.text()
    assert "Traceback" not in c.stderr()
    assert c.survivors() == []


def test_sigterm_ends_the_cli_within_a_second(child_factory: Any, force_table2: tuple[str, ...]) -> None:
    c = child_factory(_gravpy(*TABLE2, "--no-progress", *force_table2))
    c.wait_busy()
    latency = c.signal(signal.SIGTERM)
    assert latency < SIGNAL_LATENCY, f"{latency:.2f} s: {c.text()}"
    assert c.process.returncode in (-signal.SIGTERM, 128 + signal.SIGTERM), c.text()
    assert c.survivors() == []


UNCERTAINTY = ("uncertainty", "--workers", "2", "--samples", "65536", "--no-progress")

WORKER_SIGNALS = {
    "ctrl-c-to-the-group": (signal.SIGINT, True),
    "sigint-to-the-main-process": (signal.SIGINT, False),
    "sigterm-to-the-main-process": (signal.SIGTERM, False),
}


@pytest.mark.parametrize("case", list(WORKER_SIGNALS))
def test_a_signal_to_uncertainty_workers_ends_the_whole_group(case: str, child_factory: Any, force_uncertainty: tuple[str, ...]) -> None:
    sig, group = WORKER_SIGNALS[case]
    c = child_factory(_gravpy(*UNCERTAINTY, *force_uncertainty))
    c.wait_busy(cpu=0.5, workers=2)
    latency = c.signal(sig, group=group)
    assert latency < SIGNAL_LATENCY, f"{latency:.2f} s: {c.text()}"
    if sig == signal.SIGINT:
        assert c.process.returncode == 130, c.text()
        assert "Traceback" not in c.stderr(), c.text()
    left = c.survivors()
    assert left == [], f"still running {GROUP_GRACE} s after the main process ended: {left}"


#: How long the orphaned workers and the resource tracker may take to go once the main
#: process has ended, on a loaded machine (polled: the test ends as soon as they are gone).
ORPHAN_GRACE = 30.0

#: Ways the main process ends with its workers busy (issue 23, item 3): a hang-up (its
#: terminal closed) and SIGTERM are handled, and end the workers with no "leaked semaphore"
#: warning from the resource tracker; SIGKILL runs nothing in it, so its workers must see
#: their parent go by themselves.
PARENT_ENDINGS = {
    "sighup-to-the-main-process": signal.SIGHUP,
    "sigterm-to-the-main-process": signal.SIGTERM,
    "sigkill-to-the-main-process": signal.SIGKILL,
}


@pytest.mark.parametrize("case", list(PARENT_ENDINGS))
def test_uncertainty_workers_end_with_the_main_process_however_it_ends(case: str, child_factory: Any, force_uncertainty: tuple[str, ...]) -> None:
    sig = PARENT_ENDINGS[case]
    c = child_factory(_gravpy(*UNCERTAINTY, *force_uncertainty))
    c.wait_busy(cpu=0.5, workers=2)
    latency = c.signal(sig, limit=ORPHAN_GRACE)
    assert latency < ORPHAN_GRACE, c.text()
    if sig != signal.SIGKILL:
        assert latency < SIGNAL_LATENCY, f"{latency:.2f} s: {c.text()}"
        assert c.process.returncode == 128 + sig, c.text()
    left = c.survivors(ORPHAN_GRACE)
    assert left == [], f"still running {ORPHAN_GRACE} s after the main process ended: {left}"
    if sig != signal.SIGKILL:
        # The tracker prints its warning as it exits: it has exited now.
        assert "leaked" not in c.stderr() and "Traceback" not in c.stderr(), c.text()


def test_a_hang_up_that_nohup_ignores_stays_ignored(child_factory: Any, force_uncertainty: tuple[str, ...]) -> None:
    """`nohup gravpy ...`: the command's handler of SIGHUP does not undo the ignored one."""
    c = child_factory(_gravpy(*UNCERTAINTY, *force_uncertainty), nohup=True)
    c.wait_busy(cpu=0.5, workers=2)
    assert c.signal(signal.SIGHUP, limit=2 * SIGNAL_LATENCY) == float("inf"), c.text()
    workers = [pid for pid, _ in _alive(c.pgid) if pid != c.process.pid]
    assert len(workers) >= 2, _alive(c.pgid)


# --- the API ------------------------------------------------------------------------------------

#: A sweep of well over a minute, to be interrupted.
LONG_SWEEP = ("gravpy.sweep(d0=[0.3, 0.4, 0.5], resolution=gravpy.Resolution.default()"
              ".replace(detector_length=gravpy.AxisRule(4000, 6), angles=512), force=True)")

API_SCRIPTS = {
    "thread-pool-executor-result": f"""
        ex = concurrent.futures.ThreadPoolExecutor(2)
        futures = [ex.submit(lambda: {LONG_SWEEP}) for _ in range(2)]
        print("ready", flush=True)
        try:
            for f in futures:
                f.result()
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            ex.shutdown(wait=True, cancel_futures=True)
            sys.exit(130)
        """,
    "thread-pool-executor-wait": f"""
        with concurrent.futures.ThreadPoolExecutor(2) as ex:
            futures = [ex.submit(lambda: {LONG_SWEEP}) for _ in range(2)]
            print("ready", flush=True)
            try:
                concurrent.futures.wait(futures)
            except KeyboardInterrupt:
                print("interrupted", flush=True)
                for f in futures:
                    f.cancel()
                raise SystemExit(130)
        """,
    "thread-pool-executor-table2": """
        ex = concurrent.futures.ThreadPoolExecutor(2)
        res = gravpy.Resolution.paper()
        futures = [ex.submit(gravpy.table2, d0=np.linspace(0.3, 0.6, 10000), resolution=res, force=True) for _ in range(2)]
        print("ready", flush=True)
        try:
            for f in futures:
                f.result()
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            ex.shutdown(wait=True, cancel_futures=True)
            sys.exit(130)
        """,
    "plain-threads": f"""
        workers = [threading.Thread(target=lambda: {LONG_SWEEP}) for _ in range(2)]
        for t in workers:
            t.start()
        print("ready", flush=True)
        try:
            while any(t.is_alive() for t in workers):
                for t in workers:
                    t.join(0.05)
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            for t in workers:
                t.join()
            sys.exit(130)
        """,
    "main-thread-with-progress": f"""
        print("ready", flush=True)
        try:
            {LONG_SWEEP.replace("force=True)", "force=True, progress=True)")}
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            sys.exit(130)
        """,
    "process-pool-executor": """
        import multiprocessing
        pool = concurrent.futures.ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn"))
        print("ready", flush=True)
        try:
            gravpy.model_uncertainty(d0=[0.3, 0.35, 0.4], samples=65536, executor=pool)
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            pool.shutdown(wait=True, cancel_futures=True)
            sys.exit(130)
        """,
}

API_PRELUDE = "import sys, threading, concurrent.futures\nimport numpy as np\nimport gravpy\n"


@pytest.mark.parametrize("case", list(API_SCRIPTS))
def test_ctrl_c_ends_api_work_within_a_second(case: str, child_factory: Any) -> None:
    script = API_PRELUDE + textwrap.dedent(API_SCRIPTS[case])
    c = child_factory([sys.executable, "-c", script])
    if case == "process-pool-executor":
        c.wait_busy(cpu=0.3, workers=2)
    else:
        c.wait_busy()
    assert c.stdout().startswith("ready"), c.text()
    latency = c.signal(signal.SIGINT, group=True)
    assert latency < SIGNAL_LATENCY, f"{latency:.2f} s: {c.text()}"
    assert c.process.returncode == 130, c.text()
    assert "interrupted" in c.stdout(), c.text()
    assert c.survivors() == []


# --- bounded thread pools and no leftover processes ---------------------------------------------

THREAD_COUNT = f"""
import json
import time
import gravpy
from gravpy import AxisRule, Resolution

coarse = Resolution.default().replace(angles=16, bar_length=AxisRule(2, 3), bar_width=AxisRule(1, 2),
    bar_height=AxisRule(1, 2), detector_length=AxisRule(4, 3), detector_width=AxisRule(1, 2),
    detector_height=AxisRule(1, 2))

def threads():
    with open("/proc/self/status") as fh:
        return next(int(line.split()[1]) for line in fh if line.startswith("Threads:"))

def settled(at_most=None):
    # A joined thread may stay listed for a moment (more so on a busy machine): the count once
    # it stops changing, or once it is at most `at_most`, within 5 s.
    deadline = time.monotonic() + 5.0
    last = None
    while True:
        n = threads()
        if time.monotonic() > deadline or (n == last and (at_most is None or n <= at_most)):
            return n
        last = n
        time.sleep(0.05)

def one(n):
    gravpy.sweep(d0=0.3, configs=["CCW-CW"], harmonics=[2], resolution=coarse, threads=n)

one(1)
base = peak = threads()
after = []
for rounds in range(2):
    for n in range(1, {THREAD_COUNTS} + 1):
        one(n)
        peak = max(peak, threads())
        if peak - base > {MAX_EXTRA_THREADS}:
            break  # unbounded: stop before the machine runs out of threads
    after.append(settled(after[0] if after else None))
    if n < {THREAD_COUNTS}:
        break
print(json.dumps({{"base": base, "peak": peak, "last": n, "after": after}}))
"""


def test_sweeps_with_many_thread_counts_leave_a_bounded_number_of_threads() -> None:
    o = run(Job(script=THREAD_COUNT, timeout=120))
    assert o.returncode == 0, o.describe()
    r = json.loads(o.stdout)
    assert r["last"] == THREAD_COUNTS and r["peak"] - r["base"] <= MAX_EXTRA_THREADS, r
    assert r["after"][1] <= r["after"][0], r  # a second round reuses what the first left


def test_the_same_thread_count_again_adds_no_threads() -> None:
    o = run(probe(
        "coarse = Resolution.default().replace(angles=16)\n"
        "import time\n"
        # Each call's scoped worker thread is joined before the call returns, but the kernel
        # may list a joined thread for a moment longer (seen as 9 threads for 8, either side):
        # count once the number has settled.
        "def t():\n"
        "    deadline = time.monotonic() + 2.0\n"
        "    last = None\n"
        "    while True:\n"
        "        n = next(int(l.split()[1]) for l in open('/proc/self/status') if l.startswith('Threads:'))\n"
        "        if n == last or time.monotonic() > deadline: return n\n"
        "        last = n\n"
        "        time.sleep(0.05)\n"
        "sweep(d0=0.3, configs=['CCW-CW'], harmonics=[2], resolution=coarse, threads=7)\n"
        "before = t()\n"
        "for _ in range(20): sweep(d0=0.3, configs=['CCW-CW'], harmonics=[2], resolution=coarse, threads=7)\n"
        "deadline = time.monotonic() + 2.0\n"
        "after = t()\n"
        "while after > before and time.monotonic() < deadline:\n"
        "    time.sleep(0.05)\n"
        "    after = t()\n"
        "assert after <= before, (before, after)"
    ))
    r = probe_result(o)
    assert r["raised"] is None, r


def test_a_finished_uncertainty_with_workers_leaves_no_process(tmp_path: Path) -> None:
    c = Child(_gravpy("uncertainty", "--workers", "2", "--samples", "4", "--d0", "0.3",
                      "--config", "CCW-CW", "--harmonic", "2", "--no-progress"))
    try:
        c.process.wait(timeout=120)
        assert c.process.returncode == 0, c.text()
        assert c.survivors() == []
    finally:
        c.close()
