"""An independent numpy reference for the force and torque of a Newtonian calibrator rotor.

The rotor (the LIGO and Virgo Newtonian calibrators, NCal) turns about a vertical axis
through its centre ``C`` and pulls on a rigid test mass (the mirror). This module integrates
Newton's law over both bodies by brute force, with Gauss-Legendre rules from
:func:`numpy.polynomial.legendre.leggauss`, and returns the Fourier coefficients of the force
and torque over the rotor angle. It imports numpy only and shares no code with gravpy's engine
(nor with NEWT or FROMAGE): it is meant to check them.

Conventions
-----------
* The test mass is centred at the origin; its symmetry axis is x (the optical axis), z is up.
* A rotor part at (radius ``r``, angle ``theta``, height ``z``) in the rotor frame sits at
  ``C + (r cos(theta + phi), r sin(theta + phi), z)`` for the rotor angle ``phi``
  (counter-clockwise about +z).
* ``F(phi) = G sum_t sum_s m_t m_s (r_s - r_t) / |r_s - r_t|^3`` is the force on the test
  mass, ``tau(phi) = sum_t r_t x dF_t`` the torque about its centre.
* Over ``N`` angles ``phi_j = 2 pi j / N``: ``c_n = (1/N) sum_j F(phi_j) exp(-i n phi_j)``;
  the amplitude at ``n f_rot`` is ``|F_n| = 2 |c_n|``.

Shapes
------
Test masses: :class:`CylinderTM` (radius, length along x, optional two flats of width ``w``:
vertical planes parallel to the axis at ``y = +-sqrt(R^2 - (w/2)^2)``, the given mass kept),
:class:`CuboidTM`, :class:`SphereTM`, :class:`PointTM`. Rotor parts: :class:`CylinderPart`
(axis along z), :class:`PointPart`, :class:`SectorPart` (annular sector).

The cylinder cross-section is integrated per x-slice in Cartesian (y, z) with the substitution
``y = R sin(u)``, ``z = R cos(u) s`` (``u`` in ``[-u0, u0]``, ``s`` in ``[-1, 1]``), which
makes the integrand smooth up to the rim and handles the flats by ``u0 = arcsin(y_flat/R)``.
Rotor cylinders use their own polar coordinates; sectors use (r, angle, z).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence, Union

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]

#: Newton's constant, CODATA 2018, m^3 kg^-1 s^-2.
G = 6.67430e-11


# --------------------------------------------------------------------------------------------
# Quadrature
# --------------------------------------------------------------------------------------------


def gauss_rule(a: float, b: float, order: int, panels: int = 1) -> tuple[FloatArray, FloatArray]:
    """Composite Gauss-Legendre rule on ``[a, b]``.

    Parameters
    ----------
    a, b : float
        Interval ends.
    order : int
        Points per panel (>= 1).
    panels : int, optional
        Number of equal panels.

    Returns
    -------
    nodes, weights : ndarray
        ``order * panels`` nodes and weights; ``sum(weights) == b - a``.
    """
    if order < 1 or panels < 1:
        raise ValueError("order and panels must be >= 1")
    t, w = np.polynomial.legendre.leggauss(order)
    h = (b - a) / panels
    mids = a + h * (np.arange(panels) + 0.5)
    nodes = (mids[:, None] + 0.5 * h * t[None, :]).ravel()
    weights = np.tile(0.5 * h * w, panels)
    return nodes.astype(np.float64), weights.astype(np.float64)


@dataclass(frozen=True)
class Rule:
    """Gauss-Legendre order and panel count for one coordinate."""

    order: int
    panels: int = 1

    def doubled(self) -> "Rule":
        """The rule with twice the panels (for convergence checks)."""
        return Rule(self.order, 2 * self.panels)


def _rule(r: Union[Rule, int]) -> Rule:
    return r if isinstance(r, Rule) else Rule(int(r))


# --------------------------------------------------------------------------------------------
# Test masses
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class CylinderTM:
    """A uniform cylinder along x, optionally with two flats.

    Parameters
    ----------
    radius, length, mass : float
        Radius (m), length along x (m) and total mass (kg; kept when flats are cut).
    flat_width : float or None
        Width ``w`` of each flat (m): the flats are the planes ``y = +-sqrt(R^2 - (w/2)^2)``.
    """

    radius: float
    length: float
    mass: float
    flat_width: float | None = None

    @property
    def y_flat(self) -> float:
        """|y| of the flats (the radius when there are none)."""
        if not self.flat_width:
            return self.radius
        return math.sqrt(self.radius**2 - (0.5 * self.flat_width) ** 2)

    @property
    def area(self) -> float:
        """Exact cross-section area, m^2."""
        u0 = math.asin(min(1.0, self.y_flat / self.radius))
        return self.radius**2 * (2.0 * u0 + math.sin(2.0 * u0))

    @property
    def volume(self) -> float:
        """Exact volume, m^3."""
        return self.area * self.length


@dataclass(frozen=True)
class CuboidTM:
    """A uniform cuboid: ``length`` along x, ``width`` along y, ``height`` along z (m)."""

    length: float
    width: float
    height: float
    mass: float


@dataclass(frozen=True)
class SphereTM:
    """A uniform sphere of ``radius`` (m) and ``mass`` (kg)."""

    radius: float
    mass: float


@dataclass(frozen=True)
class PointTM:
    """A point test mass at the origin."""

    mass: float


TMShape = Union[CylinderTM, CuboidTM, SphereTM, PointTM]


def tm_points(
    tm: TMShape,
    rx: Union[Rule, int] = 8,
    ry: Union[Rule, int] = 8,
    rz: Union[Rule, int] = 8,
) -> tuple[FloatArray, FloatArray]:
    """Quadrature points and point masses of a test mass.

    Parameters
    ----------
    tm : CylinderTM, CuboidTM, SphereTM or PointTM
        The test mass, centred at the origin.
    rx, ry, rz : Rule or int
        Rules along the three coordinates. Cylinder: x, ``u`` (across, ``y = R sin u``) and
        ``s`` (vertical, ``z = R cos(u) s``). Cuboid: x, y, z. Sphere: radius, polar angle
        (``cos`` in [-1, 1]) and azimuth.

    Returns
    -------
    xyz : ndarray, shape (n, 3)
        Points, m.
    mass : ndarray, shape (n,)
        Masses, kg; they sum to the body's mass to rounding.
    """
    rx, ry, rz = _rule(rx), _rule(ry), _rule(rz)
    if isinstance(tm, PointTM):
        return np.zeros((1, 3)), np.array([tm.mass], dtype=np.float64)
    if isinstance(tm, CylinderTM):
        R = tm.radius
        u0 = math.asin(min(1.0, tm.y_flat / R))
        x, wx = gauss_rule(-0.5 * tm.length, 0.5 * tm.length, rx.order, rx.panels)
        u, wu = gauss_rule(-u0, u0, ry.order, ry.panels)
        s, ws = gauss_rule(-1.0, 1.0, rz.order, rz.panels)
        rho = tm.mass / tm.volume
        X, U, S = np.meshgrid(x, u, s, indexing="ij")
        W = wx[:, None, None] * wu[None, :, None] * ws[None, None, :]
        Y = R * np.sin(U)
        Z = R * np.cos(U) * S
        jac = R * np.cos(U) * R * np.cos(U)  # dy = R cos u du ; dz = R cos u ds
        xyz = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)
        return xyz, (rho * W * jac).ravel()
    if isinstance(tm, CuboidTM):
        x, wx = gauss_rule(-0.5 * tm.length, 0.5 * tm.length, rx.order, rx.panels)
        y, wy = gauss_rule(-0.5 * tm.width, 0.5 * tm.width, ry.order, ry.panels)
        z, wz = gauss_rule(-0.5 * tm.height, 0.5 * tm.height, rz.order, rz.panels)
        rho = tm.mass / (tm.length * tm.width * tm.height)
        X, Y, Z = np.meshgrid(x, y, z, indexing="ij")
        W = wx[:, None, None] * wy[None, :, None] * wz[None, None, :]
        return np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1), (rho * W).ravel()
    if isinstance(tm, SphereTM):
        r, wr = gauss_rule(0.0, tm.radius, rx.order, rx.panels)
        c, wc = gauss_rule(-1.0, 1.0, ry.order, ry.panels)
        p, wp = gauss_rule(0.0, 2.0 * math.pi, rz.order, rz.panels)
        rho = tm.mass / (4.0 / 3.0 * math.pi * tm.radius**3)
        Rr, Cc, Pp = np.meshgrid(r, c, p, indexing="ij")
        W = (wr * r**2)[:, None, None] * wc[None, :, None] * wp[None, None, :]
        Ss = np.sqrt(1.0 - Cc**2)
        xyz = np.stack([(Rr * Ss * np.cos(Pp)).ravel(), (Rr * Ss * np.sin(Pp)).ravel(),
                        (Rr * Cc).ravel()], axis=1)
        return xyz, (rho * W).ravel()
    raise TypeError(f"unknown test mass {tm!r}")


# --------------------------------------------------------------------------------------------
# Rotor parts
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class CylinderPart:
    """A solid cylinder with its axis along z.

    Parameters
    ----------
    r, theta, z : float
        Radius (m) and angle (rad) of its axis in the rotor frame, height of its middle (m)
        relative to the rotor centre.
    a, h, mass : float
        Its radius (m), height (m) and mass (kg).
    """

    r: float
    theta: float
    z: float
    a: float
    h: float
    mass: float


@dataclass(frozen=True)
class PointPart:
    """A point mass at (radius ``r``, angle ``theta``, height ``z``) in the rotor frame."""

    r: float
    theta: float
    z: float
    mass: float


@dataclass(frozen=True)
class SectorPart:
    """An annular sector: radii ``r1``-``r2``, opening ``alpha`` (rad) centred on ``theta``,
    thickness ``t`` along z centred on height ``z``, density ``rho`` (kg/m^3)."""

    r1: float
    r2: float
    alpha: float
    theta: float
    t: float
    z: float
    rho: float

    @property
    def mass(self) -> float:
        """Exact mass, kg."""
        return self.rho * self.t * 0.5 * self.alpha * (self.r2**2 - self.r1**2)


Part = Union[CylinderPart, PointPart, SectorPart]


def part_points(
    part: Part,
    rr: Union[Rule, int] = 4,
    ra: Union[Rule, int] = 8,
    rz: Union[Rule, int] = 4,
) -> tuple[FloatArray, FloatArray]:
    """Quadrature points (rotor frame, relative to the rotor centre, at ``phi = 0``) and masses.

    Parameters
    ----------
    part : CylinderPart, PointPart or SectorPart
        The part.
    rr, ra, rz : Rule or int
        Rules in the part's radius, angle and height. A cylinder uses its own polar
        coordinates about its axis; a sector uses the rotor's (r, angle, z).

    Returns
    -------
    xyz : ndarray, shape (n, 3)
    mass : ndarray, shape (n,)
    """
    rr, ra, rz = _rule(rr), _rule(ra), _rule(rz)
    if isinstance(part, PointPart):
        xyz = np.array([[part.r * math.cos(part.theta), part.r * math.sin(part.theta), part.z]])
        return xyz, np.array([part.mass], dtype=np.float64)
    if isinstance(part, CylinderPart):
        q, wq = gauss_rule(0.0, part.a, rr.order, rr.panels)
        p, wp = gauss_rule(0.0, 2.0 * math.pi, ra.order, ra.panels)
        z, wz = gauss_rule(-0.5 * part.h, 0.5 * part.h, rz.order, rz.panels)
        Q, P, Z = np.meshgrid(q, p, z, indexing="ij")
        W = (wq * q)[:, None, None] * wp[None, :, None] * wz[None, None, :]
        rho = part.mass / (math.pi * part.a**2 * part.h)
        cx, cy = part.r * math.cos(part.theta), part.r * math.sin(part.theta)
        xyz = np.stack([(cx + Q * np.cos(P)).ravel(), (cy + Q * np.sin(P)).ravel(),
                        (part.z + Z).ravel()], axis=1)
        return xyz, (rho * W).ravel()
    if isinstance(part, SectorPart):
        q, wq = gauss_rule(part.r1, part.r2, rr.order, rr.panels)
        p, wp = gauss_rule(part.theta - 0.5 * part.alpha, part.theta + 0.5 * part.alpha,
                           ra.order, ra.panels)
        z, wz = gauss_rule(part.z - 0.5 * part.t, part.z + 0.5 * part.t, rz.order, rz.panels)
        Q, P, Z = np.meshgrid(q, p, z, indexing="ij")
        W = (wq * q)[:, None, None] * wp[None, :, None] * wz[None, None, :]
        xyz = np.stack([(Q * np.cos(P)).ravel(), (Q * np.sin(P)).ravel(), Z.ravel()], axis=1)
        return xyz, (part.rho * W).ravel()
    raise TypeError(f"unknown part {part!r}")


def rotor_points(
    parts: Sequence[Part],
    rr: Union[Rule, int] = 4,
    ra: Union[Rule, int] = 8,
    rz: Union[Rule, int] = 4,
) -> tuple[FloatArray, FloatArray]:
    """All parts' points and masses, concatenated (see :func:`part_points`)."""
    pts = [part_points(p, rr, ra, rz) for p in parts]
    return np.concatenate([a for a, _ in pts]), np.concatenate([m for _, m in pts])


# --------------------------------------------------------------------------------------------
# Force and torque
# --------------------------------------------------------------------------------------------


def force_torque_samples(
    tm_xyz: FloatArray,
    tm_mass: FloatArray,
    src_xyz: FloatArray,
    src_mass: FloatArray,
    centre: Sequence[float],
    angles: FloatArray,
    max_pairs: int = 4_000_000,
) -> tuple[FloatArray, FloatArray]:
    """Force and torque on the test mass at each rotor angle, by direct pair sums.

    Parameters
    ----------
    tm_xyz, tm_mass : ndarray
        Test-mass points ``(nt, 3)`` and masses ``(nt,)``.
    src_xyz, src_mass : ndarray
        Rotor points ``(ns, 3)`` relative to the rotor centre at ``phi = 0``, and masses.
    centre : sequence of 3 floats
        Rotor centre ``C``, m.
    angles : ndarray, shape (na,)
        Rotor angles, rad.
    max_pairs : int, optional
        Bound on the (angle, test point, source point) triples held at once (memory
        ~ ``6 * 8 * max_pairs`` bytes).

    Returns
    -------
    force, torque : ndarray, shape (na, 3)
        N and N m (torque about the origin).
    """
    C = np.asarray(centre, dtype=np.float64)
    angles = np.asarray(angles, dtype=np.float64)
    na, ns, nt = angles.size, src_xyz.shape[0], tm_xyz.shape[0]
    c, s = np.cos(angles), np.sin(angles)
    # (na, ns) rotated source coordinates
    sx = C[0] + c[:, None] * src_xyz[None, :, 0] - s[:, None] * src_xyz[None, :, 1]
    sy = C[1] + s[:, None] * src_xyz[None, :, 0] + c[:, None] * src_xyz[None, :, 1]
    sz = C[2] + np.broadcast_to(src_xyz[None, :, 2], (na, ns))
    force = np.zeros((na, 3))
    torque = np.zeros((na, 3))
    ms = src_mass.astype(np.float64)
    # chunk sizes: angles a, test points t, sources k with a * t * k <= max_pairs
    k_chunk = max(1, min(ns, max_pairs))
    t_chunk = max(1, min(nt, max_pairs // k_chunk))
    a_chunk = max(1, min(na, max_pairs // (k_chunk * t_chunk)))
    for a0 in range(0, na, a_chunk):
        a1 = min(na, a0 + a_chunk)
        for t0 in range(0, nt, t_chunk):
            t1 = min(nt, t0 + t_chunk)
            tx, ty, tz = (tm_xyz[t0:t1, i][None, :, None] for i in range(3))
            gx = np.zeros((a1 - a0, t1 - t0))
            gy = np.zeros_like(gx)
            gz = np.zeros_like(gx)
            for k0 in range(0, ns, k_chunk):
                k1 = min(ns, k0 + k_chunk)
                dx = sx[a0:a1, None, k0:k1] - tx
                dy = sy[a0:a1, None, k0:k1] - ty
                dz = sz[a0:a1, None, k0:k1] - tz
                w = dx * dx + dy * dy + dz * dz
                w = ms[None, None, k0:k1] / (w * np.sqrt(w))
                gx += np.einsum("atk,atk->at", dx, w)
                gy += np.einsum("atk,atk->at", dy, w)
                gz += np.einsum("atk,atk->at", dz, w)
            mt = tm_mass[t0:t1]
            fx, fy, fz = gx * mt, gy * mt, gz * mt  # (a, t) force on each test point / G
            force[a0:a1, 0] += fx.sum(axis=1)
            force[a0:a1, 1] += fy.sum(axis=1)
            force[a0:a1, 2] += fz.sum(axis=1)
            px, py, pz = tm_xyz[t0:t1, 0], tm_xyz[t0:t1, 1], tm_xyz[t0:t1, 2]
            torque[a0:a1, 0] += (py * fz - pz * fy).sum(axis=1)
            torque[a0:a1, 1] += (pz * fx - px * fz).sum(axis=1)
            torque[a0:a1, 2] += (px * fy - py * fx).sum(axis=1)
    return G * force, G * torque


def harmonics_of(samples: FloatArray, angles: FloatArray, harmonics: Sequence[int]) -> ComplexArray:
    """``c_n = (1/N) sum_j samples_j exp(-i n phi_j)`` for each ``n``: shape ``(len(harmonics), 3)``."""
    n = np.asarray(harmonics, dtype=np.float64)
    e = np.exp(-1j * n[:, None] * np.asarray(angles)[None, :])
    out: ComplexArray = (e @ samples.astype(np.complex128)) / len(angles)
    return out


def force_torque_coefficients(
    test_mass: TMShape,
    parts: Sequence[Part],
    centre: Sequence[float],
    angles: int = 24,
    harmonics: Sequence[int] = (2, 3),
    tm_rules: tuple[Union[Rule, int], Union[Rule, int], Union[Rule, int]] = (8, 8, 8),
    part_rules: tuple[Union[Rule, int], Union[Rule, int], Union[Rule, int]] = (4, 8, 4),
    max_pairs: int = 4_000_000,
) -> tuple[ComplexArray, ComplexArray]:
    """Complex Fourier coefficients of the force and torque a rotor exerts on a test mass.

    Parameters
    ----------
    test_mass : CylinderTM, CuboidTM, SphereTM or PointTM
        Centred at the origin, axis along x.
    parts : sequence of CylinderPart, PointPart, SectorPart
        The rotor's parts in its own frame.
    centre : sequence of 3 floats
        Rotor centre ``C`` (its vertical axis passes through it), m.
    angles : int
        Number ``N`` of equally spaced rotor angles ``2 pi j / N``.
    harmonics : sequence of int
        The ``n`` to return.
    tm_rules, part_rules : tuples of Rule or int
        Quadrature rules (see :func:`tm_points` and :func:`part_points`).
    max_pairs : int
        Memory bound of the pair sums (see :func:`force_torque_samples`).

    Returns
    -------
    force, torque : ndarray of complex, shape (len(harmonics), 3)
        ``c_n`` of force (N) and torque about the test-mass centre (N m); amplitudes are
        ``2 |c_n|``.
    """
    tx, tm = tm_points(test_mass, *tm_rules)
    sx, sm = rotor_points(parts, *part_rules)
    phi = 2.0 * math.pi * np.arange(angles) / angles
    f, t = force_torque_samples(tx, tm, sx, sm, centre, phi, max_pairs)
    return harmonics_of(f, phi, harmonics), harmonics_of(t, phi, harmonics)


def amplitudes(coefficients: ComplexArray) -> FloatArray:
    """``|F_n| = 2 |c_n|`` per harmonic and component."""
    return 2.0 * np.abs(coefficients)


# --------------------------------------------------------------------------------------------
# Leading-order point-mass formula
# --------------------------------------------------------------------------------------------


def quadrupole_fx_2f(M: float, m: float, r: float, rho: float, z: float, Phi: float) -> float:
    """Leading-order ``|F_x(2f)|`` of a quadrupole rotor on a point test mass.

    ``F_x(2f) = 9 G M m r^2 / (2 rho^4) zeta^(-5/2)
    |(5/(6 zeta) - 2/3) e^(-i Phi) + 5/(6 zeta) e^(-3 i Phi)|``, ``zeta = 1 + (z/rho)^2``.

    With this module's conventions (rotor angle ``phi`` counter-clockwise about +z, the masses
    at ``phi`` and ``phi + pi``, ``c_n = mean_j F(phi_j) exp(-i n phi_j)``), the complex
    expression inside ``|...|`` times the prefactor is ``2 c_2`` itself, phase included (to
    ``O((r/rho)^2)``), when ``Phi`` is the azimuth of the rotor centre counter-clockwise from
    +x; see :func:`quadrupole_fx_2f_complex`.

    Parameters
    ----------
    M : float
        Test mass, kg.
    m : float
        Mass of EACH of the two point masses (at radius ``r``, 180 deg apart; total ``2 m``),
        as checked numerically by :func:`check_quadrupole_formula`.
    r : float
        Radius of the masses, m.
    rho, z : float
        Horizontal distance of the rotor axis from the test mass and height of the rotor
        plane above it, m.
    Phi : float
        Azimuth of the rotor centre from +x, rad (the result is even in ``Phi``).
    """
    zeta = 1.0 + (z / rho) ** 2
    a = 5.0 / (6.0 * zeta)
    val = (a - 2.0 / 3.0) * np.exp(-1j * Phi) + a * np.exp(-3j * Phi)
    return float(9.0 * G * M * m * r**2 / (2.0 * rho**4) * zeta ** (-2.5) * abs(val))


def quadrupole_fx_2f_complex(M: float, m: float, r: float, rho: float, z: float,
                             Phi: float) -> complex:
    """The complex leading-order ``2 c_2`` of ``F_x`` (see :func:`quadrupole_fx_2f`)."""
    zeta = 1.0 + (z / rho) ** 2
    a = 5.0 / (6.0 * zeta)
    val = (a - 2.0 / 3.0) * np.exp(-1j * Phi) + a * np.exp(-3j * Phi)
    return complex(9.0 * G * M * m * r**2 / (2.0 * rho**4) * zeta ** (-2.5) * val)


def check_quadrupole_formula(
    rho: float, z: float, Phi: float, r: float = 0.1, M: float = 1.0, m: float = 1.0,
    angles: int = 16,
) -> tuple[complex, complex]:
    """Brute-force ``2 c_2`` of ``F_x`` for two point masses ``m`` at ``+-r`` on a point mass
    ``M`` at the origin, with the rotor centre at ``(rho cos Phi, rho sin Phi, z)``.

    Returns
    -------
    brute, formula : complex
        The direct sum's ``2 c_2`` and :func:`quadrupole_fx_2f_complex`; they agree to
        ``O((r/rho)^2)`` in modulus and phase.
    """
    parts = [PointPart(r, 0.0, 0.0, m), PointPart(r, math.pi, 0.0, m)]
    C = (rho * math.cos(Phi), rho * math.sin(Phi), z)
    f, _ = force_torque_coefficients(PointTM(M), parts, C, angles=angles, harmonics=(2,))
    return complex(2.0 * f[0, 0]), quadrupole_fx_2f_complex(M, m, r, rho, z, Phi)


# --------------------------------------------------------------------------------------------
# The published geometries
# --------------------------------------------------------------------------------------------


def ligo_ncal_parts(offset: float = 0.0) -> list[Part]:
    """The LIGO NCal rotor (Ross et al. 2021): five tungsten cylinders of 1.0558 kg, 50.8 mm
    tall, 18.415 mm radius; two at 60.33 mm 180 deg apart (the quadrupole), three at
    104.78 mm 120 deg apart (the hexapole). ``offset`` turns the hexapole relative to the
    quadrupole, rad."""
    m, h, a = 1.0558, 0.0508, 0.018415
    quad = [CylinderPart(0.06033, k * math.pi, 0.0, a, h, m) for k in range(2)]
    hexa = [CylinderPart(0.10478, offset + 2.0 * math.pi * k / 3.0, 0.0, a, h, m)
            for k in range(3)]
    return [*quad, *hexa]


def ligo_ncal_test_mass(flats: bool = True) -> CylinderTM:
    """The aLIGO test mass: radius 170.11 mm, length 199.8 mm, 39.680 kg, flats 95.6 mm."""
    return CylinderTM(0.17011, 0.1998, 39.680, 0.0956 if flats else None)


def ligo_ncal_centre(rho: float = 1.1802, Phi_deg: float = 52.24, z: float = 0.010) -> tuple[float, float, float]:
    """Rotor centre ``(rho cos Phi, rho sin Phi, z)`` of the LIGO NCal, m."""
    p = math.radians(Phi_deg)
    return (rho * math.cos(p), rho * math.sin(p), z)


def virgo_ncal_parts(separation: float = math.pi) -> list[Part]:
    """The Virgo O2 NCal rotor (Estevez et al. 2018): two 45 deg sectors of Al 7075
    (2800 kg/m^3), radii 55-190 mm, 52 mm thick, ``separation`` apart (rad)."""
    s = [SectorPart(0.055, 0.190, math.pi / 4.0, th, 0.052, 0.0, 2800.0)
         for th in (0.0, separation)]
    return list(s)


def virgo_mirror(flat_width: float | None = None) -> CylinderTM:
    """The Advanced Virgo mirror modelled as a cylinder: radius 0.175 m, length 0.2 m,
    2202 kg/m^3 (mass from the full cylinder's volume)."""
    mass = 2202.0 * math.pi * 0.175**2 * 0.2
    return CylinderTM(0.175, 0.2, mass, flat_width)


# --------------------------------------------------------------------------------------------
# The report: python python_tests/_test_mass_reference.py
# --------------------------------------------------------------------------------------------


def _converged(tm: TMShape, parts: Sequence[Part], centre: Sequence[float],
               harmonics: Sequence[int] = (2, 3)) -> tuple[FloatArray, FloatArray, float]:
    """Amplitudes at the fine rules, and the largest relative change of any nonzero amplitude
    from the rules half as fine (every rule and the angle count doubled)."""
    coarse = force_torque_coefficients(tm, parts, centre, 16, harmonics, (8, 8, 8), (4, 8, 4))
    fine = force_torque_coefficients(tm, parts, centre, 32, harmonics, (16, 16, 16), (8, 16, 8))
    a_c = np.concatenate([amplitudes(c) for c in coarse], axis=1)
    a_f = np.concatenate([amplitudes(c) for c in fine], axis=1)
    big = a_f > 1e-9 * a_f.max()
    change = float(np.max(np.abs(a_c[big] / a_f[big] - 1.0)))
    return amplitudes(fine[0]), amplitudes(fine[1]), change


def _report() -> None:  # pragma: no cover - prints the numbers of the report
    C = ligo_ncal_centre()
    rows: list[tuple[str, TMShape, list[Part]]] = [
        ("LIGO, flats", ligo_ncal_test_mass(True), ligo_ncal_parts()),
        ("LIGO, no flats", ligo_ncal_test_mass(False), ligo_ncal_parts()),
        ("LIGO, point test mass", PointTM(39.680), ligo_ncal_parts()),
        ("LIGO, point TM + point parts", PointTM(39.680),
         [PointPart(p.r, p.theta, p.z, p.mass) for p in ligo_ncal_parts()
          if isinstance(p, CylinderPart)]),
    ]
    for name, tm, parts in rows:
        F, T, ch = _converged(tm, parts, C)
        print(f"{name} (max rel change on doubling: {ch:.1e})")
        for k, n in enumerate((2, 3)):
            print(f"  {n}f |F| = ({F[k, 0]*1e12:.5f}, {F[k, 1]*1e12:.5f}, {F[k, 2]*1e12:.5f}) pN"
                  f"  |tau| = ({T[k, 0]*1e15:.4f}, {T[k, 1]*1e15:.4f}, {T[k, 2]*1e15:.4f}) fN m")
    d, Phi, z = 1.32, 0.241, -0.643
    tm = virgo_mirror()
    for name, Cv in [
        ("Virgo: d horizontal, Phi from x (beam), z vertical",
         (d * math.cos(Phi), d * math.sin(Phi), z)),
        ("Virgo: d horizontal, Phi from y", (d * math.sin(Phi), d * math.cos(Phi), z)),
        ("Virgo: d the 3D distance, Phi from x",
         (math.sqrt(d * d - z * z) * math.cos(Phi), math.sqrt(d * d - z * z) * math.sin(Phi), z)),
        ("Virgo: z ignored", (d * math.cos(Phi), d * math.sin(Phi), 0.0)),
    ]:
        F, _, ch = _converged(tm, virgo_ncal_parts(), Cv, harmonics=(2,))
        coef = F[0, 0] / (tm.mass * 4.0 * math.pi**2)
        print(f"{name}: |F_x(2f)| = {F[0, 0]*1e12:.4f} pN, x = {coef:.4e} m (1 Hz/f)^2"
              f" = {coef/3.3e-14:.4f} x 3.3e-14 (rel change {ch:.1e})")


if __name__ == "__main__":  # pragma: no cover
    _report()
