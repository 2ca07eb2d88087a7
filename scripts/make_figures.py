#!/usr/bin/env python3
"""Regenerate the figures in docs/figures/ from the paper's setup (never edit them by hand).

    python scripts/make_figures.py            # docs/figures/*.png
    python scripts/make_figures.py --out DIR  # somewhere else

Each figure is exactly what ``gravpy plot NAME --out docs/figures/NAME.png`` draws, at the
default resolution; the files are deterministic for a given gravpy and matplotlib.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

#: The figures committed to docs/figures/, in the order the guide shows them.
DOC_FIGURES = ("field", "spectrum", "distance", "phasors")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "figures",
                        help="directory (default: docs/figures)")
    parser.add_argument("--dpi", type=int, default=200, help="PNG resolution (default: %(default)s)")
    args = parser.parse_args(argv)
    from gravpy import plots

    args.out.mkdir(parents=True, exist_ok=True)
    for name in DOC_FIGURES:
        start = time.perf_counter()
        fig = plots.FIGURES[name][1]()
        path = plots.save_figure(fig, args.out / f"{name}.png", dpi=args.dpi)
        print(f"wrote {path} ({time.perf_counter() - start:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
