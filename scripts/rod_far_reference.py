#!/usr/bin/env python3
"""Write ``tests/data/rod_far_reference.tsv``: thin-rod fields at 60 digits for the far-field tests.

Two kinds of rows, for ``tests/prism_precision.rs``:

- ``sweep``: the attraction / G of a rod of unit length and mass, centred at the origin along
  (cos 0.3, sin 0.3, 0) (the direction exactly as the doubles ``sin_cos(0.3)`` give it), at 40
  points on an oblique line from 3 to 5 lengths from the centre, across the switch from the
  closed form to the far-field series (3.85 lengths).
- ``harmonic``: the 2 Omega coefficient c_2 = (1/64) sum_j g_y(phi_j) exp(-2 i phi_j) of the
  paper's first bar as a thin rod (length 0.49986 m, mass 0.9708 kg) turning about its centre,
  at the detector point 0.1 m along the beam, with the bar's centre at the distances 300, 3000
  and 1e4 bar lengths (``d0 = lengths * 0.49986`` m) as ``Setup::paper`` places it, sampled at
  the 64 angles ``2 pi j / 64`` as doubles (the transform's phases exact, as an FFT's: with the
  doubles' phases the constant monopole would leak into c_2 at 1e-16 |c_0|).

The field of a uniform segment is its closed form, evaluated at 60 digits, so that the
cancellation the double-precision code must avoid is harmless here.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from mpmath import mp

DIGITS = 60
OUT = Path(__file__).resolve().parent.parent / "tests" / "data" / "rod_far_reference.tsv"


def segment_field(half: float, mass: float, u: tuple[mp.mpf, mp.mpf], r: list[mp.mpf]) -> list[mp.mpf]:
    """Attraction / G at r of a segment of half-length `half` and `mass` along the unit u, centred at 0."""
    lam = mp.mpf(mass) / (2 * mp.mpf(half))
    ux, uy = u
    a = ux * r[0] + uy * r[1]
    w = [r[0] - a * ux, r[1] - a * uy, r[2]]
    rho2 = w[0] ** 2 + w[1] ** 2 + w[2] ** 2
    u1, u2 = -mp.mpf(half) - a, mp.mpf(half) - a
    r1, r2 = mp.sqrt(u1 * u1 + rho2), mp.sqrt(u2 * u2 + rho2)
    along = lam * (1 / r1 - 1 / r2)
    across = -lam * (u2 / r2 - u1 / r1) / rho2
    return [along * ux + across * w[0], along * uy + across * w[1], across * w[2]]


def unit_direction(c: float, s: float) -> tuple[mp.mpf, mp.mpf]:
    n = mp.sqrt(mp.mpf(c) ** 2 + mp.mpf(s) ** 2)
    return (mp.mpf(c) / n, mp.mpf(s) / n)


def table() -> str:
    mp.dps = DIGITS
    lines = [
        "# Thin-rod fields at 60 digits for tests/prism_precision.rs, written by scripts/rod_far_reference.py.",
        "# sweep x y z g_x g_y g_z      (unit rod along (cos 0.3, sin 0.3, 0), attraction / G)",
        "# harmonic LENGTHS re_c2 im_c2  (2 Omega of g_y / G at the detector point, paper's first bar)",
    ]
    u = unit_direction(math.cos(0.3), math.sin(0.3))
    d = [0.6, -0.7, 0.39]
    norm = math.sqrt(sum(x * x for x in d))
    for i in range(40):
        t = 3.0 + 2.0 * i / 39
        p = [x / norm * t for x in d]
        g = segment_field(0.5, 1.0, u, [mp.mpf(x) for x in p])
        lines.append("\t".join(["sweep"] + [repr(x) for x in p] + [repr(float(x)) for x in g]))
    length, mass = 0.49986, 0.9708
    centre_x = 0.5 + (0.1 - 0.5)  # Setup::centre with the misalignment 0, as doubles
    for lengths in (300.0, 3000.0, 1e4):
        d0 = lengths * length
        offset = [mp.mpf(0.1 - centre_x), mp.mpf(0.0 - d0), mp.mpf(0.0)]
        c2 = mp.mpc(0)
        n = 64
        for j in range(n):
            angle = 2.0 * math.pi * j / n
            phi = mp.mpf(angle)
            g = segment_field(0.5 * length, mass, (mp.cos(phi), mp.sin(phi)), offset)
            # The DFT's own phases exact (as the FFT's), the field at the angles as doubles.
            c2 += g[1] * mp.expj(-2 * (2 * mp.pi * j / n))
        c2 /= n
        lines.append("\t".join(["harmonic", repr(lengths), repr(float(c2.real)), repr(float(c2.imag))]))
    return "\n".join(lines) + "\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare with the committed file")
    args = parser.parse_args()
    text = table()
    if args.check:
        if OUT.read_text() != text:
            print(f"{OUT} differs from what this script writes", file=sys.stderr)
            return 1
        return 0
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(text)
    print(f"wrote {OUT} ({text.count(chr(10))} lines)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
