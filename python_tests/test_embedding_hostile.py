"""Review findings on the embedding API (issue 13): wrong types, counts and non-finite values
raise the gravpy.errors class naming the argument (never numpy's or pyo3's own exception),
and ``RotorSeries`` checks its fields and compares by value."""

from __future__ import annotations

import warnings
from typing import Any, Callable

import numpy as np
import pytest

import gravpy
from gravpy import AxisRule, Resolution, errors

FAST = Resolution.default().replace(angles=16)


@pytest.fixture(scope="module")
def series() -> gravpy.RotorSeries:
    return gravpy.rotor_series(0.3, resolution=FAST, tolerance=None)[0]


def _bar() -> gravpy.Bar:
    return gravpy.paper_setup().bars[0]


#: (call, class, words the message must hold).
WRONG: list[tuple[Callable[[], Any], type[errors.GravpyError], str]] = [
    (lambda: gravpy.modal_forces(0.3, ["a", "b"]), errors.ArgumentTypeError, "angles_deg = ['a', 'b']"),
    (lambda: gravpy.modal_forces(0.3, [1j, 2]), errors.ArgumentTypeError, "angles_deg = [1j, 2]"),
    (lambda: gravpy.modal_forces(0.3, [[90.0, 90.0], [90.0]]), errors.InvalidValueError, "angles_deg"),
    (lambda: gravpy.body_field(_bar(), ([1j], 0, 0)), errors.ArgumentTypeError, "coordinates[0] = [1j]"),
    (lambda: gravpy.body_field(_bar(), (0, ["a"], 0)), errors.ArgumentTypeError, "coordinates[1] = ['a']"),
    (lambda: gravpy.field([[0.0, 0.5, "a"]]), errors.ArgumentTypeError, "points ="),
    (lambda: gravpy.modal_forces(0.3, [90.0, 90.0], threads=-1), errors.OutOfRangeError, "threads = -1"),
    (lambda: gravpy.modal_forces(0.3, [90.0, 90.0], threads=2**70), errors.OutOfRangeError, "threads = 1180"),
    (lambda: gravpy.rotor_series(0.3, threads=-1), errors.OutOfRangeError, "threads = -1"),
    (lambda: gravpy.rotor_series(0.3, threads=0), errors.OutOfRangeError, "from 1 to 1024"),
    (lambda: gravpy.field([[0.0, 0.5, 0.0]], threads=-1), errors.OutOfRangeError, "threads = -1"),
]


@pytest.mark.parametrize("call, cls, words", WRONG)
def test_a_wrong_argument_raises_its_class_naming_it(call: Callable[[], Any], cls: type[Exception],
                                                     words: str) -> None:
    with pytest.raises(cls) as caught:
        call()
    assert type(caught.value) is cls and words in str(caught.value)


def test_body_field_shapes_that_do_not_broadcast_still_say_so() -> None:
    with pytest.raises(errors.InvalidValueError, match="do not broadcast"):
        gravpy.body_field(_bar(), ([0.0, 1.0], [0.0, 1.0, 2.0], 0.0))


def test_body_field_names_a_non_finite_angle_or_centre_in_its_own_terms() -> None:
    # The extension would say "angle = NaN ... (rad)": not what the caller passed.
    for bad in (np.nan, np.inf, -np.inf):
        with pytest.raises(errors.OutOfRangeError, match=r"^angle_deg = .* finite \(deg\)"):
            gravpy.body_field(_bar(), ([1.0], 0.0, 0.0), angle_deg=bad)
        with pytest.raises(errors.OutOfRangeError, match=r"^centre\[1\] = .* finite \(m\)"):
            gravpy.body_field(_bar(), ([1.0], 0.0, 0.0), centre=(0.0, bad, 0.0))


def test_series_eval_refuses_text_and_non_finite_angles(series: gravpy.RotorSeries) -> None:
    with pytest.raises(errors.ArgumentTypeError, match="angle_deg = 'a'"):
        series.eval("a")
    for bad in (np.nan, np.inf, [0.0, -np.inf]):
        with pytest.raises(errors.OutOfRangeError, match="angle_deg.*finite"):
            series.eval(bad)
        with pytest.raises(errors.OutOfRangeError, match="angle_deg.*finite"):
            series.eval_with_derivative(bad)
    assert np.isfinite(series.eval([0.0, 90.0, 1e6])).all()


@pytest.mark.parametrize("fields, cls, words", [
    ({"coefficients": np.ones(3), "samples": 100, "phase_offset_deg": 0.0}, errors.InvalidValueError, "shape (51,)"),
    ({"coefficients": np.ones((2, 2)), "samples": 2, "phase_offset_deg": 0.0}, errors.InvalidValueError, "shape (2,)"),
    ({"coefficients": np.ones(3), "samples": 4, "phase_offset_deg": np.nan}, errors.OutOfRangeError,
     "phase_offset_deg = nan"),
    ({"coefficients": np.array([1.0, np.inf]), "samples": 2, "phase_offset_deg": 0.0}, errors.OutOfRangeError,
     "finite"),
    ({"coefficients": np.ones(1), "samples": 1, "phase_offset_deg": 0.0}, errors.OutOfRangeError, "samples = 1"),
    ({"coefficients": np.ones(3), "samples": 4.0, "phase_offset_deg": 0.0}, errors.ArgumentTypeError, "samples"),
    ({"coefficients": [1.0, 2.0], "samples": 2, "phase_offset_deg": 0.0}, errors.ArgumentTypeError, "coefficients"),
    ({"coefficients": np.array(["a", "b"]), "samples": 2, "phase_offset_deg": 0.0}, errors.ArgumentTypeError,
     "numbers"),
])
def test_rotor_series_checks_its_fields(fields: dict[str, Any], cls: type[Exception], words: str) -> None:
    with pytest.raises(cls, match=None) as caught:
        gravpy.RotorSeries(**fields)
    assert type(caught.value) is cls and words in str(caught.value)


def test_rotor_series_compares_by_value_and_is_not_hashable(series: gravpy.RotorSeries) -> None:
    twin = gravpy.RotorSeries(coefficients=series.coefficients.copy(), samples=series.samples,
                              phase_offset_deg=series.phase_offset_deg)
    assert twin == series and not twin != series
    other = gravpy.RotorSeries(coefficients=series.coefficients * 2, samples=series.samples,
                               phase_offset_deg=series.phase_offset_deg)
    assert other != series and series != "a series"
    with pytest.raises(TypeError, match="unhashable"):
        hash(series)
    # The stored array is the series' own, read-only: a frozen value cannot change under it.
    raw = np.ones(3)
    made = gravpy.RotorSeries(coefficients=raw, samples=4, phase_offset_deg=0.0)
    raw[0] = 5.0
    assert made.coefficients.dtype == np.complex128 and made.coefficients[0] == 1.0
    with pytest.raises(ValueError, match="read-only"):
        made.coefficients[0] = 2.0


def test_numerical_accuracy_warnings_point_at_the_caller() -> None:
    """Through the @checked wrapper and through convergence_study, the warning names this
    file (a fixed stacklevel named gravpy's arguments.py)."""
    coarse = Resolution.default().replace(detector_length=AxisRule(4, 2), bar_length=AxisRule(2, 2))
    calls = [
        lambda: gravpy.sweep(d0=0.3, configs=["CW-CCW"], harmonics=[4], resolution=coarse),
        lambda: gravpy.convergence_study(d0=[0.3], configs=["CW-CCW"], harmonics=[4], resolution=coarse),
        lambda: gravpy.sweep(d0=[0.3], configs=["CCW-CW"], harmonics=[2], error_estimate=True,
                             resolution=Resolution.paper().replace(bar_length=AxisRule(10, 1))),
    ]
    for call in calls:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            call()
        accuracy = [w for w in caught if issubclass(w.category, gravpy.NumericalAccuracyWarning)]
        assert accuracy, "the coarse resolution should warn"
        assert {w.filename for w in accuracy} == {__file__}, [(w.filename, w.lineno) for w in accuracy]
