"""Optional dependencies fail in one line that names the extra (issue 14): the helper in
``gravpy._optional``, the extras it names against ``pyproject.toml``, and the command line."""

from __future__ import annotations

import re
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from gravpy import _optional
from gravpy._optional import EXTRAS, MissingDependencyError, check, require

ROOT = Path(__file__).resolve().parent.parent

FIGURES_HINT = 'figures need matplotlib: pip install matplotlib (in a gravpy checkout: pip install ".[plot]")'


def _hide(monkeypatch: pytest.MonkeyPatch, *modules: str) -> None:
    """Make ``import module`` fail as if it were not installed."""
    for name in list(sys.modules):
        if name.split(".")[0] in modules:
            monkeypatch.delitem(sys.modules, name)
    for name in modules:
        monkeypatch.setitem(sys.modules, name, None)


def test_require_returns_the_module_when_installed() -> None:
    pytest.importorskip("matplotlib")
    import matplotlib

    assert require("matplotlib", extra="plot", what="figures") is matplotlib
    check("matplotlib", extra="plot", what="figures")  # no error


def test_missing_module_gives_the_install_hint(monkeypatch: pytest.MonkeyPatch) -> None:
    _hide(monkeypatch, "matplotlib")
    with pytest.raises(ImportError) as info:
        require("matplotlib", extra="plot", what="figures")
    assert str(info.value) == FIGURES_HINT
    assert isinstance(info.value, MissingDependencyError)
    assert info.value.name == "matplotlib" and info.value.extra == "plot"
    assert isinstance(info.value.__cause__, ImportError)  # the original error is kept
    with pytest.raises(MissingDependencyError, match=f"^{re.escape(FIGURES_HINT)}$"):
        check("matplotlib", extra="plot", what="figures")


def test_submodule_and_package_name(monkeypatch: pytest.MonkeyPatch) -> None:
    _hide(monkeypatch, "distributed")
    with pytest.raises(MissingDependencyError) as info:
        check("distributed", extra="distributed", what="dask schedulers", package="dask.distributed")
    assert str(info.value) == 'dask schedulers need dask.distributed: pip install "dask[distributed]" (in a gravpy checkout: pip install ".[distributed]")'
    _hide(monkeypatch, "matplotlib")
    with pytest.raises(MissingDependencyError, match="figures need matplotlib.pyplot"):
        require("matplotlib.pyplot", extra="plot", what="figures")


def test_check_does_not_import(monkeypatch: pytest.MonkeyPatch) -> None:
    """check() only looks the module up, so the command line can call it before any work
    without paying for matplotlib's import."""
    pytest.importorskip("matplotlib")
    for name in list(sys.modules):
        if name.split(".")[0] == "matplotlib":
            monkeypatch.delitem(sys.modules, name)
    check("matplotlib", extra="plot", what="figures")
    assert "matplotlib" not in sys.modules


def test_a_module_no_extra_provides_is_a_programming_error() -> None:
    with pytest.raises(ValueError, match="not provided by a gravpy extra"):
        require("json", extra="plot", what="figures")
    with pytest.raises(ValueError):
        check("matplotlib", extra="no-such-extra", what="figures")


def test_extras_match_pyproject() -> None:
    """Every extra the hints name exists in pyproject.toml and installs those modules."""
    tomllib = pytest.importorskip("tomllib")
    extras = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"][
        "optional-dependencies"]
    distribution = {"matplotlib": "matplotlib", "dask": "dask", "distributed": "dask[distributed]",
                    "xarray": "xarray", "pandas": "pandas"}
    for extra, modules in EXTRAS.items():
        assert extra in extras, extra
        requirements = " ".join(extras[extra])
        for module in modules:
            assert distribution[module] in requirements, (extra, module)


def test_docstring_example_runs() -> None:
    import doctest

    result = doctest.testmod(_optional, optionflags=doctest.ELLIPSIS)
    assert result.failed == 0 and result.attempted > 0


def test_readme_names_the_plot_extra() -> None:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    # From a checkout, never by name: "gravpy" on the package index is another project.
    assert "pip install \".[plot]\"" in text and 'pip install "gravpy[plot]"' not in text
    python = text.split("```python", 1)[1].split("```", 1)[0]
    assert "[plot]" in python  # the snippet that draws a figure says what it needs


# The command line: wiring `check`/`require` into gravpy.cli_plots and gravpy.cli_analysis is
# left to the layout redesign's merge (those files are being moved). These tests state the
# behaviour; they are expected to fail until then, and strict so that they are noticed when the
# wiring lands and the markers can go.
_NO_MATPLOTLIB = textwrap.dedent(
    """
    import sys
    sys.modules["matplotlib"] = None
    from gravpy.cli import main
    sys.exit(main(sys.argv[1:]))
    """
)
_NO_DASK = _NO_MATPLOTLIB.replace('sys.modules["matplotlib"] = None',
                                  'sys.modules["distributed"] = None; sys.modules["dask"] = None')


def _cli(code: str, *args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True,
                          timeout=120, cwd=cwd)


@pytest.mark.parametrize("figure", ["field", "spectrum", "distance", "phasors", "prediction", "g-estimate"])
def test_plot_without_matplotlib_is_one_line_exit_2_before_any_work(figure: str, tmp_path: Path) -> None:
    p = _cli(_NO_MATPLOTLIB, "plot", figure, "--out", "x.png", cwd=tmp_path)
    assert (p.returncode, p.stderr) == (2, f"gravpy: error: {FIGURES_HINT}\n")
    assert not list(tmp_path.iterdir())  # nothing written


def test_scheduler_without_dask_is_one_line_exit_2(tmp_path: Path) -> None:
    p = _cli(_NO_DASK, "uncertainty", "--samples", "8", "--scheduler", "tcp://127.0.0.1:1", cwd=tmp_path)
    assert p.returncode == 2
    assert p.stderr == 'gravpy: error: dask schedulers need dask.distributed: pip install "dask[distributed]" (in a gravpy checkout: pip install ".[distributed]")\n'
