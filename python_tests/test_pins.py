"""The test command judges every fresh clone alike (issue 23, item 10): it installs the test and
docs requirements through scripts/test-constraints.txt, which pins each of them, and the
user-facing extras in pyproject.toml stay floors."""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
CONSTRAINTS = ROOT / "scripts" / "test-constraints.txt"


def _name(requirement: str) -> str:
    """The normalised project name of a requirement (PEP 503)."""
    match = re.match(r"[A-Za-z0-9][A-Za-z0-9._-]*", requirement.strip())
    assert match is not None, requirement
    return re.sub(r"[-_.]+", "-", match.group(0)).lower()


def _pins() -> dict[str, str]:
    pins = {}
    for line in CONSTRAINTS.read_text(encoding="utf-8").splitlines():
        if line.strip() and not line.startswith("#"):
            name, sep, version = line.partition("==")
            assert sep and re.fullmatch(r"[\w.+!-]+", version), f"not an exact pin: {line!r}"
            pins[_name(name)] = version
    return pins


def _extras() -> dict[str, list[str]]:
    tomllib = pytest.importorskip("tomllib") if sys.version_info >= (3, 11) else pytest.importorskip("tomli")
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    extras: dict[str, list[str]] = project["optional-dependencies"]
    return {"dependencies": project["dependencies"], **extras}


def test_every_test_and_docs_requirement_is_pinned_exactly() -> None:
    pins = _pins()
    extras = _extras()
    needed = {_name(r) for group in ("dependencies", "test", "docs") for r in extras[group]}
    # The tools that judge the code, and numpy, whose stubs mypy reads, are among them.
    assert {"mypy", "pytest", "pytest-xdist", "hypothesis", "sphinx", "myst-parser", "numpydoc",
            "numpy"} <= needed
    assert needed - set(pins) == set()
    # Their own dependencies that judge too (sphinx's reStructuredText parser, pytest's
    # plugin manager, the typing backports mypy runs on, myst's Markdown parser) are pinned too.
    assert {"docutils", "pluggy", "mypy-extensions", "typing-extensions", "markdown-it-py"} <= set(pins)
    assert "gravpy" not in pins


def test_the_extras_stay_floors() -> None:
    for group, requirements in _extras().items():
        for r in requirements:
            assert "==" not in r and ">=" in r, (group, r)


def test_the_test_command_installs_through_the_constraints() -> None:
    script = (ROOT / "scripts" / "test.sh").read_text(encoding="utf-8")
    assert 'GRAVPY_TEST_CONSTRAINTS-scripts/test-constraints.txt' in script
    install = next(line for line in script.splitlines() if '"$wheel[test,docs]"' in line)
    assert '-c "$constraints"' in install, install
    assert "test-constraints.txt" in (ROOT / "CONTRIBUTING.md").read_text(encoding="utf-8")
