"""The embedding API: modal forces at any rotor angles, each rotor's Fourier series, and the
field of a bare body, against the harmonic path, an FFT and a dense quadrature."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import gravpy
from gravpy import Bar, PointBody, Resolution, Setup


@pytest.fixture(scope="module")
def asymmetric(paper: Setup) -> Setup:
    """The paper's setup with an eccentric bar 1 (odd harmonics), bar 2 offset by 17 deg and a
    misalignment, so that a wrong offset, sign or symmetry shows."""
    b1, b2 = paper.bars
    return paper.replace(
        bars=(dataclasses.replace(b1, eccentricity_x=2e-3, eccentricity_y=-1e-3),
              dataclasses.replace(b2, phase_offset_deg=17.0)),
        misalignment_deg=0.6,
    )


def _peak(series: gravpy.RotorSeries) -> float:
    return float(np.sum(2.0 * np.abs(series.coefficients)))


def test_modal_forces_keep_the_shape_of_the_angles(asymmetric: Setup) -> None:
    angles = np.full((2, 3, 2), 90.0)
    angles[1, :, 0] = np.array([0.0, 45.0, 200.0])
    f = gravpy.modal_forces(0.3, angles, setup=asymmetric)
    assert f.shape == angles.shape
    one = gravpy.modal_forces(0.3, angles[1, 2], setup=asymmetric)
    assert one.shape == (2,)
    np.testing.assert_allclose(one, f[1, 2], rtol=1e-15)


def test_series_and_direct_evaluation_agree_to_1e_12_of_the_peak_at_256_angles(asymmetric: Setup) -> None:
    res = dataclasses.replace(Resolution.default(), angles=256)
    d0 = 0.33
    series = gravpy.rotor_series(d0, setup=asymmetric, resolution=res)
    assert [s.samples for s in series] == [256, 256]
    # On the samples and half-way between them, where a truncated or wrongly weighted series
    # is worst.
    phi = np.arange(512) * 360.0 / 512
    direct = gravpy.modal_forces(d0, np.stack([phi, phi], axis=-1), setup=asymmetric, resolution=res)
    for k, s in enumerate(series):
        err = np.max(np.abs(s.eval(phi) - direct[:, k])) / _peak(s)
        assert err < 1e-12, f"rotor {k}: {err:.2e} of the peak"


def test_fft_of_modal_forces_over_a_turn_reproduces_bar_coefficients(asymmetric: Setup) -> None:
    d0 = 0.35
    res = Resolution.default()
    n = res.angles
    own = gravpy.sweep(asymmetric, [d0], configs=["CCW-CCW"], harmonics=[2]).bar_coefficients[0]
    for k, bar in enumerate(asymmetric.bars):
        # The own angle 2 pi j / N is the absolute angle minus the offset modal_forces adds:
        # the bar's own plus the misalignment, which turns the angle reference with it.
        phi = np.arange(n) * 360.0 / n - bar.phase_offset_deg - asymmetric.misalignment_deg
        f = gravpy.modal_forces(d0, np.stack([phi, phi], axis=-1), setup=asymmetric)[:, k]
        got = np.fft.rfft(f) / n
        peak = np.max(np.abs(own[k]))
        np.testing.assert_allclose(got, own[k], rtol=0, atol=1e-12 * peak)
        assert np.abs(own[k][1]) > 1e-6 * peak or k == 1  # bar 1's eccentricity is visible


def test_series_harmonics_carry_the_phase_offset_and_the_slope_is_the_derivative(asymmetric: Setup) -> None:
    own = gravpy.sweep(asymmetric, [0.3], configs=["CCW-CCW"], harmonics=[2]).bar_coefficients[0]
    series = gravpy.rotor_series(0.3, setup=asymmetric, tolerance=None)  # the fixed 64 angles
    for k, s in enumerate(series):
        offset = np.radians(asymmetric.bars[k].phase_offset_deg + asymmetric.misalignment_deg)
        assert s.phase_offset_deg == pytest.approx(np.degrees(offset), rel=1e-14)
        assert s.max_harmonic == 32
        expected = own[k] * np.exp(1j * np.arange(33) * offset)
        np.testing.assert_allclose(s.coefficients, expected, rtol=0, atol=1e-15 * abs(own[k][2]))
        assert s.harmonic(2) == complex(s.coefficients[2])
        with pytest.raises(ValueError, match="from 0 to 32"):
            s.harmonic(33)
        h = 1e-4  # degrees
        phi = np.array([0.0, 40.0, 115.0, 252.0])
        _, slope = s.eval_with_derivative(phi)
        fd = (s.eval(phi + h) - s.eval(phi - h)) / np.radians(2 * h)
        np.testing.assert_allclose(slope, fd, rtol=0, atol=1e-6 * _peak(s))


def test_modal_forces_refuse_bad_angles_with_the_argument_named(paper: Setup) -> None:
    with pytest.raises(ValueError, match="one angle per rotor"):
        gravpy.modal_forces(0.3, [90.0, 90.0, 90.0], setup=paper)
    with pytest.raises(ValueError, match="finite"):
        gravpy.modal_forces(0.3, [90.0, float("nan")], setup=paper)
    with pytest.raises(ValueError, match="d0"):
        gravpy.modal_forces(0.01, [90.0, 90.0], setup=paper)


BAR = Bar(length=0.5, width=0.1, height=0.2, mass=20.0, x=0.0)


def _dense_quadrature(bar: Bar, points: np.ndarray, g: float) -> np.ndarray:
    """The field of the centred bar at ``points`` (N, 3) by 16^3 sub-boxes of an 8^3 Gauss
    rule each: numpy's Gauss-Legendre nodes, independent of gravkernel."""
    t, w = np.polynomial.legendre.leggauss(8)
    size = np.array([bar.length, bar.width, bar.height])
    rho = bar.mass / np.prod(size)
    cells = 16
    h = size / cells
    axes = [(-0.5 * size[d] + h[d] * (np.arange(cells)[:, None] + 0.5 + 0.5 * t[None, :])).ravel()
            for d in range(3)]
    weights = np.tile(w, cells) * 0.5
    qx, qy, qz = np.meshgrid(*axes, indexing="ij")
    wx, wy, wz = np.meshgrid(weights * h[0], weights * h[1], weights * h[2], indexing="ij")
    dm = (rho * wx * wy * wz).ravel()
    q = np.stack([qx.ravel(), qy.ravel(), qz.ravel()], axis=-1)
    out = []
    for p in points:
        r = q - p
        r2 = np.einsum("ij,ij->i", r, r)
        out.append(g * (dm / (r2 * np.sqrt(r2))) @ r)
    return np.array(out)


def test_prism_body_field_matches_a_dense_quadrature_near_the_body() -> None:
    x = np.array([0.0, 0.3, -0.1])
    y = np.array([0.1, 0.02, -0.08])
    z = np.array([0.0, 0.05, 0.15])
    got = gravpy.body_field(BAR, (x, y, z), gravitational_constant=1.0)
    assert got.shape == (3, 3)
    want = _dense_quadrature(BAR, np.stack([x, y, z], axis=-1), 1.0)
    for i in range(3):
        scale = np.linalg.norm(want[i])
        np.testing.assert_allclose(got[:, i], want[i], rtol=0, atol=1e-12 * scale)


def test_body_field_broadcasts_turns_and_moves_the_body() -> None:
    x = np.linspace(-1.0, 1.0, 5)[:, None]
    y = np.array([0.4, 0.6, 0.9])[None, :]
    got = gravpy.body_field(BAR, (x, y, 0.05), angle_deg=30.0, centre=(0.2, -0.1, 0.03))
    assert got.shape == (3, 5, 3)
    # The same field in the body's frame: undo the move and the turn.
    c, s = np.cos(np.radians(30.0)), np.sin(np.radians(30.0))
    xb, yb = np.broadcast_arrays(x - 0.2, y + 0.1)
    u, v = c * xb + s * yb, -s * xb + c * yb
    ref = gravpy.body_field(BAR, (u, v, np.full_like(u, 0.02)))
    np.testing.assert_allclose(got[0], c * ref[0] - s * ref[1], rtol=1e-13, atol=1e-22)
    np.testing.assert_allclose(got[1], s * ref[0] + c * ref[1], rtol=1e-13, atol=1e-22)
    np.testing.assert_allclose(got[2], ref[2], rtol=1e-13, atol=1e-22)


def test_prism_body_field_is_finite_on_faces_edges_and_corners() -> None:
    hx, hy, hz = 0.25, 0.05, 0.1
    pts = np.array([[hx, 0, 0], [0, hy, 0], [0, 0, hz], [hx, hy, 0], [0, hy, hz],
                    [hx, hy, hz], [-hx, -hy, -hz], [0.0, 0.0, 0.0]])
    g = gravpy.body_field(BAR, tuple(pts.T))
    assert np.all(np.isfinite(g))
    # The centre of a symmetric prism feels no pull.
    assert np.all(np.abs(g[:, -1]) < 1e-20)


def test_a_point_on_a_point_mass_is_refused_by_name() -> None:
    body = PointBody(x_points=(0.0, 0.1), y_points=(0.0, 0.0), z_points=(0.0, 0.0),
                     masses=(1.0, 2.0), x=0.0)
    far = gravpy.body_field(body, ([1.0], [0.0], [0.0]), gravitational_constant=1.0)
    np.testing.assert_allclose(far[0, 0], -(1.0 / 1.0**2 + 2.0 / 0.9**2), rtol=1e-14)
    with pytest.raises(ValueError, match=r"points\[1\].*point mass"):
        gravpy.body_field(body, ([1.0, 0.1], [0.0, 0.0], [0.0, 0.0]))


def test_a_point_on_a_turned_or_moved_point_mass_is_refused_despite_rounding() -> None:
    # Turned by 90 deg the mass at x = 0.1 lands at (6e-18, 0.1, 0); moved by 0.2 it lands at
    # 0.30000000000000004. The plain sum gave ~1e24 m/s^2 there instead of an error.
    body = PointBody(x_points=(0.1, -0.1), y_points=(0.0, 0.0), z_points=(0.0, 0.0),
                     masses=(1.0, 1.0), x=0.0)
    with pytest.raises(gravpy.errors.SingularPointError, match=r"points\[0\]"):
        gravpy.body_field(body, ([0.0], [0.1], [0.0]), angle_deg=90.0)
    with pytest.raises(gravpy.errors.SingularPointError, match=r"points\[0\]"):
        gravpy.body_field(body, ([0.3], [0.0], [0.0]), centre=(0.2, 0.0, 0.0))


def test_a_bare_body_is_named_body_and_its_cost_is_bounded() -> None:
    bad = dataclasses.replace(BAR, mass=-1.0)
    with pytest.raises(gravpy.errors.OutOfRangeError, match=r"body\.mass") as err:
        gravpy.body_field(bad, (1.0, 1.0, 1.0))
    assert "bars[0]" not in str(err.value)
    r = gravpy.Resolution.default().replace(bar_length=gravpy.AxisRule(10000, 50))
    many = np.linspace(1.0, 2.0, 10**6)  # 10^6 points x over 10^6 masses: over the budget
    with pytest.raises(gravpy.errors.TooLargeError, match="force"):
        gravpy.body_field(BAR, (many, 0.5, 0.0), model="points", resolution=r)


def test_body_field_refuses_bad_coordinates_and_models() -> None:
    with pytest.raises(ValueError, match="broadcast"):
        gravpy.body_field(BAR, (np.zeros(2), np.zeros(3), 0.0))
    with pytest.raises(ValueError, match=r"\(x, y, z\)"):
        gravpy.body_field(BAR, (0.0, 0.0))
    body = PointBody(x_points=(0.0,), y_points=(0.0,), z_points=(0.0,), masses=(1.0,), x=0.0)
    with pytest.raises(ValueError, match="only bars"):
        gravpy.body_field(body, (1.0, 0.0, 0.0), model="prism")


@pytest.mark.parametrize("n", [8, 9])
def test_the_series_interpolates_its_samples_with_the_nyquist_term_weighted_once(n: int) -> None:
    # Samples with a strong Nyquist component: F_j = (-1)^j + 0.5 cos(phi_j).
    j = np.arange(n)
    samples = np.where(j % 2 == 0, 1.0, -1.0) + 0.5 * np.cos(2 * np.pi * j / n)
    s = gravpy.RotorSeries(coefficients=np.fft.rfft(samples) / n, samples=n, phase_offset_deg=0.0)
    np.testing.assert_allclose(s.eval(j * 360.0 / n), samples, rtol=0, atol=1e-13)
