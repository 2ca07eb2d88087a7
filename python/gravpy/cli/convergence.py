"""``gravpy convergence``: the numerical error of a setup's Gamma, axis by axis."""

from __future__ import annotations

import argparse
from typing import Any

from .values import AppendDistance
from .._engine.resolution import Resolution
from .._engine.setups import Setup
from ..io.results import NETCDF_FORMATS, RESULT_FORMATS


def register(sub: Any, common: argparse.ArgumentParser) -> None:
    """Add the ``convergence`` command."""
    p = sub.add_parser("convergence", parents=[common],
                       help="convergence study: how Gamma moves when each resolution axis doubles")
    p.add_argument("--d0", type=float, action=AppendDistance, metavar="M",
                   help="distance, m (repeatable; default: 0.3 and 0.6)")
    p.add_argument("--harmonic", type=int, action="append", metavar="N",
                   help="harmonic (repeatable; default: 2 and 4)")
    p.add_argument("--config", action="append", metavar="NAME",
                   help="configuration (repeatable; default: all)")
    p.set_defaults(run=_run, out_formats=RESULT_FORMATS + NETCDF_FORMATS)


def _run(args: argparse.Namespace, setup: Setup, res: Resolution, progress: bool) -> dict[str, Any]:
    from .._engine.convergence import convergence_study  # on use: keeps the CLI start-up light

    rows = convergence_study(setup, args.d0 or (0.3, 0.6), resolution=res, configs=args.config,
                             harmonics=args.harmonic or (2, 4), threads=args.threads)
    args.labelled_result = rows  # --out FILE.nc
    if not args.json:
        print(f"Largest relative change of Gamma (d0 = {args.d0 or [0.3, 0.6]} m)")
        print(f"{'change':<18} {'max |dGamma|/|Gamma|':>22}")
        for r in rows:
            label = r.axis if r.axis in ("coarsened", "prism") else f"{r.axis} x2"
            print(f"{label:<18} {r.max_rel_change:22.3e}")
    return {"rows": [{"axis": r.axis, "max_rel_change": r.max_rel_change} for r in rows]}
