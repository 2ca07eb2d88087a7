"""A plain-numpy peer for the LIGO Newtonian calibrator: forces at 2 f_rot and 3 f_rot.

Computed the way point-mass codes (NEWT, FROMAGE) do it, and written independently of them:
both bodies are cut into cells, each cell is a point mass at its centre (midpoint rule), and
for each of N rotor angles the force is the sum over all (rotor point, test-mass point) pairs,
vectorised with numpy in memory-bounded chunks. The flats of the test mass are removed by
adding the two circular segments they cut off as negative point masses (with the total mass
kept at 39.680 kg, the density is mass / volume with the flats cut). The amplitudes are
``2 |c_n|`` with ``c_n = (1/N) sum_j F_x(phi_j) exp(-i n phi_j)``.

Geometry (Ross et al., Phys. Rev. D 104, 082006 (2021)): five tungsten cylinders of 1.0558 kg,
50.8 mm tall and 18.415 mm in radius, two at 60.33 mm (180 deg apart) and three at 104.78 mm
(120 deg apart); the test mass a cylinder of radius 170.11 mm, length 199.8 mm along x,
39.680 kg, flats 95.6 mm wide; the rotor axis vertical, at rho = 1180.2 mm and 52.24 deg from
x, 10 mm above the test mass's mid-plane.

    python benches/numpy_ncal_peer.py --part 4 16 4 --tm 10 8 32 --seg 4 --angles 24

It imports numpy only (never gravpy), so that as a process it times what a numpy user would
run; :func:`run` returns the numbers for a comparison script.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from typing import Any

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
G = 6.67430e-11

# The LIGO NCal (SI units)
ROTOR_MASS, ROTOR_H, ROTOR_A = 1.0558, 0.0508, 0.018415
QUAD_R, HEX_R = 0.06033, 0.10478
TM_R, TM_L, TM_M, TM_FLAT = 0.17011, 0.1998, 39.680, 0.0956
RHO, PHI_DEG, ZOFF = 1.1802, 52.24, 0.010


def _mid(a: float, b: float, n: int) -> tuple[FloatArray, float]:
    """Midpoints of ``n`` equal cells on ``[a, b]`` and the cell width."""
    h = (b - a) / n
    return a + h * (np.arange(n) + 0.5), h


def rotor_cells(nr: int, nphi: int, nz: int) -> tuple[FloatArray, FloatArray]:
    """Point masses of the five rotor cylinders, rotor frame at angle 0, ``(n, 3)`` and ``(n,)``.

    Each cylinder is cut into ``nr x nphi x nz`` polar cells about its own axis; a cell's mass
    is density x its exact volume, its point the midpoint in (r, phi, z).
    """
    rho = ROTOR_MASS / (math.pi * ROTOR_A**2 * ROTOR_H)
    edges = np.linspace(0.0, ROTOR_A, nr + 1)
    rm = 0.5 * (edges[1:] + edges[:-1])
    area = 0.5 * (edges[1:] ** 2 - edges[:-1] ** 2) * (2.0 * math.pi / nphi)
    ph, _ = _mid(0.0, 2.0 * math.pi, nphi)
    z, hz = _mid(-0.5 * ROTOR_H, 0.5 * ROTOR_H, nz)
    R, P, Z = np.meshgrid(rm, ph, z, indexing="ij")
    m = np.broadcast_to((rho * area * hz)[:, None, None], R.shape).ravel()
    local = np.stack([(R * np.cos(P)).ravel(), (R * np.sin(P)).ravel(), Z.ravel()], axis=1)
    centres = [(QUAD_R, k * math.pi) for k in range(2)] + [(HEX_R, 2 * math.pi * k / 3) for k in range(3)]
    pts, ms = [], []
    for r, th in centres:
        pts.append(local + np.array([r * math.cos(th), r * math.sin(th), 0.0]))
        ms.append(m)
    return np.concatenate(pts), np.concatenate(ms)


def tm_cells(nx: int, nr: int, nphi: int, nseg: int, flats: bool = True) -> tuple[FloatArray, FloatArray]:
    """Point masses of the test mass: polar cells ``nx x nr x nphi`` of the full cylinder and,
    with ``flats``, the two cut-off segments as ``nx x nseg x nseg`` negative cells each (in
    (y, z) per x-slice, the segment's chord direction cut by a sine map)."""
    R, L = TM_R, TM_L
    yf = math.sqrt(R**2 - (0.5 * TM_FLAT) ** 2) if flats else R
    u0 = math.asin(yf / R)
    area = R**2 * (2.0 * u0 + math.sin(2.0 * u0))
    rho = TM_M / (area * L)
    x, hx = _mid(-0.5 * L, 0.5 * L, nx)
    edges = np.linspace(0.0, R, nr + 1)
    rm = 0.5 * (edges[1:] + edges[:-1])
    ring = 0.5 * (edges[1:] ** 2 - edges[:-1] ** 2) * (2.0 * math.pi / nphi)
    ph, _ = _mid(0.0, 2.0 * math.pi, nphi)
    X, Rr, P = np.meshgrid(x, rm, ph, indexing="ij")
    pts = [np.stack([X.ravel(), (Rr * np.cos(P)).ravel(), (Rr * np.sin(P)).ravel()], axis=1)]
    ms = [np.broadcast_to((rho * hx * ring)[None, :, None], X.shape).ravel()]
    if flats:
        # segment y in [yf, R]: y = R sin(u), u in [u0, pi/2]; z = R cos(u) s, s in [-1, 1]
        u, hu = _mid(u0, 0.5 * math.pi, nseg)
        s, hs = _mid(-1.0, 1.0, nseg)
        Xs, U, S = np.meshgrid(x, u, s, indexing="ij")
        w = -rho * hx * hu * hs * (R * np.cos(U)) ** 2
        for sign in (1.0, -1.0):
            pts.append(np.stack([Xs.ravel(), sign * R * np.sin(U).ravel(),
                                 (R * np.cos(U) * S).ravel()], axis=1))
            ms.append(w.ravel())
    return np.concatenate(pts), np.concatenate(ms)


def force_x(tm: tuple[FloatArray, FloatArray], rotor: tuple[FloatArray, FloatArray], angles: int,
            max_pairs: int = 4_000_000) -> FloatArray:
    """``F_x`` on the test mass at the ``angles`` equally spaced rotor angles, N."""
    tx, tmass = tm
    sx, smass = rotor
    C = np.array([RHO * math.cos(math.radians(PHI_DEG)), RHO * math.sin(math.radians(PHI_DEG)), ZOFF])
    phi = 2.0 * math.pi * np.arange(angles) / angles
    out = np.zeros(angles)
    ns, nt = len(smass), len(tmass)
    t_chunk = max(1, max_pairs // ns)
    for j, p in enumerate(phi):
        c, s = math.cos(p), math.sin(p)
        px = C[0] + c * sx[:, 0] - s * sx[:, 1]
        py = C[1] + s * sx[:, 0] + c * sx[:, 1]
        pz = C[2] + sx[:, 2]
        acc = 0.0
        for t0 in range(0, nt, t_chunk):
            t1 = min(nt, t0 + t_chunk)
            dx = px[None, :] - tx[t0:t1, 0:1]
            dy = py[None, :] - tx[t0:t1, 1:2]
            dz = pz[None, :] - tx[t0:t1, 2:3]
            r2 = dx * dx + dy * dy + dz * dz
            acc += float(tmass[t0:t1] @ ((dx / (r2 * np.sqrt(r2))) @ smass))
        out[j] = G * acc
    return out


def run(part: tuple[int, int, int] = (4, 16, 4), tm: tuple[int, int, int] = (10, 8, 32),
        seg: int = 4, angles: int = 24, flats: bool = True, max_pairs: int = 4_000_000) -> dict[str, Any]:
    """Build both bodies, sum all pairs for each angle, return |F_x| at 2f and 3f.

    Parameters
    ----------
    part : (nr, nphi, nz)
        Cells per rotor cylinder.
    tm : (nx, nr, nphi)
        Polar cells of the test mass.
    seg : int
        Cells per side of each flat's segment (``nx x seg x seg``).
    angles : int
        Rotor angles over one turn.
    flats : bool
        Cut the flats.
    max_pairs : int
        Pairs held at once.

    Returns
    -------
    dict
        ``fx_2f``, ``fx_3f`` (N), ``seconds``, ``pairs`` (pair evaluations), point counts.
    """
    t0 = time.perf_counter()
    rot = rotor_cells(*part)
    tmc = tm_cells(*tm, seg, flats)
    fx = force_x(tmc, rot, angles, max_pairs)
    phi = 2.0 * math.pi * np.arange(angles) / angles
    c = {n: complex(np.mean(fx * np.exp(-1j * n * phi))) for n in (2, 3)}
    dt = time.perf_counter() - t0
    return {
        "fx_2f": 2.0 * abs(c[2]), "fx_3f": 2.0 * abs(c[3]), "seconds": dt,
        "rotor_points": int(len(rot[1])), "test_mass_points": int(len(tmc[1])), "angles": angles,
        "pairs": int(len(rot[1]) * len(tmc[1]) * angles),
    }


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--part", type=int, nargs=3, default=(4, 16, 4), metavar=("NR", "NPHI", "NZ"),
                    help="cells per rotor cylinder")
    ap.add_argument("--tm", type=int, nargs=3, default=(10, 8, 32), metavar=("NX", "NR", "NPHI"),
                    help="polar cells of the test mass")
    ap.add_argument("--seg", type=int, default=4, help="cells per side of each flat's segment")
    ap.add_argument("--angles", type=int, default=24, help="rotor angles per turn")
    ap.add_argument("--no-flats", action="store_true", help="a plain cylinder")
    ap.add_argument("--max-pairs", type=int, default=4_000_000, help="pairs held at once")
    ap.add_argument("--json", action="store_true", help="print the result as JSON")
    a = ap.parse_args(argv)
    r = run(tuple(a.part), tuple(a.tm), a.seg, a.angles, not a.no_flats, a.max_pairs)
    if a.json:
        print(json.dumps(r))
        return
    print(f"points: rotor {r['rotor_points']}, test mass {r['test_mass_points']}, angles {r['angles']}"
          f" ({r['pairs']:.3g} pairs)")
    print(f"wall time {r['seconds']:.3f} s")
    print(f"|F_x(2f)| = {r['fx_2f'] * 1e12:.6f} pN   |F_x(3f)| = {r['fx_3f'] * 1e12:.6f} pN")


if __name__ == "__main__":
    main()
