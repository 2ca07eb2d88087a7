"""CLI commands of the measurement analysis: ``uncertainty``, ``budget``, ``fit-sdof`` and
``estimate-g`` (registered by :func:`gravpy.cli.build_parser`)."""

from __future__ import annotations

import argparse
import math
import os
from contextlib import ExitStack
from typing import TYPE_CHECKING, Any

import numpy as np

from .._optional import require
from .processes import StopWorkersOnError, worker_initializer
from .output import number
from .values import AppendDistance, bounded, non_empty, relative_uncertainty
from ..analysis.criteria import COVERAGE_K, MIN_R2
from ..io.results import NETCDF_FORMATS, RESULT_FORMATS
from ..errors import InputFileError, OutOfRangeError, with_context

if TYPE_CHECKING:
    from .._engine.executors import ExecutorLike
    from .._engine.resolution import Resolution
    from .._engine.setups import Setup

# The modules behind each command are imported when it runs, so that the start-up of the CLI
# (and of `gravpy table2`) does not pay for them; python_tests/test_table2.py checks that
# `gravpy table2` imports none of them.

__all__ = ["register"]


def register(subparsers: Any, common: argparse.ArgumentParser) -> None:
    """Add the four analysis commands."""
    u = subparsers.add_parser(
        "uncertainty", parents=[common],
        help="model uncertainty of Gamma by Sobol quasi-Monte Carlo or linear propagation (Sec. MU, Table 1)",
        description="Standard uncertainty of |Gamma| and of its phase from a scrambled Sobol QMC "
        "over the inputs of the paper's Sec. MU. Default: the four two-bar configurations, "
        "n = 2 and 4, d0 = 300..420 mm, 2048 samples (about 30 s on 2 cores). --method linear "
        "propagates the same inputs to first order (GUM): sensitivity coefficients by central "
        "differences, 2 model runs per input, and prints the per-input contribution table.",
    )
    u.set_defaults(run=_run_uncertainty, run_test_mass=_run_uncertainty_test_mass, check_dependencies=_needs_dask,
                   out_formats=RESULT_FORMATS + NETCDF_FORMATS)
    u.add_argument("--method", choices=["qmc", "linear"], default="qmc",
                   help="qmc: Sobol quasi-Monte Carlo; linear: first-order GUM propagation (default: %(default)s)")
    u.add_argument("--samples", type=int, default=2048, metavar="N", help="Sobol points, a power of two (default: %(default)s)")
    u.add_argument("--seed", type=int, default=0, metavar="N", help="scrambling seed (default: %(default)s)")
    u.add_argument("--d0", type=float, action=AppendDistance, metavar="M", help="distance, m (repeatable; default: 0.300..0.420 in 10 mm steps)")
    u.add_argument("--config", action="append", metavar="NAME", help="configuration (repeatable; default: every two-bar one)")
    u.add_argument("--harmonic", type=int, action="append", metavar="N", help="harmonic (repeatable; default: 2 and 4)")
    u.add_argument(
        "--qmc-resolution", choices=["coarse", "base"], default="coarse",
        help="coarse: the QMC's Gauss-Legendre resolution (agrees with the default to <1 %% in the SUs); "
        "base: the resolution of --resolution and the other resolution options (default: %(default)s)",
    )
    u.add_argument("--chunk-size", type=int, default=32, metavar="N", help="samples per task (default: %(default)s)")
    par = u.add_mutually_exclusive_group()
    par.add_argument("--workers", type=int, metavar="N", help="run the samples on N local processes")
    par.add_argument("--scheduler", metavar="ADDRESS", type=non_empty("a scheduler address, e.g. tcp://host:8786"),
                     help="run the samples on a dask.distributed scheduler")

    b = subparsers.add_parser(
        "budget", parents=[common], help="the error budget of G (Table 1)",
        description="First-order Taylor propagation of the systematic and statistical "
        "uncertainties into Delta G / G (Sec. MU, Table 1), the distance row scaled by the "
        "power-law exponent. Without options: the paper's Table 1.",
    )
    b.set_defaults(run=_run_budget)
    b.add_argument("--d0", type=float, default=0.296, metavar="M", help="distance of the distance row, m (default: %(default)s)")
    b.add_argument("--exponent", type=bounded(0.0, 100.0, "a power-law exponent"), default=5.83, metavar="A", help="power-law exponent a (default: %(default)s)")
    b.add_argument("--gamma-su", type=relative_uncertainty, default=0.0014, metavar="F", help="relative SU of |Gamma| from the QMC (default: %(default)s)")
    b.add_argument("--gamma-phase-su", type=float, default=0.24, metavar="DEG", help="SU of the phase of Gamma, deg (default: %(default)s)")
    b.add_argument("--amplitude-su", type=float, default=0.0010, metavar="F", help="relative statistical SU of v_b0 (default: %(default)s)")
    b.add_argument("--q-su", type=float, default=0.0018, metavar="F", help="relative statistical SU of Q (default: %(default)s)")
    b.add_argument("--n-measurements", type=int, default=28, metavar="N", help="measurements combined (default: %(default)s)")
    b.add_argument("--statistical-all", type=float, default=0.0002, metavar="F", help="relative statistical SU of all measurements (default: %(default)s; negative: single / sqrt(N))")

    f = subparsers.add_parser(
        "fit-sdof", parents=[common], help="SDOF fit of a lock-in frequency sweep (CSV)",
        description="Fit a single-degree-of-freedom response to a CSV with columns "
        "frequency_hz, velocity_re, velocity_im [, sigma, temperature, pressure] (m/s, K, Pa) "
        "and check the paper's quality criteria (R^2 > 99 %%, temperature span < 0.1 K, "
        "pressure span < 0.01 mbar).",
    )
    f.set_defaults(run=_run_fit_sdof)
    f.add_argument("file", metavar="FILE", help="sweep CSV")
    f.add_argument("--min-r2", type=float, default=MIN_R2, metavar="F", help="R^2 criterion (default: %(default)s)")

    e = subparsers.add_parser(
        "estimate-g", parents=[common], help="estimate G from measurements (Eq. 2, CSV)",
        description="G from each measurement via Eq. 2 with its own Q and f0 and the model Gamma "
        "at its d0; inverse-variance weighted mean and the k = 1.96 band. CSV columns: config, "
        "harmonic, d0, amplitude, phase_deg, q, f0_hz, amplitude_su, q_su, f0_hz_su "
        "[, phase_deg_su, d0_su, amplitude_q_corr, label].",
    )
    e.set_defaults(run=_run_estimate_g, out_formats=RESULT_FORMATS + NETCDF_FORMATS)
    e.add_argument("file", metavar="FILE", help="measurement CSV")
    e.add_argument("--interpolation", choices=["local", "global", "exact"], default="local",
                   help="Gamma at each d0: local power law between grid points, the paper's single power-law fit, or exact (default: %(default)s)")
    e.add_argument("--gamma-su", type=relative_uncertainty, default=0.0014, metavar="F", help="relative SU of |Gamma| (default: %(default)s, the paper's)")
    e.add_argument("--k", type=bounded(0.0, 100.0, "a coverage factor"), default=COVERAGE_K, metavar="K", help="coverage factor of the band (default: %(default)s)")


def _needs_dask(args: argparse.Namespace) -> None:
    """Before any work: --scheduler needs dask.distributed."""
    if args.scheduler is not None:
        require("distributed", extra="distributed", what="dask schedulers", package="dask.distributed")


def _open_executor(args: argparse.Namespace, stack: ExitStack) -> ExecutorLike:
    if args.workers is not None:
        if args.workers < 1:
            raise OutOfRangeError(f"--workers = {args.workers} is not allowed: it must be at least 1")
        import concurrent.futures
        import multiprocessing

        # spawn: workers start clean (fork works too; spawn also suits macOS and Windows).
        pool = concurrent.futures.ProcessPoolExecutor(
            args.workers, mp_context=multiprocessing.get_context("spawn"),
            initializer=worker_initializer, initargs=(os.getpid(),),
        )
        stack.push(StopWorkersOnError(pool))
        return pool
    if args.scheduler is not None:
        distributed: Any = require("distributed", extra="distributed", what="dask schedulers",
                                   package="dask.distributed")
        client: Any = stack.enter_context(distributed.Client(args.scheduler))
        return client
    return None


def _run_uncertainty_test_mass(args: argparse.Namespace, setup: Any, res: Resolution, progress: bool) -> dict[str, Any]:
    from .test_mass import run_uncertainty

    return run_uncertainty(args, setup, res, progress)


def _run_uncertainty(args: argparse.Namespace, setup: Setup, res: Resolution, progress: bool) -> dict[str, Any]:
    from ..analysis.uncertainty import MEASURED_D0, model_uncertainty, qmc_resolution

    resolution = qmc_resolution() if args.qmc_resolution == "coarse" else res
    d0 = np.asarray(args.d0, dtype=float) if args.d0 else MEASURED_D0
    if args.method == "linear":
        return _run_linear_uncertainty(args, setup, resolution, d0)
    with ExitStack() as stack:
        executor = _open_executor(args, stack)
        result = model_uncertainty(
            setup, d0, configs=args.config, harmonics=args.harmonic or [2, 4],
            samples=args.samples, seed=args.seed, resolution=resolution, executor=executor,
            chunk_size=args.chunk_size, threads=args.threads, progress=progress,
        )
    args.labelled_result = result  # --out FILE.nc
    rows = result.records()
    top_abs, top_phase = result.maximum("abs"), result.maximum("phase")
    out: dict[str, Any] = {
        "method": "qmc",
        "samples": result.samples,
        "seed": result.seed,
        "inputs": [{"name": i.name, "standard_uncertainty": i.standard_uncertainty, "group": i.group}
                   for i in result.inputs],
        "rows": rows,
        "max_gamma_rel_su": top_abs,
        "max_phase_su_deg": top_phase,
        "ranking_abs": [{"group": k, "share": v} for k, v in result.ranking("abs", by_group=True)],
        "ranking_phase": [{"group": k, "share": v} for k, v in result.ranking("phase", by_group=True)],
        "min_linear_r2_abs": float(np.min(result.abs_linear_r2)),
        "min_linear_r2_phase": float(np.min(result.phase_linear_r2)),
        "qmc_resolution": resolution.to_dict(),
    }
    if not args.json:
        print(f"Sobol QMC, {result.samples} samples (seed {result.seed}), {len(result.inputs)} inputs, "
              f"{resolution.bar_points} bar points / {resolution.detector_nodes} detector nodes")
        print(f"{'config':<9} {'n':>2} {'d0 (mm)':>8} {'|Gamma|':>12} {'SU |G| (%)':>11} {'SU arg (deg)':>13}  dominant (|G| / arg)")
        for r in rows:
            print(f"{r['config']:<9} {r['harmonic']:>2} {1e3 * r['d0']:8.1f} {r['gamma_abs']:12.6e} "
                  f"{100 * r['gamma_rel_su']:11.4f} {r['phase_su_deg']:13.4f}  "
                  f"{r['dominant_abs']} ({100 * r['dominant_abs_share']:.0f} %) / "
                  f"{r['dominant_phase']} ({100 * r['dominant_phase_share']:.0f} %)")
        for label, top, unit, scale, paper in (
            ("|gamma|", top_abs, "%", 100.0, "0.14 %"), ("phase", top_phase, "deg", 1.0, "0.24 deg")
        ):
            print(f"largest SU of {label}: {scale * top['value']:.4f} {unit} (paper: {paper}) at "
                  f"{top['config']} n = {top['harmonic']} d0 = {1e3 * top['d0']:.0f} mm; "
                  f"dominant input {top['dominant']} ({100 * top['dominant_share']:.0f} %)")
        for label, key in (("|gamma|", "ranking_abs"), ("phase", "ranking_phase")):
            shares = ", ".join(f"{x['group']} {100 * x['share']:.1f} %" for x in out[key][:4])
            print(f"variance shares of {label}: {shares}")
    return out


def _run_linear_uncertainty(args: argparse.Namespace, setup: Setup, resolution: Resolution,
                            d0: np.ndarray) -> dict[str, Any]:
    from ..analysis.linear_uncertainty import linear_uncertainty

    result = linear_uncertainty(setup, d0, configs=args.config, harmonics=args.harmonic or [2, 4],
                                resolution=resolution, threads=args.threads)
    args.labelled_result = result  # --out FILE.nc
    rows = result.records()
    top_abs, top_phase = result.maximum("abs"), result.maximum("phase")
    tables = {q: result.contribution_table(top["config"], top["harmonic"], top["d0"])
              for q, top in (("abs", top_abs), ("phase", top_phase))}
    out: dict[str, Any] = {
        "method": "linear",
        "evaluations": result.evaluations,
        "step": result.step,
        "inputs": [{"name": i.name, "standard_uncertainty": i.standard_uncertainty, "group": i.group}
                   for i in result.inputs],
        "rows": rows,
        "max_gamma_rel_su": top_abs,
        "max_phase_su_deg": top_phase,
        "contributions_at_max_abs": tables["abs"],
        "contributions_at_max_phase": tables["phase"],
        "qmc_resolution": resolution.to_dict(),
    }
    if not args.json:
        print(f"Linear (GUM) propagation, {len(result.inputs)} inputs, {result.evaluations} model runs "
              f"(central differences at +-{result.step:g} SU), {resolution.bar_points} bar points / "
              f"{resolution.detector_nodes} detector nodes")
        print(f"{'config':<9} {'n':>2} {'d0 (mm)':>8} {'|Gamma|':>12} {'SU |G| (%)':>11} {'SU arg (deg)':>13}  dominant (|G| / arg)")
        for r in rows:
            print(f"{r['config']:<9} {r['harmonic']:>2} {1e3 * r['d0']:8.1f} {r['gamma_abs']:12.6e} "
                  f"{100 * r['gamma_rel_su']:11.4f} {r['phase_su_deg']:13.4f}  "
                  f"{r['dominant_abs']} ({100 * r['dominant_abs_share']:.0f} %) / "
                  f"{r['dominant_phase']} ({100 * r['dominant_phase_share']:.0f} %)")
        for label, top, unit, scale, q in (("|gamma|", top_abs, "%", 100.0, "abs"),
                                           ("phase", top_phase, "deg", 1.0, "phase")):
            print(f"largest SU of {label}: {scale * top['value']:.4f} {unit} at {top['config']} "
                  f"n = {top['harmonic']} d0 = {1e3 * top['d0']:.0f} mm; contributions there:")
            print(f"  {'input':<26} {'u(x)':>10} {'c |G|':>12} {'u |G| (%)':>10} {'c arg (rad/u)':>14} {'u arg (deg)':>11}")
            for c in tables[q]:
                print(f"  {c['input']:<26} {c['standard_uncertainty']:10.3g} {c['abs_sensitivity']:12.4e} "
                      f"{100 * c['gamma_rel_contribution']:10.5f} {c['phase_sensitivity']:14.4e} "
                      f"{c['phase_contribution_deg']:11.5f}")
    return out


def _run_budget(args: argparse.Namespace, setup: Setup, res: Resolution, progress: bool) -> dict[str, Any]:
    from ..analysis.budget import measurement_budget, paper_budget

    defaults = (0.296, 5.83, 0.0014, 0.24, 0.0010, 0.0018, 28, 0.0002)
    given = (args.d0, args.exponent, args.gamma_su, args.gamma_phase_su, args.amplitude_su,
             args.q_su, args.n_measurements, args.statistical_all)
    if given == defaults:
        budget = paper_budget()
    else:
        budget = measurement_budget(
            d0=args.d0, exponent=args.exponent, gamma_rel_su=args.gamma_su,
            gamma_phase_su_deg=args.gamma_phase_su, amplitude_rel_su=args.amplitude_su,
            q_rel_su=args.q_su, n_measurements=args.n_measurements,
            statistical_all=None if args.statistical_all < 0 else args.statistical_all,
        )
    if not args.json:
        print(budget.table())
    return budget.to_dict()


def _run_fit_sdof(args: argparse.Namespace, setup: Setup, res: Resolution, progress: bool) -> dict[str, Any]:
    from ..analysis.sdof import fit_sdof
    from ..io.sweeps import read_sweep_csv

    if not (math.isfinite(args.min_r2) and 0 <= args.min_r2 <= 1):
        raise OutOfRangeError(f"--min-r2 = {args.min_r2} is not allowed: it must be from 0 to 1")
    data = read_sweep_csv(args.file)
    try:
        fit = fit_sdof(data, min_r2=args.min_r2)
    except ValueError as e:  # numpy.linalg.LinAlgError too: name the file it came from
        raise with_context(e, f"{args.file}: the SDOF fit failed", InputFileError) from None
    out = fit.to_dict()
    out["file"] = args.file
    if not args.json:
        print(f"SDOF fit of {args.file}: {fit.points} points, "
              f"{'weighted by sigma' if fit.weighted else 'unweighted'}")
        rows = (("f0", fit.f0_hz, fit.f0_hz_su, "Hz", ".9f"), ("Q", fit.q, fit.q_su, "", ".1f"),
                ("amplitude", fit.amplitude, fit.amplitude_su, "m/s", ".6e"),
                ("phase", fit.phase_deg, fit.phase_deg_su, "deg", ".4f"),
                ("offset re", fit.offset_re, fit.offset_re_su, "m/s", ".4e"),
                ("offset im", fit.offset_im, fit.offset_im_su, "m/s", ".4e"))
        for name, v, su, unit, spec in rows:
            print(f"  {name:<10} {format(v, spec):>20} +- {format(su, spec):<16} {unit}")
        print(f"  R^2 = {100 * fit.r2:.4f} %, reduced chi^2 = {number(fit.chi2_reduced, '.4g')}, "
              f"corr(amplitude, Q) = {fit.correlation('amplitude', 'q'):.3f}")
        failures = fit.quality.failures()
        print("  quality criteria: " + ("passed" if not failures else "FAILED: " + "; ".join(failures)))
    return out


def _run_estimate_g(args: argparse.Namespace, setup: Setup, res: Resolution, progress: bool) -> dict[str, Any]:
    from ..analysis.estimate import estimate_g
    from ..io.measurements import read_measurements_csv

    measurements = read_measurements_csv(args.file)
    est = estimate_g(
        measurements, setup, interpolation=args.interpolation, resolution=res,
        gamma_rel_su=args.gamma_su, k=args.k, threads=args.threads, progress=progress,
    )
    args.labelled_result = est  # --out FILE.nc
    out = est.to_dict()
    out["file"] = args.file
    if not args.json:
        print(f"G from {len(est.values)} measurements in {args.file} (Eq. 2, Gamma: {args.interpolation} interpolation)")
        print(f"{'label':<14} {'config':<9} {'n':>2} {'d0 (mm)':>8} {'G (1e-11)':>10} {'stat (%)':>9} "
              f"{'sys (%)':>8} {'dphase (deg)':>13}")
        for v in est.values:
            m = v.measurement
            print(f"{m.label[:14]:<14} {m.config:<9} {m.harmonic:>2} {1e3 * m.d0:8.1f} {1e11 * v.g:10.5f} "
                  f"{100 * v.statistical:9.3f} {100 * v.systematic:8.3f} {v.phase_difference_deg:13.3f}")
        low, high = est.band
        print(f"weighted mean G = {est.g:.6e} m^3 kg^-1 s^-2 "
              f"(statistical {100 * est.statistical / est.g:.3f} %, systematic "
              f"{100 * est.systematic / est.g:.3f} %, combined {100 * est.combined / est.g:.3f} %)")
        print(f"{'95 %' if abs(est.k - 1.96) < 1e-12 else f'k = {est.k}'} band: {low:.5e} .. {high:.5e} "
              f"(+-{100 * est.k * est.combined / est.g:.2f} %); reduced chi^2 = {number(est.chi2_reduced, '.3f')}; "
              f"deviation from CODATA 2018: {100 * (est.g / est.reference - 1):+.3f} %")
    return out

