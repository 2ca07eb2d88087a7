"""The Python layer raises the specific gravpy.errors classes (issue 13 item 6): no module of
the package raises a bare ``ValueError`` (an AST scan, with an allow-list whose entries each
say why), and specific misuses of the API raise their class, the message unchanged."""

from __future__ import annotations

import ast
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pytest

import gravpy
from gravpy import Resolution, UncertainInput, errors

PACKAGE = Path(gravpy.__file__).resolve().parent

#: Modules allowed to raise a bare ``ValueError``, and why.
ALLOWED: dict[str, str] = {
    # It sits below gravpy.errors in the layers (python_tests/test_import_graph.py), and the
    # error is a gravpy bug (an extra name misspelt in gravpy's own code), not a user's.
    "_optional.py": "below gravpy.errors; a programming error of gravpy itself",
}


def _bare_value_errors(path: Path) -> list[int]:
    """Lines where ``path`` builds or raises a ``ValueError`` itself: ``raise ValueError(...)``,
    a ``ValueError(...)`` returned to be raised elsewhere, or the class chosen in a raise
    (``raise (ValueError if ... else ...)(...)``). ``except ValueError`` is fine."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    lines = {node.lineno for node in ast.walk(tree)
             if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "ValueError"}
    for node in ast.walk(tree):
        if isinstance(node, ast.Raise) and node.exc is not None:
            lines |= {n.lineno for n in ast.walk(node.exc) if isinstance(n, ast.Name) and n.id == "ValueError"}
    return sorted(lines)


def test_no_module_builds_a_bare_value_error() -> None:
    found = {str(p.relative_to(PACKAGE)): lines for p in sorted(PACKAGE.rglob("*.py"))
             if (lines := _bare_value_errors(p))}
    assert set(found) - set(ALLOWED) == set(), found
    assert set(ALLOWED) <= set(found), "an allow-list entry that is no longer needed"


def test_the_scan_finds_one(tmp_path: Path) -> None:
    """The scan sees both forms (so that the test above can fail)."""
    bad = tmp_path / "bad.py"
    bad.write_text("def f(x):\n    if x:\n        raise ValueError('x')\n    if x > 1:\n"
                   "        raise (ValueError if x else TypeError)('z')\n    return ValueError('y')\n")
    assert _bare_value_errors(bad) == [3, 5, 6]


FAST = Resolution.default().replace(angles=16)

#: (what, call, class, start of the message).
MISUSES: list[tuple[str, Callable[[], Any], type[errors.GravpyError], str]] = [
    ("unknown config of a result", lambda: gravpy.sweep(d0=0.3, configs=["CW-CCW"], harmonics=[2],
                                                         resolution=FAST).index("CW-CW", 2),
     errors.InvalidValueError, "config = 'CW-CW' is not in this result"),
    ("setup of the wrong type", lambda: gravpy.sweep(0.3),  # type: ignore[arg-type]
     errors.ArgumentTypeError, "setup = 0.3 is not allowed: it must be a Setup or a TestMassSetup or None"),
    ("a pair of the wrong length", lambda: gravpy.synthetic_campaign(2, d0_range=(0.3, 0.35, 0.4)),  # type: ignore[arg-type]
     errors.InvalidValueError, "d0_range = (0.3, 0.35, 0.4) is not allowed"),
    ("harmonic out of range", lambda: gravpy.sweep(d0=0.3, harmonics=[9], resolution=FAST),
     errors.OutOfRangeError, "harmonic = 9 is not allowed"),
    ("fit of too few distances", lambda: gravpy.fit_power_law([0.3, 0.4], [1.0, 0.5]),
     errors.InvalidValueError, "d0 and values must be 1-D of the same length >= 3"),
    ("unknown fit method", lambda: gravpy.fit_power_law([0.3, 0.4, 0.5], [1.0, 0.5, 0.2], method="cubic"),  # type: ignore[arg-type]
     errors.InvalidValueError, "method = 'cubic' is not allowed"),
    ("non-power-of-two samples", lambda: gravpy.model_uncertainty(samples=3),
     errors.OutOfRangeError, "samples = 3 is not allowed"),
    ("QMC config the setup lacks", lambda: gravpy.model_uncertainty(configs=["CW-up"], samples=2),
     errors.ConfigurationError, "config = 'CW-up' is not allowed: this setup has"),
    ("input name", lambda: gravpy.linear_uncertainty(inputs=[UncertainInput("detector.colour", 1.0)]),
     errors.InvalidValueError, "input 'detector.colour': detector field must be one of"),
    ("no inputs", lambda: gravpy.linear_uncertainty(inputs=[]), errors.MissingValueError,
     "inputs must not be empty"),
    ("no measurements", lambda: gravpy.estimate_g([]), errors.MissingValueError,
     "measurements must not be empty"),
    ("negative Q of a measurement", lambda: gravpy.Measurement("CW-CCW", 2, 0.3, 1e-8, 0.0, -5.0, 42.6, 1e-11, 1.0, 1e-6),
     errors.OutOfRangeError, "q = -5.0 is not allowed: it must be > 0"),
    ("unknown mode", lambda: gravpy.higher_modes(d0=0.3, quality_factors={"bending9": 1e4}),
     errors.ModeError, "quality_factors['bending9'] is not allowed"),
    ("jitter noise without its time", lambda: gravpy.simulate_jitter(noise="lowpass"),
     errors.MissingValueError, "correlation_time is required"),
    ("repeated sweep frequency", lambda: gravpy.SweepData(np.array([1.0, 1.0, 2.0]), np.ones(3, complex)),
     errors.InvalidValueError, "frequency_hz must not repeat a frequency"),
]


@pytest.mark.parametrize("what, call, cls, message", MISUSES, ids=[m[0] for m in MISUSES])
def test_api_misuse_raises_its_class(what: str, call: Callable[[], Any], cls: type[errors.GravpyError],
                                     message: str) -> None:
    with pytest.raises(cls) as info:
        call()
    assert str(info.value).startswith(message), str(info.value)
    assert isinstance(info.value, ValueError)  # `except ValueError` keeps working


def test_a_wrapped_error_keeps_its_class() -> None:
    """A message given context on the way up (the SDOF fit of a file, an uncertainty lookup)
    keeps the class it was raised with."""
    e = errors.with_context(errors.NumericalError("the fit did not converge"), "sweep.csv", errors.InputFileError)
    assert type(e) is errors.NumericalError and str(e) == "sweep.csv: the fit did not converge"
    plain = errors.with_context(ValueError("singular matrix"), "sweep.csv: the SDOF fit failed", errors.InputFileError)
    assert type(plain) is errors.InputFileError
