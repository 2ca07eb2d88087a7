"""Side-by-side: the same workload through gravpy and through a plain numpy implementation.

The numpy peer (``benches/numpy_peer.py``) is an independent implementation of the physics,
so agreement to 1e-9 checks gravpy as much as it times it.

    python benches/compare.py            # paper-resolution 3D Table 2 workload, then the 1D
                                         # Table 2 end to end and the start-up of the CLI
    python benches/compare.py --quick    # fewer distances, for a smoke run

Prints wall time, interactions/s and the ratio for each workload. The end-to-end part runs
``gravpy table2 --model 1d`` and the numpy peer's 1D Table 2 job (``benches/numpy_peer.py``: the
same 31 distances, 64 angles, half-turn symmetry, bar points and 96 line nodes as the CLI's
default, plus its own power-law fits with scipy's ``curve_fit``) as fresh processes, so both
include interpreter start-up and imports, and checks that their exponents agree.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import sysconfig
import time
from pathlib import Path
from typing import Any, Callable

import numpy as np
import numpy.typing as npt

import gravpy
from numpy_peer import numpy_gamma

HERE = Path(__file__).resolve().parent


def timed(fn: Callable[[], npt.NDArray[np.complex128]], repeat: int) -> tuple[float, npt.NDArray[np.complex128]]:
    best, value = float("inf"), None
    for _ in range(repeat):
        t = time.perf_counter()
        value = fn()
        best = min(best, time.perf_counter() - t)
    assert value is not None
    return best, value


def table2_spec(setup: gravpy.Setup, res: gravpy.Resolution, d0: list[float]) -> dict[str, Any]:
    """The numpy peer's job description: the setup and resolution as the plain numbers it
    reads, the distances, configurations and harmonics of ``gravpy table2``."""
    axes = ("length", "width", "height")
    return {
        "setup": {
            "gravitational_constant": setup.gravitational_constant,
            "detector": {k: getattr(setup.detector, k) for k in (*axes, "mass")},
            "bars": [{k: getattr(b, k) for k in (*axes, "mass", "x", "z", "phase_offset_deg")}
                     for b in setup.bars],
        },
        "resolution": {
            "model": res.model,
            "angles": res.angles,
            **{f"{part}_{a}": {"cells": getattr(res, f"{part}_{a}").cells,
                               "order": getattr(res, f"{part}_{a}").order}
               for part in ("bar", "detector") for a in axes},
        },
        "half_turn": res.half_turn_symmetry and all(b.eccentricity_x == b.eccentricity_y == 0 for b in setup.bars),
        "d0": d0,
        "configs": setup.configuration_names(),
        "harmonics": [2, 4],
    }


def _run(command: list[str]) -> tuple[float, str]:
    """Wall time of one fresh process running ``command``, and its stdout."""
    t = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True, check=True)
    return time.perf_counter() - t, done.stdout


def _console_script() -> list[str]:
    """The ``gravpy`` command of the interpreter that runs this script, as pip installs it in
    that environment: the peer runs with the same interpreter. (Not the first ``gravpy`` on
    PATH: that may be another environment's, or a launcher such as a pyenv shim, a shell
    script that costs 0.05-0.1 s per start.)"""
    script = Path(sysconfig.get_path("scripts")) / "gravpy"
    return [str(script)] if script.is_file() else [sys.executable, "-m", "gravpy"]


def end_to_end(repeat: int, peer_repeat: int) -> None:
    """``gravpy table2 --model 1d`` against the numpy peer's 1D Table 2 job, both as fresh
    processes (best of ``repeat`` runs, the peer's of ``peer_repeat``), and the start-up of
    ``gravpy --help``."""
    gravpy_cmd = _console_script()
    setup, res = gravpy.paper_setup(), gravpy.Resolution.default().replace(model="1d")
    d0 = [float(x) for x in gravpy.TABLE2_DISTANCES]
    spec_path = HERE / "_table2_1d_spec.json"
    spec_path.write_text(json.dumps(table2_spec(setup, res, d0)), encoding="utf-8")
    peer_cmd = [sys.executable, str(HERE / "numpy_peer.py"), str(spec_path)]
    table2_cmd = [*gravpy_cmd, "table2", "--model", "1d", "--json"]
    # Interleaved, best of each over the same number of runs: this machine's load drifts over
    # a run, and both sides should see the same drift.
    t_np = t_gp = t_help = float("inf")
    try:
        for i in range(repeat):
            if i < peer_repeat:
                t, np_out = _run(peer_cmd)
                t_np = min(t_np, t)
            t, gp_out = _run(table2_cmd)
            t_gp = min(t_gp, t)
            t_help = min(t_help, _run([*gravpy_cmd, "--help"])[0])
    finally:
        os.unlink(spec_path)
    peer = {(r["config"], r["harmonic"]): r["exponent"] for r in json.loads(np_out)}
    ours = {(r["config"], r["harmonic"]): r["exponent"] for r in json.loads(gp_out)["rows"]}
    diff = max(abs(peer[k] - ours[k]) for k in ours)
    work = len(d0) * len(setup.bars) * res.angles * res.bar_points * res.detector_nodes
    print(f"1D Table 2, end to end: {len(d0)} distances x {len(setup.bars)} bars x {res.angles} "
          f"angles x {res.bar_points} bar points x {res.detector_nodes} line nodes = {work:.3e} "
          "interactions (half of them with the half-turn symmetry, both sides), 16 power-law fits")
    print("gravpy also sums each mirror pair of bar points about the detector's mid-plane once "
          "(docs/design.md, \"Mirror symmetry\"): 2 of the 3 points in height, the same result for "
          "a third less kernel work; the peer sums all of them")
    print(f"max difference of the exponents, gravpy vs numpy + curve_fit: {diff:.2e}")
    if diff > 1e-6:
        raise SystemExit("FAIL: the 1D Table 2 exponents of gravpy and the numpy peer disagree")
    print(f"gravpy command: {' '.join(gravpy_cmd)}")
    print(f"{'process':<44} {'wall (s)':>9} {'vs numpy':>9}")
    print(f"{'numpy peer (numpy_peer.py, + curve_fit)':<44} {t_np:9.3f} {1.0:9.1f}x")
    print(f"{'gravpy table2 --model 1d':<44} {t_gp:9.3f} {t_np / t_gp:9.1f}x   (target >= 15x)")
    print(f"{'gravpy --help':<44} {t_help:9.3f} {'':>9}   (target < 0.2 s)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true", help="4 distances instead of 37")
    parser.add_argument("--threads", type=int, default=None, help="gravpy threads (default: all cores)")
    parser.add_argument("--end-to-end-only", action="store_true", help="only the 1D Table 2 and start-up timings")
    parser.add_argument("--no-error-bar", action="store_true", help="sweeps without the default error bar (to compare with versions before it)")
    args = parser.parse_args()
    if args.end_to_end_only:
        end_to_end(repeat=5, peer_repeat=5)
        return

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

    # --no-error-bar times the sweep alone, as before the error bar existed (it is on by
    # default and costs about 10 %), for a like-for-like comparison with older versions.
    extra = {"error_bar": False} if args.no_error_bar else {}

    def run(res: gravpy.Resolution) -> npt.NDArray[np.complex128]:
        return gravpy.sweep(setup, d0, configs=configs, harmonics=harmonics, resolution=res,
                            threads=args.threads, **extra).gamma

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
    print("interactions are counted unfolded: gravpy sums each mirror pair of bar points about the "
          "detector's mid-plane once (the paper's rule: 1 of 2 points in height), so its "
          "interactions/s include that saving")
    print(f"{'implementation':<44} {'wall (s)':>9} {'interactions/s':>15} {'vs numpy':>9}")
    rows = [
        ("numpy (vectorised, 1 process)", t_np, interactions),
        ("gravpy, no half-turn symmetry", t_gp, interactions),
        ("gravpy, half-turn symmetry", t_sym, interactions / 2),
    ]
    for name, t, n in rows:
        print(f"{name:<44} {t:9.3f} {n / t:15.3e} {t_np / t:9.1f}x")
    print(f"{'gravpy table2 at the converged default':<44} {t_def:9.3f}")
    print()
    end_to_end(repeat=1 if args.quick else 5, peer_repeat=1 if args.quick else 5)


if __name__ == "__main__":
    main()
