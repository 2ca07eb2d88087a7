"""Ctrl-C stops a long computation promptly, from the API and from the CLI, without a
traceback from the CLI (issue 8)."""

from __future__ import annotations

import signal
import subprocess
import sys
import textwrap
import time

import pytest

LONG_JOB = textwrap.dedent(
    """
    import sys, time, gravpy
    r = gravpy.Resolution.default().replace(detector_length=gravpy.AxisRule(4000, 6), angles=512)
    print("started", flush=True)
    try:
        gravpy.sweep(d0=[0.3, 0.4], resolution=r, force=True)
        print("finished", flush=True)
    except KeyboardInterrupt:
        print("interrupted", flush=True)
        sys.exit(130)
    """
)


def _interrupt(cmd: list[str], wait_for: str) -> tuple[int, str, str, float]:
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.stdout is not None
    # Wait for the child to say it is past its start-up imports: on a loaded machine they can
    # take seconds, and an interrupt during them kills the child (status -2) and tests nothing.
    assert p.stdout.readline().strip() == wait_for
    time.sleep(1.0)
    t = time.perf_counter()
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    return p.returncode, out, err, time.perf_counter() - t


def test_children_start_with_the_default_sigint() -> None:
    """The test processes can be interrupted even when pytest was started with SIGINT ignored
    (conftest.py restores the default for children): `bash -c 'trap "" INT; python -m pytest
    python_tests/test_interrupt.py'` passes."""
    code = "import signal; print(signal.getsignal(signal.SIGINT) is signal.default_int_handler)"
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert p.stdout.strip() == "True", p.stderr


def test_ctrl_c_stops_a_long_sweep_within_a_second_or_two() -> None:
    # The job takes well over a minute; an interrupt must end it in a fraction of that.
    rc, out, err, latency = _interrupt([sys.executable, "-c", LONG_JOB], "started")
    assert rc == 130, (out, err)
    assert "interrupted" in out
    assert latency < 5.0


LONG_BODY_FIELD = textwrap.dedent(
    """
    import sys, numpy as np, gravpy
    bar = gravpy.paper_setup().bars[0]
    r = gravpy.Resolution.default().replace(bar_length=gravpy.AxisRule(100, 6))
    x = np.linspace(1.0, 2.0, 10**6)
    print("started", flush=True)
    try:
        gravpy.body_field(bar, (x, 0.5, 0.0), model="points", resolution=r, force=True)
        print("finished", flush=True)
    except KeyboardInterrupt:
        print("interrupted", flush=True)
        sys.exit(130)
    """
)


def test_ctrl_c_stops_a_long_body_field() -> None:
    # About a minute of work on two cores (10^6 points x 9600 point masses); before the fix the
    # interrupt was lost and the call ran to its end.
    rc, out, err, latency = _interrupt([sys.executable, "-c", LONG_BODY_FIELD], "started")
    assert rc == 130, (out, err)
    assert "interrupted" in out
    assert latency < 5.0


#: The CLI entry point, saying when its start-up imports are done: on a loaded machine they can
#: take seconds, and a Ctrl-C that early is not what this test is about.
CLI = "import sys; from gravpy import cli; cli.build_parser(); print('started', flush=True); sys.exit(cli.main())"


def test_ctrl_c_in_the_cli_prints_one_line_and_no_traceback() -> None:
    cmd = [sys.executable, "-c", CLI, "force", "--d0", "0.3", "--detector-cells", "4000",
           "--angles", "512", "--no-progress", "--force"]
    rc, out, err, latency = _interrupt(cmd, "started")
    assert rc == 130
    assert "Traceback" not in err
    assert err.strip() == "gravpy: interrupted"
    assert latency < 5.0


#: The CLI with a Ctrl-C landing at a given start-up step: while the command modules are
#: imported, or while the parser is built. Deterministic, unlike a signal sent at a time.
CTRL_C_AT_START_UP = {
    "importing-the-commands": (
        "import builtins, sys\n"
        "real = builtins.__import__\n"
        "def importing(name, globals=None, locals=None, fromlist=(), level=0):\n"
        "    if name == 'app' and level == 1:\n"
        "        raise KeyboardInterrupt\n"
        "    return real(name, globals, locals, fromlist, level)\n"
        "builtins.__import__ = importing\n"
        "from gravpy.cli import main\n"
        "sys.exit(main(['table2']))\n"
    ),
    "building-the-parser": (
        "import sys\n"
        "import gravpy.cli.app as app\n"
        "def interrupted(*args):\n"
        "    raise KeyboardInterrupt\n"
        "app.build_parser = interrupted\n"
        "from gravpy.cli import main\n"
        "sys.exit(main(['table2']))\n"
    ),
}


def test_ctrl_c_during_cli_start_up_prints_one_line_and_no_traceback() -> None:
    for step, code in CTRL_C_AT_START_UP.items():
        p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
        assert p.returncode == 130, (step, p.stderr)
        assert p.stderr.strip() == "gravpy: interrupted", (step, p.stderr)


def test_chunks_queued_before_a_ctrl_c_are_not_started(monkeypatch: pytest.MonkeyPatch) -> None:
    """A worker process that received Ctrl-C does not start the chunks queued for it before
    (they would keep it busy after the interrupt); work submitted afterwards runs."""
    from gravpy._engine import executors, interrupts

    queued = executors._Chunk(abs, time.time())
    assert queued(-2) == (2, [])
    monkeypatch.setattr(interrupts, "_last_interrupt", time.time() + 1e-3)
    with pytest.raises(KeyboardInterrupt):
        queued(-2)
    time.sleep(2e-3)
    assert executors._Chunk(abs, time.time())(-3) == (3, [])
