"""gravpy.errors: each gravkernel error variant arrives as its own GravpyError subclass (one to
one, the table in python/gravpy/errors.py), every one a ValueError, with its message kept."""

from __future__ import annotations

import dataclasses
from typing import Any, Callable

import numpy as np
import pytest

import gravpy
from gravpy import AxisRule, PointBody, Resolution, Setup, _gravpy, errors


def _sweep(setup: Setup, configs: list[str], **kw: Any) -> object:
    return _gravpy.sweep(setup.to_dict(), np.array([0.3]), Resolution.default().to_dict(),
                         configs, [2], **kw)


def _too_large(setup: Setup) -> object:
    r = dataclasses.replace(Resolution.default(), bar_length=AxisRule(500, 8), bar_width=AxisRule(4, 4),
                            detector_length=AxisRule(200, 8), angles=1024)
    return _gravpy.angular_samples(setup.to_dict(), 0.3, r.to_dict())


def _jitter(noise: str) -> object:
    return _gravpy.simulate_jitter(268.0, 44819.0, 1.0, 1e-12, 0.01, noise, None, 1e-4, 1.0, 1.0, 1)


CASES: list[tuple[str, type[BaseException], Callable[[Setup], object], str]] = [
    ("OutOfRange", errors.OutOfRangeError,
     lambda p: p.replace(bars=(dataclasses.replace(p.bars[0], mass=-1.0), p.bars[1])),
     "bars[0].mass = -1 is not allowed"),
    ("Missing", errors.MissingValueError, lambda p: _jitter("lowpass"), "correlation_time is missing"),
    ("Invalid", errors.InvalidValueError, lambda p: _jitter("pink"), "'pink' is not one of"),
    ("Collision", errors.ClearanceError, lambda p: p.check_distance(0.01), "d0 must be greater than"),
    ("BodiesOverlap", errors.OverlapError, lambda p: p.replace(bars=(p.bars[0], p.bars[0])),
     "would collide"),
    ("SingularFieldPoint", errors.SingularPointError,
     lambda p: gravpy.body_field(PointBody((0.0,), (0.0,), (0.0,), (1.0,), x=0.0), (0.0, 0.0, 0.0)),
     "lies on a point mass"),
    ("UnknownConfiguration", errors.ConfigurationError, lambda p: _sweep(p, ["CW-CW-CW"]),
     "unknown configuration 'CW-CW-CW'"),
    ("UnknownMode", errors.ModeError, lambda p: _sweep(p, ["CW-CW"], mode="bending9"),
     "unknown mode 'bending9'"),
    ("SetupFile", errors.SetupFileError, lambda p: _gravpy.parse_setup("bad = "), "setup file: line 1"),
    ("TooLarge", errors.TooLargeError, _too_large, "too large"),
]


@pytest.mark.parametrize(("variant", "cls", "call", "message"), CASES, ids=[c[0] for c in CASES])
def test_each_kernel_error_variant_is_raised_as_its_own_class(
    paper: Setup, variant: str, cls: type[BaseException], call: Callable[[Setup], object], message: str
) -> None:
    with pytest.raises(cls, match=message.replace("[", r"\[").replace("(", r"\(")) as info:
        call(paper)
    assert type(info.value) is cls, f"{variant}: {type(info.value).__name__}"
    # Existing `except ValueError` code keeps working.
    assert isinstance(info.value, (ValueError, gravpy.errors.GravpyError))


def test_the_classes_form_the_documented_hierarchy() -> None:
    gravpy_errors = [getattr(errors, n) for n in errors.__all__
                     if isinstance(getattr(errors, n), type) and n != "InternalError"]
    assert all(issubclass(c, errors.GravpyError) and issubclass(c, ValueError) for c in gravpy_errors)
    assert issubclass(errors.ClearanceError, errors.GeometryError)
    assert issubclass(errors.GeometryError, errors.SetupError)
    assert issubclass(errors.SetupFileError, errors.InputFileError)
    assert issubclass(errors.SetupFileError, errors.SetupError)
    assert issubclass(errors.ArgumentTypeError, TypeError)
    assert issubclass(errors.InternalError, RuntimeError)
    # Every class is in the module's table of variants.
    for name in errors.__all__:
        if name not in ("GravpyError", "ArgumentTypeError", "SetupError", "GeometryError",
                        "InputFileError", "with_context"):
            assert f":class:`{name}`" in (errors.__doc__ or ""), name


def test_python_side_checks_raise_the_same_classes(paper: Setup, tmp_path: Any) -> None:
    with pytest.raises(errors.OutOfRangeError, match="harmonic = 40"):
        gravpy.sweep(paper, 0.3, harmonics=[40])
    with pytest.raises(errors.InputFileError, match="cannot read it"):
        gravpy.read_sweep_csv(tmp_path / "missing.csv")
    bad = tmp_path / "bad.toml"
    bad.write_text("bad = \n")
    with pytest.raises(errors.SetupFileError, match="bad.toml"):
        gravpy.load_setup(bad)
    with pytest.raises(errors.ArgumentTypeError, match="bars"):
        Setup(detector=paper.detector, bars=paper.bars[0])  # type: ignore[arg-type]
    with pytest.raises(errors.TooLargeError, match="cap"):
        gravpy.modal_forces(0.3, np.zeros((1_000_001, 2)), setup=paper)


def test_a_file_that_cannot_be_written_is_an_output_file_error(tmp_path: Any) -> None:
    """No gravkernel variant is about writing: a class of its own, not the GravpyError base."""
    from gravpy.io.files import write_text

    with pytest.raises(errors.OutputFileError, match="sweep file .*: is a folder, not a file") as info:
        write_text(tmp_path, "x", what="sweep file")
    assert type(info.value) is errors.OutputFileError
    with pytest.raises(errors.OutputFileError, match="--out .*x.txt: cannot write it") as info:
        write_text(tmp_path / "missing" / "x.txt", "x")
    assert type(info.value) is errors.OutputFileError and isinstance(info.value, ValueError)
