"""Side by side: the LIGO calibrator's 2f and 3f forces through gravpy and through a plain
numpy peer that sums point pairs as point-mass codes (NEWT, FROMAGE) do
(``benches/numpy_ncal_peer.py``), in the same process, one after the other.

    python benches/ncal_compare.py            # same work, then gravpy's accuracy
    python benches/ncal_compare.py --quick    # a smaller peer run, for a smoke test

Two comparisons:

1. **The same work.** The peer's cells are chosen so that it sums as many point pairs as
   gravpy's default resolution does (1000 test-mass nodes x 1280 rotor points x 32 angles);
   both times are wall times on every core (numpy's BLAS-free pair sums run on one).
2. **The accuracy each reaches.** The peer's midpoint cells converge at second order; gravpy's
   Gauss-Legendre rules geometrically, with an error bar. Both are printed against the
   independent reference (``python_tests/_test_mass_reference.py``): 19.15202 / 9.05787 pN.

Prints the times, the pair counts, the forces, their errors and the ratio.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benches"))

import numpy_ncal_peer  # noqa: E402

REFERENCE = (19.15202e-12, 9.05787e-12)
LIGO_D0 = 0.933045713903854


def _best(f: object, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()  # type: ignore[operator]
        times.append(time.perf_counter() - t)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="a smaller peer run")
    args = parser.parse_args()
    import gravpy
    from gravpy import Resolution

    setup = gravpy.load_setup(ROOT / "examples" / "setups" / "ligo-ncal.toml")
    res = Resolution.test_mass()
    pairs = res.detector_length.cells * res.detector_length.order * res.detector_width.order \
        * res.detector_height.order * 5 * res.body.radial.order * res.body.azimuthal * res.body.height.order * res.angles

    def run_gravpy(bar: bool) -> gravpy.TestMassResult:
        return gravpy.sweep(setup, LIGO_D0, configs="CCW", harmonics=[2, 3], resolution=res, error_bar=bar)

    r = run_gravpy(True)
    t_no_bar = _best(lambda: run_gravpy(False), 5)
    t_bar = _best(lambda: run_gravpy(True), 3)
    fx = 2 * np.abs(r.force[0, :, 0, 0])
    bar = 2 * r.force_error[0, :, 0, 0] if r.force_error is not None else np.zeros(2)
    # The peer on the same number of pairs: 32 angles, rotor cells 4 x 16 x 4 per cylinder
    # (1280 points), test-mass cells 10 x 10 x 10 (about 1000 points, with the flats' segments).
    peer_args = dict(part=(4, 16, 4), tm=(10, 6, 16), seg=2, angles=32) if not args.quick else \
        dict(part=(2, 8, 2), tm=(4, 4, 8), seg=2, angles=32)
    peer = numpy_ncal_peer.run(**peer_args)  # type: ignore[arg-type]
    peer_t = min(peer["seconds"], numpy_ncal_peer.run(**peer_args)["seconds"])  # type: ignore[arg-type]
    peer_fx = np.array([peer["fx_2f"], peer["fx_3f"]])
    print("LIGO NCal, |F_x| at 2f and 3f (pN); reference 19.15202 / 9.05787")
    print(f"gravpy, default resolution ({pairs:.3g} pairs): {t_no_bar * 1e3:8.1f} ms without the bar, "
          f"{t_bar * 1e3:8.1f} ms with it")
    for n, v, b, ref in zip((2, 3), fx, bar, REFERENCE):
        print(f"   {n}f: {v * 1e12:.7f} pN +/- {b * 1e12:.1e} (error bar), off the reference by {abs(v - ref) / ref:.1e}")
    print(f"numpy peer, midpoint cells ({peer['pairs']:.3g} pairs): {peer_t * 1e3:8.1f} ms")
    for n, v, ref in zip((2, 3), peer_fx, REFERENCE):
        print(f"   {n}f: {v * 1e12:.7f} pN, off the reference by {abs(v - ref) / ref:.1e}")
    per_pair = (peer_t / peer["pairs"]) / (t_no_bar / pairs)
    print(f"gravpy is {peer_t / t_no_bar:.0f}x faster on this run, {per_pair:.0f}x per pair, "
          f"and {np.max(np.abs(peer_fx - REFERENCE) / REFERENCE) / np.max(np.abs(fx - REFERENCE) / REFERENCE):.0e}x "
          "more accurate")


if __name__ == "__main__":
    main()
