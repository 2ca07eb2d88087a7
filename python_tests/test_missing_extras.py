"""A missing optional dependency (issue 14 item 4, issue 11): the command fails before any
work with one line naming the extra, and the API raises ImportError with the same hint. The
module is hidden in a child interpreter (``sys.modules[name] = None`` makes its import fail)."""

from __future__ import annotations

import subprocess
import sys

import pytest

#: Runs gravpy's command line with the modules in argv[1] (comma-separated) hidden.
HIDE_AND_RUN = """
import sys
for name in sys.argv[1].split(","):
    sys.modules[name] = None
from gravpy.cli import main
sys.exit(main(sys.argv[2:]))
"""

FIGURES_HINT = 'gravpy: error: figures need matplotlib: pip install matplotlib (in a gravpy checkout: pip install ".[plot]")'
DASK_HINT = 'gravpy: error: dask schedulers need dask.distributed: pip install "dask[distributed]" (in a gravpy checkout: pip install ".[distributed]")'


def _run(hidden: str, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-c", HIDE_AND_RUN, hidden, *args], capture_output=True,
                          text=True, timeout=60, stdin=subprocess.DEVNULL)


@pytest.mark.parametrize("args", [("plot", "spectrum", "--max-harmonic", "4"),
                                  ("plot", "field", "--out", "never.png")])
def test_a_figure_without_matplotlib_is_one_line_and_exit_2(args: tuple[str, ...], tmp_path: object) -> None:
    r = _run("matplotlib", *args)
    assert r.returncode == 2, r
    assert r.stderr == FIGURES_HINT + "\n", r.stderr


def test_data_without_matplotlib_still_works(tmp_path: object) -> None:
    r = _run("matplotlib", "plot", "distance", "--d0-count", "3", "--angles", "16", "--json", "--out",
             str(tmp_path) + "/d.csv")
    assert r.returncode == 0, r.stderr


def test_a_scheduler_without_dask_is_one_line_and_exit_2() -> None:
    r = _run("distributed", "uncertainty", "--scheduler", "tcp://127.0.0.1:1", "--samples", "2")
    assert r.returncode == 2, r
    assert r.stderr == DASK_HINT + "\n", r.stderr


def test_the_api_raises_import_error_with_the_hint() -> None:
    script = ("import sys; sys.modules['matplotlib'] = None\n"
              "from gravpy import plots\n"
              "try:\n    plots.spectrum_figure(max_harmonic=4)\n"
              "except ImportError as e:\n    print(e)\n")
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    assert r.stdout.strip() == 'figures need matplotlib: pip install matplotlib (in a gravpy checkout: pip install ".[plot]")', (r.stdout, r.stderr)
