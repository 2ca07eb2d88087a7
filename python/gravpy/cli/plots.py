"""``gravpy plot NAME``: the paper's figures, one command each (registered by
:func:`gravpy.cli.build_parser`).

``--out`` chooses the file by its suffix: ``.png`` (300 dpi), ``.pdf`` or ``.svg`` write the
figure; ``.csv`` or ``.json`` write the numbers behind it instead (:mod:`gravpy.plots`'
``*_data`` functions), with the gravpy version and setup. The default is ``NAME.png``.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any, Callable

import numpy as np

from .._engine.resolution import Resolution
from .._engine.setups import Setup
from .._engine.limits import MAX_D0_COUNT
from .._optional import require
from .values import bounded, log_ranges, relative_uncertainty
from ..errors import InvalidValueError, OutOfRangeError, with_context

__all__ = ["register", "FIGURE_HELP"]

IMAGE_FORMATS = (".png", ".pdf", ".svg")
DATA_FORMATS = (".json", ".csv")

#: One line per figure, as ``gravpy plot --help`` lists them.
FIGURE_HELP = {
    "field": "force density on the detector with arrows, for a d0 and bar angles (Fig. 1)",
    "spectrum": "harmonic amplitudes relative to the static value (Fig. 2a)",
    "distance": "n = 2, 4 amplitude and phase vs d0 for all configurations, with power-law fits (Fig. 2b/c)",
    "phasors": "per-bar modal forces and their sum in the complex plane (Fig. S5)",
    "prediction": "detector velocity and phase vs d0 with the model's 95 %% band, optional measured points (Fig. 4)",
    "g-estimate": "single G values, weighted mean and band from a measurement CSV (Fig. 5)",
    "test-mass-force": "a test mass's force on its sensing axis over one turn, and its harmonics (--setup: a test mass)",
    "yukawa": "the |alpha| of a Yukawa term the campaign excludes against its range, G free, with published limits from CSV",
}


def register(subparsers: Any, common: argparse.ArgumentParser) -> None:
    """Add ``plot`` and its figures (``gravpy plot NAME [options]``)."""
    plot = subparsers.add_parser(
        "plot", help="the paper's figures as PNG/PDF: " + ", ".join(FIGURE_HELP),
        description="Draw one of the paper's figures. --out FILE: .png, .pdf or .svg writes the "
        "figure (default: NAME.png), .csv or .json the numbers behind it.",
    )
    figures = plot.add_subparsers(dest="figure", metavar="NAME", required=True,
                                  parser_class=type(plot))

    def add(name: str, run: Callable[..., Any], description: str) -> argparse.ArgumentParser:
        p: argparse.ArgumentParser = figures.add_parser(
            name, parents=[common], help=FIGURE_HELP[name], description=description,
        )
        p.set_defaults(run=_runner(name, run), out_formats=IMAGE_FORMATS + DATA_FORMATS,
                       check_dependencies=_needs_matplotlib)
        return p

    f = add("field", _field, "The force density f = mu a on the detector axis (mu = M/L) for "
            "given rotor angles, with arrows in the xy plane, and its components along the "
            "detector with the mode shape (paper Fig. 1: d0 = 300 mm, both bars at 98 deg).")
    f.add_argument("--d0", type=float, default=0.3, metavar="M", help="distance, m (default: %(default)s)")
    f.add_argument("--bar-angle", type=float, action="append", metavar="DEG",
                   help="each rotor's angle from +x, deg (repeat once per rotor; default: 98 each)")
    f.add_argument("--static", action="store_true", help="the total force density, static pull included (default: the dynamic part)")
    f.add_argument("--points", type=int, default=41, metavar="N", help="points along the detector (default: %(default)s)")

    s = add("spectrum", _spectrum, "Harmonics 0..N of the modal force relative to the static value "
            "(paper Fig. 2a: opposite rotation, d0 = 300 mm).")
    s.add_argument("--d0", type=float, default=0.3, metavar="M", help="distance, m (default: %(default)s)")
    s.add_argument("--config", default="CCW-CW", metavar="NAME", help="configuration (default: %(default)s)")
    s.add_argument("--max-harmonic", type=int, default=16, metavar="N", help="highest harmonic (default: %(default)s)")
    s.add_argument("--log", action="store_true", help="logarithmic amplitude axis")

    d = add("distance", _distance, "The n = 2 and 4 harmonics over d0 for every configuration: "
            "amplitude scaled to the largest n = 2 value (Fig. 2b) with the power-law fits of "
            "Table 2, and the phase relative to same-direction rotation (Fig. 2c).")
    d.add_argument("--d0-min", type=float, default=0.300, metavar="M", help="smallest d0, m (default: %(default)s)")
    d.add_argument("--d0-max", type=float, default=0.600, metavar="M", help="largest d0, m (default: %(default)s)")
    d.add_argument("--d0-count", type=int, default=31, metavar="N", help="distances (default: %(default)s)")
    d.add_argument("--config", action="append", metavar="NAME", help="configuration (repeatable; default: all)")
    d.add_argument("--harmonic", type=int, action="append", metavar="N", help="harmonic (repeatable; default: 2 and 4)")
    d.add_argument("--method", choices=["nonlinear", "loglog"], default="nonlinear", help="power-law fit (default: %(default)s, as Table 2)")
    d.add_argument("--linear", action="store_true", help="linear amplitude axes (default: log-log)")

    p = add("phasors", _phasors, "Each bar's modal-force phasor and their sum, one panel per "
            "configuration (paper Fig. S5: n = 2, d0 = 300 mm).")
    p.add_argument("--d0", type=float, default=0.3, metavar="M", help="distance, m (default: %(default)s)")
    p.add_argument("--harmonic", type=int, default=2, metavar="N", help="harmonic (default: %(default)s)")
    p.add_argument("--config", action="append", metavar="NAME", help="configuration (repeatable; default: every one with all rotors turning)")

    r = add("prediction", _prediction, "Detector velocity amplitude and phase over d0 with the "
            "model's band from a Sobol QMC of Gamma and the SUs of Q, omega0 and G (paper "
            "Fig. 4), with measured points from a measurement CSV. The default 16 QMC samples "
            "take seconds; --samples 2048 is the paper's.")
    r.add_argument("--measurements", metavar="FILE", help="measurement CSV to overlay (gravpy estimate-g's format)")
    r.add_argument("--d0-min", type=float, metavar="M", help="smallest d0, m (default: the measurements', or 0.300)")
    r.add_argument("--d0-max", type=float, metavar="M", help="largest d0, m (default: the measurements', or 0.420)")
    r.add_argument("--config", action="append", metavar="NAME", help="configuration (repeatable; default: the two-bar ones)")
    r.add_argument("--harmonic", type=int, action="append", metavar="N", help="harmonic (repeatable; default: 2 and 4)")
    r.add_argument("--samples", type=int, default=16, metavar="N", help="QMC samples, a power of two (default: %(default)s)")
    r.add_argument("--seed", type=int, default=0, metavar="N", help="QMC seed (default: %(default)s)")
    r.add_argument("--k", type=bounded(0.0, 100.0, "a coverage factor"), default=1.96, metavar="K", help="coverage factor of the band (default: %(default)s)")

    g = add("g-estimate", _g_estimate, "G from each measurement (Eq. 2), their inverse-variance "
            "weighted mean and its band (paper Fig. 5). Without --measurements: a synthetic "
            "campaign made with G = CODATA 2018.")
    g.add_argument("--measurements", metavar="FILE", help="measurement CSV (default: a synthetic campaign)")
    g.add_argument("--synthetic", type=int, default=28, metavar="N", help="measurements of the synthetic campaign (default: %(default)s)")
    g.add_argument("--seed", type=int, default=0, metavar="N", help="seed of the synthetic campaign (default: %(default)s)")
    g.add_argument("--interpolation", choices=["local", "global", "exact"], default="local", help="Gamma at each d0 (default: %(default)s)")
    g.add_argument("--gamma-su", type=relative_uncertainty, default=0.0014, metavar="F", help="relative SU of |Gamma| (default: %(default)s)")
    g.add_argument("--k", type=bounded(0.0, 100.0, "a coverage factor"), default=1.96, metavar="K", help="coverage factor of the band (default: %(default)s)")
    t = add("test-mass-force", _needs_test_mass, "The force on a rigid test mass along its sensing "
            "axis x over one turn of the rotor (its varying part), and its harmonics along x, y, z "
            "with their error bars: a Newtonian calibrator's signal. --setup must be a test mass "
            "(e.g. examples/setups/ligo-ncal.toml).")
    t.set_defaults(run_test_mass=_runner("test-mass-force", _test_mass_force))
    t.add_argument("--d0", type=float, required=True, metavar="M", help="distance, m")
    t.add_argument("--config", metavar="NAME", help="configuration (default: all rotors CCW)")
    t.add_argument("--max-harmonic", type=int, default=8, metavar="N", help="highest harmonic (default: %(default)s)")
    yk = add("yukawa", _yukawa, "The |alpha| of a Yukawa term that the campaign excludes at each "
             "range lambda, G fitted from the same data (gravpy yukawa-reach), with limit curves "
             "from CSV files (columns range_m, alpha) beside it.")
    yk.add_argument("--overlay", action="append", default=[], metavar="FILE", help="a CSV of a limit curve to draw beside (repeatable)")
    yk.add_argument("--ranges", type=float, nargs=3, metavar=("MIN", "MAX", "COUNT"), help="lambda from MIN to MAX m, COUNT log-spaced (default: 1e-3 100 21)")


Computed = tuple[Any, dict[str, Any], dict[str, Any]]


def _yukawa(args: argparse.Namespace, setup: Setup, res: Resolution) -> Computed:
    from ..plots import yukawa_data

    ranges = log_ranges(args.ranges)
    d = yukawa_data(setup, overlay=args.overlay, ranges=ranges, resolution=res, threads=args.threads)
    best_range, best_alpha = d.reach.best()
    return d, {"best": {"range_m": best_range, "alpha": best_alpha}}, {}


def _needs_test_mass(args: argparse.Namespace, setup: Setup, res: Resolution) -> Computed:
    raise InvalidValueError("plot test-mass-force needs --setup FILE with [detector] kind = \"test-mass\" "
                            "(e.g. examples/setups/ligo-ncal.toml)")


def _test_mass_force(args: argparse.Namespace, setup: Any, res: Resolution) -> Computed:
    from ..plots import test_mass_force_data

    d = test_mass_force_data(setup, args.d0, args.config, max_harmonic=args.max_harmonic,
                             resolution=res, threads=args.threads)
    return d, {"d0": d.d0, "config": d.config, "unit": "N"}, {}


def _needs_matplotlib(args: argparse.Namespace) -> None:
    """Before any work: a figure (the default output) needs matplotlib; --out .csv/.json not."""
    if args.out and Path(args.out).suffix.lower() not in IMAGE_FORMATS:
        return
    require("matplotlib", extra="plot", what="figures")


def _runner(name: str, compute: Callable[..., Computed]) -> Callable[..., dict[str, Any]]:
    """The command's run function: compute the data, then draw it or leave it to ``--out``."""

    def run(args: argparse.Namespace, setup: Setup, res: Resolution, progress: bool) -> dict[str, Any]:
        from .. import plots

        data, summary, options = compute(args, setup, res)
        out = Path(args.out) if args.out else Path(f"{name}.png")
        written = None
        if out.suffix.lower() in IMAGE_FORMATS:
            fig = plots.FIGURES[name][1](data=data, **options)
            try:
                written = str(plots.save_figure(fig, out))
            except ValueError as e:
                raise with_context(e, "--out", InvalidValueError) from None
            if not args.json:
                print(f"wrote {written}: {FIGURE_HELP[name].replace('%%', '%')}")
        return {"figure": name, "file": written, **summary, "rows": data.records()}

    return run


def _field(args: argparse.Namespace, setup: Setup, res: Resolution) -> Computed:
    from ..plots import field_data

    d = field_data(setup, args.d0, args.bar_angle, points=args.points, dynamic=not args.static,
                   resolution=res, threads=args.threads)
    return d, {"d0": d.d0, "angles_deg": list(d.angles_deg), "dynamic": d.dynamic,
               "unit": "N/m", "linear_density": d.linear_density}, {}


def _spectrum(args: argparse.Namespace, setup: Setup, res: Resolution) -> Computed:
    from ..plots import spectrum_data

    d = spectrum_data(setup, args.d0, args.config, max_harmonic=args.max_harmonic, resolution=res,
                      threads=args.threads)
    return d, {"d0": d.d0, "config": d.config}, {"log": args.log}


def _distance(args: argparse.Namespace, setup: Setup, res: Resolution) -> Computed:
    from ..plots import distance_data

    if not 3 <= args.d0_count <= MAX_D0_COUNT:
        raise OutOfRangeError(f"--d0-count = {args.d0_count} is not allowed: it must be from 3 to {MAX_D0_COUNT}")
    d0 = np.round(np.linspace(args.d0_min, args.d0_max, args.d0_count), 12)
    d = distance_data(setup, d0, configs=args.config, harmonics=args.harmonic or [2, 4],
                      method=args.method, resolution=res, threads=args.threads)
    fits = [{"config": c, "harmonic": n, "exponent": d.fits[i][j].exponent,
             "gamma": d.fits[i][j].gamma, "r2": d.fits[i][j].r2}
            for i, c in enumerate(d.configs) for j, n in enumerate(d.harmonics)]
    ref_c, ref_n, ref_d = d.reference
    return d, {"method": d.method, "reference": {"config": ref_c, "harmonic": ref_n, "d0": ref_d,
                                                 "gamma_abs": d.reference_gamma},
               "phase_reference": list(d.phase_reference), "fits": fits}, {"log": not args.linear}


def _phasors(args: argparse.Namespace, setup: Setup, res: Resolution) -> Computed:
    from ..plots import phasor_data

    d = phasor_data(setup, args.d0, args.harmonic, configs=args.config, resolution=res,
                    threads=args.threads)
    return d, {"d0": d.d0, "harmonic": d.harmonic, "unit": "N"}, {}


def _prediction(args: argparse.Namespace, setup: Setup, res: Resolution) -> Computed:
    from ..plots import prediction_data

    d0 = None
    if args.d0_min is not None or args.d0_max is not None:
        lo = args.d0_min if args.d0_min is not None else 0.300
        hi = args.d0_max if args.d0_max is not None else 0.420
        if not hi > lo:
            raise OutOfRangeError(f"--d0-max = {hi} is not allowed: it must be above --d0-min = {lo}")
        d0 = np.round(np.linspace(lo, hi, max(int(round((hi - lo) / 0.005)) + 1, 3)), 12)
    d = prediction_data(setup, d0, configs=args.config, harmonics=args.harmonic or [2, 4],
                        measurements=args.measurements, samples=args.samples, seed=args.seed,
                        k=args.k, resolution=res, threads=args.threads)
    return d, {"k": d.k, "samples": d.samples, "qmc_d0": d.qmc_d0.tolist(),
               "measurements": args.measurements}, {}


def _g_estimate(args: argparse.Namespace, setup: Setup, res: Resolution) -> Computed:
    from ..plots import g_estimate_data

    d = g_estimate_data(args.measurements, setup, synthetic=args.synthetic, seed=args.seed,
                        interpolation=args.interpolation, gamma_rel_su=args.gamma_su, k=args.k,
                        resolution=res, threads=args.threads)
    summary = {k: v for k, v in d.estimate.to_dict().items() if k != "measurements"}
    return d, {"source": d.source, **summary}, {}
