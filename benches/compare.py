"""Side-by-side: the same workload through gravpy and through a plain numpy implementation.

The numpy peer below is written for this comparison the way a competent numpy user would write
it: the detector nodes and bar cells are built once, and for each distance and bar the field
of all angles is evaluated with broadcasting in memory-bounded blocks of angles. It is also an
independent implementation of the physics (Gauss-Legendre nodes from numpy, the mode shape,
the 3D projection F = int rho (g_y U - g_x y U') dV, the FFT convention c_n = rfft / N and
the CW/CCW superposition), so agreement to 1e-9 checks gravpy as much as it times it.

    python benches/compare.py            # paper-resolution 3D Table 2 workload
    python benches/compare.py --quick    # fewer distances, for a smoke run

Prints wall time, interactions/s and the ratio for each workload.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import dataclass
from typing import Callable

import numpy as np
import numpy.typing as npt

import gravpy

FloatArray = npt.NDArray[np.float64]
BETA = 4.730040744862704


@dataclass
class NumpyModel:
    """Nodes, projection weights and bar cells of the paper-resolution 3D model, in numpy."""

    node_xyz: FloatArray  # (nodes, 3)
    node_p: FloatArray  # (nodes, 3) projection weights, kg
    bars: list[tuple[FloatArray, FloatArray, float, float]]  # (cell xyz (k,3), masses, x, z)


def gauss_rule(cells: int, order: int, a: float, b: float) -> tuple[FloatArray, FloatArray]:
    t, w = np.polynomial.legendre.leggauss(order)
    h = (b - a) / cells
    mids = a + h * (np.arange(cells) + 0.5)
    return (mids[:, None] + 0.5 * h * t[None, :]).ravel(), np.tile(0.5 * h * w, cells)


def build_numpy_model(setup: gravpy.Setup, res: gravpy.Resolution) -> NumpyModel:
    det = setup.detector
    L = det.length
    s = (np.cosh(BETA) - np.cos(BETA)) / (np.sinh(BETA) - np.sin(BETA))
    b = BETA / L
    x, wx = gauss_rule(res.detector_length.cells, res.detector_length.order, 0.0, L)
    y, wy = gauss_rule(res.detector_width.cells, res.detector_width.order, -det.width / 2, det.width / 2)
    z, wz = gauss_rule(res.detector_height.cells, res.detector_height.order, -det.height / 2, det.height / 2)
    X, Y, Z = np.meshgrid(x, y, z, indexing="ij")
    W = np.einsum("i,j,k->ijk", wx, wy, wz) * det.mass / (L * det.width * det.height)
    U = 0.5 * (np.cosh(b * X) + np.cos(b * X) - s * (np.sinh(b * X) + np.sin(b * X)))
    dU = 0.5 * b * (np.sinh(b * X) - np.sin(b * X) - s * (np.cosh(b * X) + np.cos(b * X)))
    node_xyz = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)
    node_p = np.stack([(-W * Y * dU).ravel(), (W * U).ravel(), np.zeros(W.size)], axis=1)
    bars = []
    for bar in setup.bars:
        lx, lw = gauss_rule(res.bar_length.cells, res.bar_length.order, -bar.length / 2, bar.length / 2)
        wyb, ww = gauss_rule(res.bar_width.cells, res.bar_width.order, -bar.width / 2, bar.width / 2)
        hz, wh = gauss_rule(res.bar_height.cells, res.bar_height.order, -bar.height / 2, bar.height / 2)
        BX, BY, BZ = np.meshgrid(lx, wyb, hz, indexing="ij")
        BM = np.einsum("i,j,k->ijk", lw, ww, wh) * bar.mass / (bar.length * bar.width * bar.height)
        bars.append((np.stack([BX.ravel(), BY.ravel(), BZ.ravel()], axis=1), BM.ravel(), bar.x, bar.z))
    return NumpyModel(node_xyz, node_p, bars)


def numpy_bar_samples(model: NumpyModel, d0: float, angles: int, G: float, block: int = 8) -> FloatArray:
    """Modal force (N) of each bar at its own angles 2 pi j / N: shape (bars, angles)."""
    phi = 2 * np.pi * np.arange(angles) / angles
    nx, ny, nz = (model.node_xyz[:, i : i + 1] for i in range(3))
    px, py, pz = (model.node_p[:, i : i + 1] for i in range(3))
    out = np.empty((len(model.bars), angles))
    for k, (cells, masses, bx, bz) in enumerate(model.bars):
        for start in range(0, angles, block):
            ph = phi[start : start + block]
            c, s = np.cos(ph)[:, None], np.sin(ph)[:, None]
            # World positions of every cell at every angle of the block, flattened to (1, K).
            sx = (bx + c * cells[:, 0] - s * cells[:, 1]).reshape(1, -1)
            sy = (d0 + s * cells[:, 0] + c * cells[:, 1]).reshape(1, -1)
            sz = np.tile(bz + cells[:, 2], ph.size).reshape(1, -1)
            dx, dy, dz = sx - nx, sy - ny, sz - nz  # (nodes, K), K = block x cells
            r2 = dx * dx + dy * dy + dz * dz
            weight = np.tile(masses, ph.size) / (r2 * np.sqrt(r2))
            per_source = ((px * dx + py * dy + pz * dz) * weight).sum(axis=0)
            out[k, start : start + block] = G * per_source.reshape(ph.size, -1).sum(axis=1)
    return out


def numpy_gamma(setup: gravpy.Setup, res: gravpy.Resolution, d0: FloatArray, configs: list[str],
                harmonics: list[int]) -> npt.NDArray[np.complex128]:
    """Gamma (configuration, harmonic, distance) from the numpy peer."""
    model = build_numpy_model(setup, res)
    G = setup.gravitational_constant
    m_star = setup.detector.mass / 4
    out = np.empty((len(configs), len(harmonics), d0.size), dtype=complex)
    for i, d in enumerate(d0):
        A = np.fft.rfft(numpy_bar_samples(model, float(d), res.angles, G), axis=1) / res.angles
        for ci, name in enumerate(configs):
            for hi, n in enumerate(harmonics):
                c = 0j
                for k, direction in enumerate(name.split("-")):
                    phase = n * (np.pi / 2 + np.radians(setup.bars[k].phase_offset_deg))
                    if direction == "CCW":
                        c += A[k, n] * np.exp(1j * phase)
                    elif direction == "CW":
                        c += np.conj(A[k, n]) * np.exp(-1j * phase)
                out[ci, hi, i] = 2 * c / (G * m_star)
    return out


def timed(fn: Callable[[], npt.NDArray[np.complex128]], repeat: int) -> tuple[float, npt.NDArray[np.complex128]]:
    best, value = float("inf"), None
    for _ in range(repeat):
        t = time.perf_counter()
        value = fn()
        best = min(best, time.perf_counter() - t)
    assert value is not None
    return best, value


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true", help="4 distances instead of 37")
    parser.add_argument("--threads", type=int, default=None, help="gravpy threads (default: all cores)")
    args = parser.parse_args()

    setup = gravpy.paper_setup()
    d0 = np.linspace(0.29, 0.60, 4 if args.quick else 37)
    configs = setup.configuration_names()
    harmonics = [2, 4]
    plain = gravpy.Resolution.paper().replace(half_turn_symmetry=False)
    interactions = d0.size * len(setup.bars) * plain.angles * plain.bar_points * plain.detector_nodes
    print(f"workload: {d0.size} distances x {len(setup.bars)} bars x {plain.angles} angles x "
          f"{plain.bar_points} point masses x {plain.detector_nodes} detector nodes "
          f"= {interactions:.3e} interactions (3D, paper resolution)")

    t_np, g_np = timed(lambda: numpy_gamma(setup, plain, d0, configs, harmonics), 1)

    def run(res: gravpy.Resolution) -> npt.NDArray[np.complex128]:
        return gravpy.sweep(setup, d0, configs=configs, harmonics=harmonics, resolution=res,
                            threads=args.threads).gamma

    gravpy.sweep(setup, d0[:1], resolution=plain)  # warm-up: thread pool, page faults
    t_gp, g_gp = timed(lambda: run(plain), 3)
    t_sym, g_sym = timed(lambda: run(plain.replace(half_turn_symmetry=True)), 3)
    t_def, _ = timed(lambda: gravpy.table2() and np.zeros(1, complex), 3)

    diff = float(np.max(np.abs(g_gp - g_np) / np.abs(g_np)))
    diff_sym = float(np.max(np.abs(g_sym - g_np) / np.abs(g_np)))
    print(f"max relative difference of Gamma, gravpy vs numpy: {diff:.2e} "
          f"(half-turn symmetry: {diff_sym:.2e})")
    if max(diff, diff_sym) > 1e-9:
        raise SystemExit("FAIL: gravpy and the numpy peer disagree by more than 1e-9")
    print(f"{'implementation':<44} {'wall (s)':>9} {'interactions/s':>15} {'vs numpy':>9}")
    rows = [
        ("numpy (vectorised, 1 process)", t_np, interactions),
        ("gravpy, same work (no half-turn symmetry)", t_gp, interactions),
        ("gravpy, half-turn symmetry", t_sym, interactions / 2),
    ]
    for name, t, n in rows:
        print(f"{name:<44} {t:9.3f} {n / t:15.3e} {t_np / t:9.1f}x")
    print(f"{'gravpy table2 at the converged default':<44} {t_def:9.3f}")


if __name__ == "__main__":
    main()
