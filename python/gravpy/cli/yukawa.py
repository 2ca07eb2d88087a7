"""``gravpy yukawa-reach``: the |alpha| of a Yukawa term a campaign excludes at each range,
G fitted from the same data (registered by :func:`gravpy.cli.build_parser`)."""

from __future__ import annotations

import argparse
from typing import Any

from .._engine.resolution import Resolution
from .._engine.setups import Setup
from ..errors import OutOfRangeError
from .values import AppendDistance, bounded, log_ranges, relative_uncertainty

__all__ = ["register"]


def register(subparsers: Any, common: argparse.ArgumentParser) -> None:
    """Add the ``yukawa-reach`` command."""
    y = subparsers.add_parser(
        "yukawa-reach", parents=[common],
        help="the |alpha| of a Yukawa term a campaign excludes at each range, G free",
        description="For each range lambda (default 1 mm to 100 m), the smallest |alpha| of "
        "V = -G m1 m2 / r (1 + alpha e^(-r/lambda)) that a campaign excludes at coverage k, with "
        "G fitted from the same data (docs/design.md#yukawa-reach). The campaign: a measurement "
        "CSV as estimate-g reads it (--measurements), each measurement with its own uncertainty "
        "of G and the model's; or a synthetic one (default, --synthetic N); or a planned one "
        "(--d0, --config, --harmonic, --measurement-su).",
    )
    y.set_defaults(run=_run, out_formats=(".json", ".csv"))
    y.add_argument("--measurements", metavar="FILE", help="measurement CSV (the estimate-g format)")
    y.add_argument("--synthetic", type=int, default=28, metavar="N", help="measurements of the synthetic campaign used without --measurements or --d0 (default: %(default)s)")
    y.add_argument("--seed", type=int, default=0, metavar="N", help="seed of the synthetic campaign (default: %(default)s)")
    y.add_argument("--d0", type=float, action=AppendDistance, metavar="M", help="a planned campaign: distance to measure, m (repeatable)")
    y.add_argument("--config", action="append", metavar="NAME", help="a planned campaign's configuration (repeatable; default: every two-bar one)")
    y.add_argument("--harmonic", type=int, default=2, metavar="N", help="a planned campaign's harmonic (default: %(default)s)")
    y.add_argument("--ranges", type=float, nargs=3, metavar=("MIN", "MAX", "COUNT"), help="lambda from MIN to MAX m, COUNT log-spaced values (default: 1e-3 100 21)")
    y.add_argument("--measurement-su", type=relative_uncertainty, default=0.0146, metavar="F", help="a planned campaign's relative SU of one measurement (default: %(default)s)")
    y.add_argument("--model-su", type=relative_uncertainty, default=0.0014, metavar="F", help="relative SU of the model (default: %(default)s)")
    y.add_argument("--repeats", type=int, default=1, metavar="N", help="measurements per configuration and distance (default: %(default)s)")
    y.add_argument("--k", type=bounded(0.0, 100.0, "a coverage factor"), default=1.96, metavar="K", help="coverage factor (default: %(default)s, 95 %%)")


def _run(args: argparse.Namespace, setup: Setup, res: Resolution, progress: bool) -> dict[str, Any]:
    from ..analysis.yukawa_reach import yukawa_reach

    ranges = log_ranges(args.ranges)
    measurements = None
    if args.d0 is None:
        if args.measurements is not None:
            from ..io.measurements import read_measurements_csv

            measurements = read_measurements_csv(args.measurements)
        else:
            from ..analysis.estimate import synthetic_campaign

            if not 2 <= args.synthetic <= 10_000:
                raise OutOfRangeError(f"--synthetic = {args.synthetic} is not allowed: it must be from 2 to 10000")
            measurements = list(synthetic_campaign(args.synthetic, setup=setup, seed=args.seed).measurements)
    reach = yukawa_reach(setup, args.d0, measurements=measurements, configs=args.config, harmonic=args.harmonic,
                         ranges=ranges, measurement_su=args.measurement_su, model_su=args.model_su,
                         repeats=args.repeats, k=args.k, resolution=res, threads=args.threads)
    best_range, best_alpha = reach.best()
    rows = reach.records()
    campaign = (f"measurements {args.measurements}" if args.measurements and args.d0 is None
                else f"a synthetic campaign of {args.synthetic} (seed {args.seed})" if args.d0 is None
                else "a planned campaign")
    out: dict[str, Any] = {"rows": rows, "best": {"range_m": best_range, "alpha": best_alpha},
                           "k": reach.k, "campaign": campaign,
                           "points": [{"config": c, "harmonic": h, "d0": x} for c, h, x in reach.points],
                           "model_su": reach.model_su, "repeats": reach.repeats}
    if not args.json:
        print(f"|alpha| excluded at k = {reach.k:g} with G free: {campaign}, {len(reach.points)} "
              f"measurement(s), {100 * reach.model_su:g} % model uncertainty")
        print(f"{'lambda (m)':>12} {'|alpha|':>12}")
        for r in rows:
            shown = f"{r['alpha']:12.4g}" if r["alpha"] is not None else (
                f"{'(numerics)':>12}" if r["limited_by"] else f"{'no reach':>12}")
            print(f"{r['range_m']:12.4g} {shown}")
        print(f"furthest reach: |alpha| = {best_alpha:.4g} at lambda = {best_range:.4g} m")
    return out
