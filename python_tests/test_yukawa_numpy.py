"""The Yukawa part of a bar's modal force against an independent numpy double integral.

What is checked: for the paper's setup at d0 = 0.3 m, the Yukawa part of bar 1's modal force
on the first bending mode (3D model, docs/design.md#3d-generalised-force),

  F_Y(phi) = F(phi; Yukawa(alpha=1, lambda)) - F(phi; Newton),

from ``gravpy.modal_forces`` with the point-mass bar model at a fine resolution, at the rotor
angles 60, 90 and 120 degrees and the ranges lambda = 1, 0.1 and 0.01 m, against

  F_Y = sum over bar nodes e, beam nodes b of  G rho_bar w_e rho_beam w_b
        alpha (1 + r/lambda) e^(-r/lambda) / r^3 [(y_e - y_b) U(x_b) - (x_e - x_b) y_b U'(x_b)]

the 6D integral over the bar's volume and the beam's volume written out here from the
design's formulas (pair force, free-free mode U, 3D generalised force). They must agree
to 1e-8 relative.

Why it is independent: nothing of gravpy's is used but the setup's numbers (length, width,
height, mass, position of the beam and the bar) and the value under test. The quadrature
is Gauss-Legendre from numpy in cells of this file's own making: graded, not equal, along
the bar's length and the beam's (small cells at the bar's end nearest the beam and at the
point of the beam facing it, each cell c (min(gap, lambda) + distance) long, and at most
4 lambda, so that an order-8 rule has its points less than lambda/2 apart; one cell across
each section). The mode, its slope, the rotation of the bar, the Yukawa factor and the
projection on the mode's displacement (-y U', U, 0) are written here, not called; the z
mirror symmetry of the pair (the bar and the beam are centred on z = 0) halves the beam's
nodes. The sum runs in numpy in chunks of at most ``_CHUNK`` pairs.

Convergence: the integral is computed at orders (length, cross-section) (4, 3), doubled to
(8, 6), and at (7, 5) on the same cells. Gauss-Legendre converges geometrically here (the
integrand is analytic on each cell), so doubling every order about squares the relative
error: the (4, 3)-(8, 6) difference (asserted below 1e-4) bounds the fine error by ~1e-8,
and (7, 5) agreeing with (8, 6) to 1e-9 shows it directly (measured: 1e-5 and 2e-10 at
worst). gravpy's rule is then required to give the same numbers to 1e-8 relative at every
range (measured: 2e-10 at worst, at lambda = 1 cm and 90 degrees).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import pytest
from numpy.polynomial.legendre import leggauss

import gravpy
from gravpy import AxisRule, Resolution, Setup, Yukawa, paper_setup

FloatArray = npt.NDArray[np.float64]

#: First free-free root of cos(beta) cosh(beta) = 1 (docs/design.md#detector-and-modes).
BETA1 = 4.730040744862704
D0 = 0.3
ANGLES_DEG = (60.0, 90.0, 120.0)
ALPHA = 1.0
#: Largest number of (beam node, bar node) pairs held in memory at once (16 MB an array).
_CHUNK = 2_000_000
#: Cell growth of the graded rules: cell k is c (h0 + s_k) long, s_k its start's distance.
_GROWTH = 1.0

#: gravpy's rule: default() with the bar's length 4x and the detector's 4x finer (points
#: 0.5/240 m and 1/384 m apart, below lambda/2 = 5 mm) and 5 points across every section.
GRAVPY_RESOLUTION = (
    Resolution.default()
    .refined("bar_length", 4)
    .refined("detector_length", 4)
    .replace(
        bar_model="points",
        bar_width=AxisRule(1, 5),
        bar_height=AxisRule(1, 5),
        detector_width=AxisRule(1, 5),
        detector_height=AxisRule(1, 5),
    )
)

GRAVPY_RTOL = 1e-8
FINE_AGREEMENT = 1e-9
DOUBLING_AGREEMENT = 1e-4


@dataclass(frozen=True)
class Orders:
    """Gauss-Legendre points per cell along the lengths and across the sections."""

    length: int
    section: int


def _graded_edges(a: float, b: float, start: float, h0: float, h_max: float) -> FloatArray:
    """Cell edges on [a, b] growing away from ``start`` on both sides: each cell is
    min(c (h0 + s), h_max) long, s being the distance of its inner edge from ``start``."""

    def side(length: float) -> list[float]:
        edges = [0.0]
        while edges[-1] < length:
            edges.append(edges[-1] + min(_GROWTH * (h0 + edges[-1]), h_max))
        edges[-1] = length
        # A sliver at the end joins its neighbour.
        if len(edges) > 2 and edges[-1] - edges[-2] < 0.3 * (edges[-2] - edges[-3]):
            del edges[-2]
        return edges

    right = [start + s for s in side(b - start)] if b > start else [start]
    left = [start - s for s in side(start - a)] if start > a else [start]
    return np.unique(np.array(left + right, dtype=np.float64))


def _gauss(edges: FloatArray, order: int) -> tuple[FloatArray, FloatArray]:
    """Gauss-Legendre nodes and weights of ``order`` points in each cell between ``edges``."""
    t, w = leggauss(order)
    half = 0.5 * np.diff(edges)
    mid = 0.5 * (edges[1:] + edges[:-1])
    nodes: FloatArray = (mid[:, None] + half[:, None] * t[None, :]).ravel()
    weights: FloatArray = (half[:, None] * w[None, :]).ravel()
    return nodes, weights


def _mode(x: FloatArray, length: float) -> tuple[FloatArray, FloatArray]:
    """The first free-free mode U (U(0) = 1) and its slope U' at ``x``."""
    b = BETA1 / length
    s = (math.cosh(BETA1) - math.cos(BETA1)) / (math.sinh(BETA1) - math.sin(BETA1))
    bx = b * x
    u: FloatArray = 0.5 * (np.cosh(bx) + np.cos(bx) - s * (np.sinh(bx) + np.sin(bx)))
    du: FloatArray = 0.5 * b * (np.sinh(bx) - np.sin(bx) - s * (np.cosh(bx) + np.cos(bx)))
    return u, du


def numpy_yukawa_part(setup: Setup, d0: float, phi_deg: float, lam: float, orders: Orders) -> float:
    """The Yukawa part (alpha = ALPHA) of bar 1's 3D modal force on the first bending mode."""
    det, bar = setup.detector, setup.bars[0]
    big_g = setup.gravitational_constant
    length, width, height = det.length, det.width, det.height
    phi = math.radians(phi_deg)
    cos_phi, sin_phi = math.cos(phi), math.sin(phi)
    # The scale of the first cells: the gap between the bar's near end and the beam, or the
    # range if shorter. The bar's end u = -l/2 is the nearer one for 0 < phi < 180 degrees.
    gap = d0 - 0.5 * bar.length * sin_phi - 0.5 * width
    assert gap > 0.0 and sin_phi > 0.1
    h0, h_max = min(gap, lam), 4.0 * lam
    x_facing = min(max(bar.x - 0.5 * bar.length * cos_phi, 0.0), length)

    # Beam: x along the axis (graded about the point facing the bar's end), y across its
    # width, z > 0 only (the pair is symmetric under z -> -z: the weights are doubled).
    xb, wxb = _gauss(_graded_edges(0.0, length, x_facing, h0, h_max), orders.length)
    yb, wyb = _gauss(np.array([-0.5 * width, 0.5 * width]), orders.section)
    zb, wzb = _gauss(np.array([0.0, 0.5 * height]), orders.section)
    rho = det.mass / (length * width * height)
    bx, by, bz = (a.ravel() for a in np.meshgrid(xb, yb, zb, indexing="ij"))
    wb = (2.0 * rho * wxb[:, None, None] * wyb[None, :, None] * wzb[None, None, :]).ravel()
    u, du = _mode(bx, length)
    along_y = wb * u  # phi_y = U
    along_x = -wb * by * du  # phi_x = -y U'

    # Bar: u along its long axis (graded from the near end), v across, t up; turned by phi
    # about the vertical line through (x_1, d0).
    ue, wue = _gauss(
        _graded_edges(-0.5 * bar.length, 0.5 * bar.length, -0.5 * bar.length, h0 / sin_phi, h_max),
        orders.length,
    )
    ve, wve = _gauss(np.array([-0.5 * bar.width, 0.5 * bar.width]), orders.section)
    te, wte = _gauss(np.array([-0.5 * bar.height, 0.5 * bar.height]), orders.section)
    uu, vv, tt = np.meshgrid(ue, ve, te, indexing="ij")
    ex = (bar.x + uu * cos_phi - vv * sin_phi).ravel()
    ey = (d0 + uu * sin_phi + vv * cos_phi).ravel()
    ez = tt.ravel()
    density = bar.mass / (bar.length * bar.width * bar.height)
    gm = (big_g * ALPHA * density * wue[:, None, None] * wve[None, :, None] * wte[None, None, :]).ravel()

    total = 0.0
    rows = max(1, _CHUNK // ex.size)
    for i in range(0, bx.size, rows):
        sl = slice(i, i + rows)
        dx = ex[None, :] - bx[sl, None]
        dy = ey[None, :] - by[sl, None]
        dz = ez[None, :] - bz[sl, None]
        r2 = dx * dx
        r2 += dy * dy
        r2 += dz * dz
        r = np.sqrt(r2)
        q = r / lam
        # G m alpha (1 + r/lambda) e^(-r/lambda) / r^3: the Yukawa part's field per unit d.
        k = np.exp(-q)
        k *= 1.0 + q
        k /= r2 * r
        k *= gm[None, :]
        gx = np.einsum("ij,ij->i", k, dx)
        gy = np.einsum("ij,ij->i", k, dy)
        total += float(along_y[sl] @ gy + along_x[sl] @ gx)
    return total


def gravpy_yukawa_part(setup: Setup, d0: float, angles_deg: FloatArray, lam: float) -> FloatArray:
    """(modal force of bar 1 with Yukawa(ALPHA, lam)) - (without), from gravpy."""
    # Bar 2 is held pointing at the detector; only bar 1's column is used.
    angles = np.stack([angles_deg, np.full_like(angles_deg, 90.0)], axis=-1)
    newton = gravpy.modal_forces(d0, angles, setup=setup, resolution=GRAVPY_RESOLUTION)
    yukawa = gravpy.modal_forces(
        d0, angles, setup=setup.replace(yukawa=Yukawa(ALPHA, lam)), resolution=GRAVPY_RESOLUTION
    )
    part: FloatArray = (yukawa - newton)[:, 0]
    return part


def test_the_setup_is_the_one_the_integral_is_written_for() -> None:
    setup = paper_setup()
    det, bar = setup.detector, setup.bars[0]
    assert (det.length, det.width, det.height, det.mass) == (1.0, 8.49e-3, 16.97e-3, 0.6477)
    assert (bar.length, bar.width, bar.height, bar.mass, bar.x, bar.z) == (
        0.49986, 10.06e-3, 10.06e-3, 0.9708, 0.1, 0.0
    )
    assert (bar.eccentricity_x, bar.eccentricity_y, bar.phase_offset_deg) == (0.0, 0.0, 0.0)
    assert setup.misalignment_deg == 0.0 and setup.yukawa is None and setup.bodies == ()


@pytest.mark.parametrize("lam", [1.0, 0.1, 0.01], ids=["1m", "10cm", "1cm"])
def test_yukawa_part_of_the_modal_force_matches_a_numpy_double_integral(lam: float) -> None:
    setup = paper_setup()
    coarse = np.array([numpy_yukawa_part(setup, D0, p, lam, Orders(4, 3)) for p in ANGLES_DEG])
    fine = np.array([numpy_yukawa_part(setup, D0, p, lam, Orders(8, 6)) for p in ANGLES_DEG])
    check = np.array([numpy_yukawa_part(setup, D0, p, lam, Orders(7, 5)) for p in ANGLES_DEG])
    # Doubling every order: the coarse error is small already, the fine one about its square.
    np.testing.assert_allclose(coarse, fine, rtol=DOUBLING_AGREEMENT, atol=0.0)
    np.testing.assert_allclose(check, fine, rtol=FINE_AGREEMENT, atol=0.0)
    # The term is not negligible: a range of 1 cm still reaches the beam at 90 degrees.
    assert np.all(fine > 0.0)

    computed = gravpy_yukawa_part(setup, D0, np.array(ANGLES_DEG), lam)
    np.testing.assert_allclose(computed, fine, rtol=GRAVPY_RTOL, atol=0.0)
