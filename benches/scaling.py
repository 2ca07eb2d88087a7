"""Cost against problem size: time per point-pair interaction stays flat when detector nodes,
bar points or angles grow (the kernel is O(nodes x points x angles), memory O(nodes + points)).

    python benches/scaling.py

Prints wall time and ns per interaction for each size (best of three).
"""

from __future__ import annotations

import time

import gravpy
from gravpy import AxisRule


def main() -> None:
    base = gravpy.Resolution.paper().replace(half_turn_symmetry=False)
    variants = [
        ("paper (576 nodes, 396 points, 64 angles)", base),
        ("nodes x4", base.replace(detector_length=AxisRule(144, 4))),
        ("nodes x16", base.replace(detector_length=AxisRule(576, 4))),
        ("nodes x61 (35 136, the paper's FE size)", base.replace(detector_length=AxisRule(2196, 4))),
        ("bar points x4", base.replace(bar_length=AxisRule(396, 1))),
        ("bar points x16", base.replace(bar_length=AxisRule(1584, 1))),
        ("angles x4", base.replace(angles=256)),
        ("angles x16", base.replace(angles=1024)),
    ]
    d0 = [0.3, 0.45]
    # Counted unfolded: the sweep sums each mirror pair of bar points about the detector's
    # mid-plane once (docs/design.md, "Mirror symmetry"), so ns/interaction includes that.
    print(f"{'size':<42} {'interactions':>13} {'wall (s)':>9} {'ns/interaction':>15}")
    for name, res in variants:
        n = len(d0) * 2 * res.angles * res.bar_points * res.detector_nodes
        best = float("inf")
        for _ in range(3):
            t = time.perf_counter()
            gravpy.sweep(d0=d0, configs=["CCW-CW"], harmonics=[2], resolution=res)
            best = min(best, time.perf_counter() - t)
        print(f"{name:<42} {n:13.3e} {best:9.3f} {1e9 * best / n:15.3f}")


if __name__ == "__main__":
    main()
