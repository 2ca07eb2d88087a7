"""``RotorSeries`` with a bound (issue 23, items 3 and 6): each series carries a bound on its
error between the samples, for values and slopes, that covers the error measured against the
direct force and a twice-as-fine series from 0.296 m to near contact; ``rotor_series`` doubles
its samples to a tolerance and warns when a cap stops it; ``eval`` bounds its memory and caps
its work by angles x harmonics."""

from __future__ import annotations

import tracemalloc
import warnings

import numpy as np
import pytest

import gravpy
from gravpy import AxisRule, Resolution, errors
from gravpy._engine.limits import MAX_SERIES_TERMS


def _measured(d0: float, series: list[gravpy.RotorSeries]) -> list[tuple[float, float]]:
    """Largest |S - F| / P (F direct) and |S' - F'| / D (F' of a series of at least 8192 samples,
    converged from 0.2552 m on) between samples."""
    n = series[0].samples
    fine = gravpy.rotor_series(d0, resolution=Resolution.default().replace(angles=max(2 * n, 8192)),
                               tolerance=None)
    m = max(n, 256)
    phi = (np.arange(m) + 0.5137) * 360.0 / m  # off the samples of every series
    direct = gravpy.modal_forces(d0, np.stack([phi, phi], axis=-1))
    out = []
    for k, s in enumerate(series):
        w = np.full(len(s.coefficients), 2.0)
        w[0] = 1.0
        if s.samples % 2 == 0:
            w[-1] = 1.0
        a = w * np.abs(s.coefficients)
        peak, slope_peak = a.sum(), (np.arange(len(a)) * a).sum()
        value, slope = s.eval_with_derivative(phi)
        _, reference = fine[k].eval_with_derivative(phi)
        out.append((float(np.max(np.abs(value - direct[:, k])) / peak),
                    float(np.max(np.abs(slope - reference)) / slope_peak)))
    return out


@pytest.mark.parametrize("d0", [0.296, 0.26, 0.2552])
def test_the_default_series_meets_its_tolerance_and_its_bound_covers_the_measured_error(d0: float) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the default tolerance is met: no warning
        series = gravpy.rotor_series(d0)
    for s, (value, slope) in zip(series, _measured(d0, series)):
        assert s.value_error <= 1e-6 and s.derivative_error <= 1e-6 and s.meets_tolerance(1e-6)
        # Below 1e-13 (values) and 1e-10 (slopes) the references' own rounding is measured.
        assert s.value_error >= value or value < 1e-13, (s.samples, s.value_error, value)
        assert s.derivative_error >= slope or slope < 1e-10, (s.samples, s.derivative_error, slope)
        # Tight where there is more than rounding to bound.
        assert s.value_error <= 100 * value or value < 1e-12, (s.samples, s.value_error, value)


@pytest.mark.parametrize("d0", [0.296, 0.26, 0.2552])
def test_the_64_angle_bound_covers_the_measured_error(d0: float) -> None:
    # The figures: 2.8e-5 of the peak at 0.296 m, 3.1e-3 at 0.26 m, 2.2e-2 at 0.2552 m.
    series = gravpy.rotor_series(d0, tolerance=None)
    for s, (value, slope) in zip(series, _measured(d0, series)):
        assert s.samples == 64
        assert value <= s.value_error <= 100 * value
        # The known shortfall (docs/design.md#the-rotorseries-interpolation-bound): near contact
        # the slope's bound at 64 angles is up to 2x short; rotor_series' default doubles on.
        assert slope <= s.derivative_error or (d0 < 0.28 and slope <= 2.5 * s.derivative_error)


def test_the_sample_count_follows_the_gap_and_without_tolerance_stays_the_resolutions() -> None:
    counts = [gravpy.rotor_series(d0)[0].samples for d0 in (0.5, 0.296, 0.2552)]
    assert counts[0] <= counts[1] < counts[2], counts
    fixed = gravpy.rotor_series(0.2552, tolerance=None)
    assert [s.samples for s in fixed] == [64, 64]
    # A resolution that already meets the tolerance gives the fixed-count series exactly.
    assert gravpy.rotor_series(0.5) == gravpy.rotor_series(0.5, tolerance=None)


def test_a_tolerance_the_cap_cannot_meet_warns_naming_it() -> None:
    one_point = AxisRule(1, 1)
    cheap = Resolution.default().replace(
        bar_length=AxisRule(2, 1), bar_width=one_point, bar_height=one_point,  # off the axis
        detector_length=AxisRule(2, 1), detector_width=one_point, detector_height=one_point,
        angles=16384)
    with pytest.warns(gravpy.NumericalAccuracyWarning, match=r"tolerance = 1e-300.*65536") as caught:
        series = gravpy.rotor_series(0.3, resolution=cheap, tolerance=1e-300)
    assert len(caught) == 1 and "\n" not in str(caught[0].message)
    assert series[0].samples == 65536


@pytest.mark.parametrize("bad, cls", [(0.0, errors.OutOfRangeError), (-1e-6, errors.OutOfRangeError),
                                      (float("nan"), errors.OutOfRangeError),
                                      (float("inf"), errors.OutOfRangeError)])
def test_a_bad_tolerance_is_refused_naming_it(bad: float, cls: type[Exception]) -> None:
    with pytest.raises(cls, match="tolerance"):
        gravpy.rotor_series(0.3, tolerance=bad)


def test_a_hand_made_series_carries_the_bound_of_its_coefficients() -> None:
    # The Poisson kernel (1 - r^2) / (1 - 2 r cos phi + r^2): c_k = r^|k|, known exactly.
    r, n = 0.8, 128
    phi = 2 * np.pi * np.arange(n) / n
    samples = (1 - r * r) / (1 - 2 * r * np.cos(phi) + r * r)
    s = gravpy.RotorSeries(coefficients=np.fft.rfft(samples) / n, samples=n, phase_offset_deg=0.0)
    off = np.degrees(2 * np.pi * (np.arange(4 * n) + 0.37) / (4 * n))
    exact = (1 - r * r) / (1 - 2 * r * np.cos(np.radians(off)) + r * r)
    actual = np.max(np.abs(s.eval(off) - exact)) / (2 * np.abs(s.coefficients).sum())
    assert actual <= s.value_error <= 100 * actual
    constant = gravpy.RotorSeries(coefficients=np.array([2.0, 0, 0]), samples=4, phase_offset_deg=0.0)
    assert constant.value_error == constant.derivative_error == 0.0


def test_eval_caps_angles_times_harmonics_with_one_line() -> None:
    # Issue 23, item 6: this raised a bare MemoryError ("373 GiB").
    s = gravpy.RotorSeries(np.zeros(50001), 100000, 0.0)
    with pytest.raises(errors.TooLargeError) as caught:
        s.eval(np.zeros(1_000_000))
    message = str(caught.value)
    assert "angle_deg" in message and "50001 harmonics" in message and f"{MAX_SERIES_TERMS:.0e}" in message
    assert "\n" not in message


def test_eval_memory_stays_bounded_and_chunks_give_the_same_values() -> None:
    rng = np.random.default_rng(7)
    c = rng.normal(size=50001) * 0.9 ** np.arange(50001)
    s = gravpy.RotorSeries(c.astype(np.complex128), 100000, 0.0)
    angles = rng.uniform(0, 360, 400)  # 2e7 terms: 320 MB in one piece
    tracemalloc.start()
    value, slope = s.eval_with_derivative(angles)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 100e6, f"{peak / 1e6:.0f} MB"
    one, one_slope = s.eval_with_derivative(angles[:3])
    assert np.array_equal(value[:3], one) and np.array_equal(slope[:3], one_slope)


def test_eval_of_a_huge_angle_is_finite_and_a_turn_of_it() -> None:
    s = gravpy.rotor_series(0.3, tolerance=None)[0]
    assert np.isfinite(s.eval(1e300)).all()
    assert s.eval(1e300) == s.eval(np.fmod(1e300, 360.0))
    assert s.eval(-30.0) == s.eval(np.array([-30.0]))[0]
