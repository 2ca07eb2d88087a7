"""CLI commands of the modal force: ``table2``, ``force`` and ``spectrum`` (registered by
:func:`gravpy.cli.build_parser`)."""

from __future__ import annotations

import argparse
from typing import Any

import math

from .._engine.resolution import Resolution
from .output import number
from .values import AppendDistance
from .._engine.limits import MAX_D0_COUNT
from .._engine.setups import Setup
from ..analysis.table2_plain import PAPER_TABLE2, table2_distances, table2_rows
from ..io.results import NETCDF_FORMATS, RESULT_FORMATS
from ..errors import InvalidValueError, OutOfRangeError

# numpy, the sweep and the Table 2 API are imported by the commands that use them: `gravpy
# table2` runs without them (gravpy.analysis.table2_plain), unless it needs the labelled result.

__all__ = ["register"]


def register(sub: Any, common: argparse.ArgumentParser) -> None:
    """Add the ``table2``, ``force`` and ``spectrum`` commands."""
    t2 = sub.add_parser("table2", parents=[common], help="the paper's Table 2: power-law exponents of |Gamma| over d0")
    t2.set_defaults(run=_run_table2, out_formats=RESULT_FORMATS + NETCDF_FORMATS)
    t2.add_argument("--d0-min", type=float, default=0.300, metavar="M", help="smallest d0, m (default: %(default)s)")
    t2.add_argument("--d0-max", type=float, default=0.600, metavar="M", help="largest d0, m (default: %(default)s)")
    t2.add_argument("--d0-count", type=int, default=31, metavar="N", help="distances (default: %(default)s)")
    t2.add_argument("--method", choices=["nonlinear", "loglog"], default="nonlinear", help="fit (default: %(default)s, as the paper's MATLAB power1)")

    force = sub.add_parser("force", parents=[common], help="modal force, Gamma, velocity, displacement and power at d0")
    force.set_defaults(run=_run_force, run_test_mass=_run_force_test_mass, out_formats=RESULT_FORMATS + NETCDF_FORMATS)
    force.add_argument("--d0", type=float, required=True, action=AppendDistance, metavar="M", help="distance, m (repeatable)")
    force.add_argument("--harmonic", type=int, action="append", metavar="N", help="harmonic n (repeatable; default: 2 and 4)")
    force.add_argument("--config", action="append", metavar="NAME", help="configuration, e.g. CW-CCW (repeatable; default: all)")
    force.add_argument("--mode", default="bending1", choices=["bending1", "bending2", "bending3", "translation", "rotation"], help="detector mode (default: %(default)s)")
    force.add_argument("--error-estimate", action="store_true", help="replace the default error bar's quadrature and aliasing parts by the full estimate (each resolution axis refined twofold, about 15x the cost)")
    tm = force.add_argument_group("a test mass's response (--setup with [detector] kind = \"test-mass\")")
    tm.add_argument("--rotor-frequency", type=float, metavar="HZ", help="rotor frequency f_rot: adds the displacement and angle at n f_rot")
    tm.add_argument("--pendulum-frequency", type=float, default=0.0, metavar="HZ", help="pendulum resonance of the suspension (default: 0, a free mass)")
    tm.add_argument("--pendulum-q", type=float, default=math.inf, metavar="Q", help="quality factor of the pendulum (default: undamped)")
    tm.add_argument("--arm-length", type=float, metavar="M", help="arm length L: adds the strain h = x / L")

    spec = sub.add_parser("spectrum", parents=[common], help="harmonic amplitudes 0..16 relative to the static value (Fig. 2a)")
    spec.set_defaults(run=_run_spectrum, run_test_mass=_run_spectrum_test_mass)
    spec.add_argument("--d0", type=float, default=0.3, metavar="M", help="distance, m (default: %(default)s)")
    spec.add_argument("--config", default="CCW-CW", metavar="NAME", help="configuration (default: %(default)s)")
    spec.add_argument("--max-harmonic", type=int, default=16, metavar="N", help="highest harmonic (default: %(default)s)")


def _run_table2(args: argparse.Namespace, setup: Setup, res: Resolution, progress: bool) -> dict[str, Any]:
    if not 3 <= args.d0_count <= MAX_D0_COUNT:
        raise OutOfRangeError(f"--d0-count = {args.d0_count} is not allowed: it must be from 3 to {MAX_D0_COUNT}")
    if not (math.isfinite(args.d0_min) and math.isfinite(args.d0_max) and 0 < args.d0_min < args.d0_max):
        raise OutOfRangeError(
            f"--d0-min {args.d0_min} and --d0-max {args.d0_max} are not allowed: they must be "
            "finite with 0 < d0-min < d0-max (m)"
        )
    d0 = table2_distances(args.d0_min, args.d0_max, args.d0_count)
    netcdf = (getattr(args, "out", None) or "").lower().endswith(NETCDF_FORMATS)
    rows = None
    if not (progress or netcdf):
        # Without numpy: the same rows, warnings and errors as gravpy.table2.
        rows = table2_rows(setup, d0, res, args.method, args.threads, args.force)
    if rows is None:
        import numpy as np

        from ..analysis.paper import general_table2, table2

        if progress or netcdf:  # a progress bar, or the labelled result for --out FILE.nc
            table = table2(setup, d0=d0, resolution=res, method=args.method,
                           threads=args.threads, progress=progress)
        else:  # a fit failed: the general path words the error
            table = general_table2(setup, np.asarray(d0), res, None, (2, 4), args.method,
                                   args.threads, False, args.force)
        args.labelled_result = table  # --out FILE.nc
        rows = [(r.config, r.harmonic, r.exponent, r.gamma, r.r2) for r in table]
    out = {
        "method": args.method,
        "d0": d0,
        "rows": [
            {"config": config, "harmonic": n, "exponent": a, "gamma": g, "r2": r2}
            for config, n, a, g, r2 in rows
        ],
    }
    if not args.json:
        print(f"Power law |Gamma| = gamma / d0^a, d0 = {d0[0]*1e3:.0f}..{d0[-1]*1e3:.0f} mm "
              f"({len(d0)} values), {args.method} fit, {res.model} model")
        print(f"{'config':<9} {'n':>2} {'a':>7} {'paper a':>8} {'gamma (kg m^(a-2))':>19} {'R^2 (%)':>9}")
        for config, n, a, g, r2 in rows:
            paper = PAPER_TABLE2.get((config, n))
            paper_s = f"{paper:8.2f}" if paper is not None else f"{'-':>8}"
            print(f"{config:<9} {n:>2} {a:7.3f} {paper_s} {g:19.6e} {100*r2:9.3f}")
        print(f"average R^2 = {100 * math.fsum(r[4] for r in rows) / len(rows):.3f} %")
    return out


def _run_force_test_mass(args: argparse.Namespace, setup: Any, res: Resolution, progress: bool) -> dict[str, Any]:
    from .test_mass import run_force

    return run_force(args, setup, res, progress)


def _run_spectrum_test_mass(args: argparse.Namespace, setup: Any, res: Resolution, progress: bool) -> dict[str, Any]:
    from .test_mass import run_spectrum

    return run_spectrum(args, setup, res, progress)


def _run_force(args: argparse.Namespace, setup: Setup, res: Resolution, progress: bool) -> dict[str, Any]:
    from .._engine.sweep import sweep

    for option in ("rotor_frequency", "arm_length"):
        if getattr(args, option) is not None:
            raise InvalidValueError(f"--{option.replace('_', '-')} applies to a test-mass setup ([detector] kind = \"test-mass\")")
    if args.pendulum_frequency != 0.0 or args.pendulum_q != math.inf:
        raise InvalidValueError("--pendulum-frequency and --pendulum-q apply to a test-mass setup ([detector] kind = \"test-mass\")")

    result = sweep(
        setup,
        args.d0,
        configs=args.config,
        harmonics=args.harmonic or [2, 4],
        resolution=res,
        threads=args.threads,
        progress=progress,
        mode=args.mode,
        error_estimate=args.error_estimate,
    )
    args.labelled_result = result  # --out FILE.nc
    records = result.records()
    if not args.json:
        extra = [k for k in ("velocity_amplitude", "displacement_amplitude", "power")
                 if records and k in records[0]]
        names = {"velocity_amplitude": "v (m/s)", "displacement_amplitude": "x (m)", "power": "P (W)"}
        # The error bar sits beside |Gamma| (docs/guide.md, "Accuracy"): the default bound, or
        # the full estimate with --error-estimate.
        print(f"{'config':<9} {'n':>2} {'d0 (m)':>8} {'|F_n| (N)':>11} {'phase':>8} {'|Gamma|':>11} "
              f"{'+/- Gamma':>10} " + " ".join(f"{names[k]:>10}" for k in extra))
        for r in records:
            error = r.get("gamma_error")
            # None: no error bar (error_bar=False); inf: there is no bound (a warning says why).
            error_s = number(error, "10.2e", f"{'no bound':>10}") if error is not None else f"{'-':>10}"
            print(f"{r['config']:<9} {r['harmonic']:>2} {r['d0']:8.4f} {r['force_amplitude']:11.4e} "
                  f"{r['force_phase_deg']:7.2f}° {r['gamma_abs']:11.5e} {error_s} "
                  + " ".join(f"{r[k]:10.3e}" for k in extra))
    return {"results": records}


def _run_spectrum(args: argparse.Namespace, setup: Setup, res: Resolution, progress: bool) -> dict[str, Any]:
    if args.max_harmonic < 1:
        raise OutOfRangeError(f"--max-harmonic = {args.max_harmonic} is not allowed: it must be at least 1")
    from ..analysis.paper import spectrum

    lines = spectrum(setup, args.d0, args.config, max_harmonic=args.max_harmonic, resolution=res, threads=args.threads)
    if not args.json:
        print(f"Modal force spectrum, {args.config}, d0 = {args.d0} m")
        print(f"{'n':>3} {'|F_n| (N)':>12} {'|F_n|/|F_0|':>12}")
        for line in lines:
            print(f"{line.harmonic:>3} {line.amplitude:12.4e} {line.ratio:12.4e}")
    return {
        "config": args.config,
        "d0": args.d0,
        "results": [{"harmonic": s.harmonic, "amplitude": s.amplitude, "ratio": s.ratio} for s in lines],
    }
