"""Side by side: the LIGO calibrator's 2f and 3f forces through gravpy and through a plain
numpy peer that sums point pairs as point-mass codes (NEWT, FROMAGE) do
(``benches/numpy_ncal_peer.py``), in the same process, one after the other.

    python benches/ncal_compare.py            # same work, then gravpy's accuracy
    python benches/ncal_compare.py --quick    # a smaller peer run, for a smoke test

Two comparisons:

1. **The same work.** The peer's cells are chosen so that its rule has as many point pairs as
   gravpy's default resolution (1000 test-mass nodes x 1280 rotor points x 32 angles). gravpy
   sums 2/5 of them: one cylinder of each group of congruent ones (two radii), whose
   coefficients it turns for the copies (docs/design.md, "Congruent parts"); the peer sums
   every pair, as NEWT and FROMAGE do. Both times are wall times on every core (numpy's
   BLAS-free pair sums run on one). The ratio per pair summed is printed beside.
2. **The accuracy each reaches.** The peer's midpoint cells converge at second order; gravpy's
   Gauss-Legendre rules geometrically, with an error bar. Both are printed against the
   independent reference (``python_tests/_test_mass_reference.py``): 19.15202 / 9.05787 pN
   (six digits: differences below 5e-7 are its rounding). Then gravpy at the coarsest of a
   few resolutions whose error bar is below the peer's actual error: the same accuracy.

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
    # The same accuracy: the coarsest of a few gravpy resolutions whose error bar is below the
    # peer's actual error, timed with its bar (the bar is what shows the accuracy).
    target = float(np.max(np.abs(peer_fx - REFERENCE) / REFERENCE))
    from gravpy import AxisRule, BodyRule

    coarse = None
    import warnings

    warnings.simplefilter("ignore", gravpy.NumericalAccuracyWarning)  # the coarse tries warn
    # The aliasing part of the bar reads the last harmonics below Nyquist, where the 4f and 6f
    # lines stand at fewer than 32 angles: every try keeps 32.
    for order, body, angles in ((4, (1, 2, 8, 2), 32), (6, (1, 3, 12, 3), 32), (8, (1, 4, 16, 4), 32)):
        candidate = res.replace(detector_length=AxisRule(1, order), detector_width=AxisRule(1, order),
                                detector_height=AxisRule(1, order), angles=angles,
                                body=BodyRule(AxisRule(1, body[1]), body[2], AxisRule(1, body[3])))
        c = gravpy.sweep(setup, LIGO_D0, configs="CCW", harmonics=[2, 3], resolution=candidate)
        assert c.force_error is not None
        if np.all(c.force_error[0, :, 0, 0] < target * np.abs(c.force[0, :, 0, 0])):
            coarse = candidate
            break
    # The pairs gravpy sums: one cylinder of each group of copies at one radius and height.
    parts = setup.bodies[0].parts
    groups = len({(round(float(np.hypot(p.x, p.y)), 12), p.z) for p in parts})
    summed = pairs * groups / len(parts)
    per_pair = (peer_t / peer["pairs"]) / (t_no_bar / summed)
    print(f"the same work (the same rules): gravpy is {peer_t / t_no_bar:.0f}x faster on this run, "
          f"summing {summed:.3g} of the {pairs:.3g} pairs ({peer_t / peer['pairs'] * pairs / t_no_bar:.0f}x "
          f"on equal pair counts), {per_pair:.0f}x per pair summed, and "
          f"{target / np.max(np.abs(fx - REFERENCE) / REFERENCE):.0e}x more accurate")
    if coarse is not None:
        t_coarse = _best(lambda: gravpy.sweep(setup, LIGO_D0, configs="CCW", harmonics=[2, 3], resolution=coarse), 5)
        print(f"the same accuracy ({target:.1e}, shown by gravpy's error bar): gravpy {t_coarse * 1e3:.2f} ms "
              f"with its bar at {coarse.detector_length.order}^3 nodes and {coarse.angles} angles, "
              f"{peer_t / t_coarse:.0f}x faster")


if __name__ == "__main__":
    main()
