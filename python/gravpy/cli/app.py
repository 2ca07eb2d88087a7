"""The ``gravpy`` command: the parser, the options every command shares, and running a
command (its errors as one line, its results to ``--json`` and ``--out``).

User errors (bad setup file, bad option, a bar that would hit the detector) print one line on
stderr and exit with status 2; Ctrl-C exits with 130. Neither prints a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import shlex
import sys
import warnings
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn, Optional, Sequence, Union

from .._engine.limits import MAX_D0_COUNT, forcing
from .._engine.resolution import AxisRule, Resolution
from .._engine.setups import Setup, paper_setup

if TYPE_CHECKING:
    from .._engine.test_masses import TestMassSetup
from .._gravpy import __version__
from .._optional import check
from ..io.files import same_file_as
from ..io.results import NETCDF_FORMATS, RESULT_FORMATS, json_safe, provenance, write_netcdf, write_results
from .output import configure_streams, one_line, short_numbers
from .values import non_empty, yukawa_term
from .processes import (
    INTERRUPTED,
    INTERRUPTED_STATUS,
    install_sigterm_handler,
    restore_sigterm_handler,
)
from ..errors import InvalidValueError

__all__ = ["main", "build_parser"]

#: Each command module defines ``register(subparsers, common)``, which adds its sub-parsers
#: with ``parents=[common]`` and ``set_defaults(run=fn)``, where
#: ``fn(args, setup, resolution, progress) -> dict`` prints the human-readable output (when
#: ``args.json`` is false) and returns what ``--json`` writes. ``--out FILE.json`` writes the
#: same to a file and ``--out FILE.csv`` its first table (see :func:`gravpy.io.write_results`); a
#: command that writes other files itself (an image, a TOML file) lists the suffixes it
#: accepts with ``set_defaults(out_formats=(...))``. A command whose result converts to an
#: ``xarray.Dataset`` also accepts ``--out FILE.nc`` (``RESULT_FORMATS + NETCDF_FORMATS``) and
#: stores that result as ``args.labelled_result``, which is written as NetCDF. They are
#: registered in this order, which is the order of ``gravpy --help``, and each is listed with
#: the commands it registers (a test checks the lists): a command's run imports and registers
#: its own module only, which saves building 18 parsers and importing what they need.
_COMMAND_MODULES: dict[str, tuple[str, ...]] = {
    "forces": ("table2", "force", "spectrum"),
    "analysis": ("uncertainty", "budget", "fit-sdof", "estimate-g"),
    "convergence": ("convergence",),
    "dynamics": ("jitter", "modes", "energy"),
    "plots": ("plot",),
    "setups": ("setup",),
    "yukawa": ("yukawa-reach",),
}


class _Parser(argparse.ArgumentParser):
    """argparse that reports a usage error as one line and exit status 2."""

    def error(self, message: str) -> NoReturn:
        # "gravpy: error:" as every other error; the sub-command's --help is named.
        self.exit(2, f"gravpy: error: {one_line(message)} (see {self.prog} --help)\n")


def _common_options() -> _Parser:
    common = _Parser(add_help=False)
    common.add_argument("--setup", metavar="FILE", help="TOML setup file (default: the paper's setup)")
    common.add_argument("--json", action="store_true", help="machine-readable output on stdout")
    common.add_argument(
        "--out", metavar="FILE", type=non_empty("a file name"),
        help="also write the results to FILE: .json (what --json prints), .csv (the table, "
        "with a commented header recording the gravpy version, command, setup and resolution) "
        "or, for force, table2, convergence, uncertainty and estimate-g, .nc (NetCDF of the "
        "labelled result with the same record; needs xarray)",
    )
    res = common.add_argument_group("resolution")
    res.add_argument(
        "--resolution",
        choices=["default", "paper"],
        default="default",
        help="base resolution: converged default, or the paper's 396 bar elements (default: %(default)s)",
    )
    res.add_argument("--model", choices=["1d", "3d"], help="detector model (default: 3d)")
    res.add_argument("--bar-model", choices=["points", "prism", "rod"], help="bars as point masses, exact prisms or thin rods (default: points)")
    res.add_argument("--bar-cells", type=int, metavar="N", help="cells along each bar")
    res.add_argument("--bar-order", type=int, metavar="N", help="Gauss-Legendre points per bar cell")
    res.add_argument("--bar-cross", type=int, metavar="N", help="Gauss-Legendre points across a bar's width and height")
    res.add_argument("--detector-cells", type=int, metavar="N", help="cells along the detector")
    res.add_argument("--detector-order", type=int, metavar="N", help="Gauss-Legendre points per detector cell")
    res.add_argument("--detector-cross", type=int, metavar="N", help="Gauss-Legendre points across the detector's width and height")
    res.add_argument("--angles", type=int, metavar="N", help="angle samples per turn (default: 64)")
    common.add_argument(
        "--yukawa", type=yukawa_term, metavar="ALPHA,RANGE",
        help="add a Yukawa term to Newton's law, V = -G m1 m2 / r (1 + ALPHA e^(-r/RANGE)), RANGE in m "
        "(replaces the setup's own [yukawa] table; default: the setup's, else pure Newton)",
    )
    common.add_argument("--threads", type=int, metavar="N", help="worker threads (default: all cores)")
    common.add_argument("--no-progress", action="store_true", help="no progress bar")
    common.add_argument(
        "--force", action="store_true",
        help="compute even when the cost estimate is over the budget (see 'Limits' in docs/guide.md); "
        "for setup, also replace an existing --out file",
    )
    return common


def build_parser(command: Optional[str] = None) -> argparse.ArgumentParser:
    """The argument parser of the ``gravpy`` command; with ``command``, of that command alone
    (a name that is no command gives the whole parser)."""
    parser = _Parser(
        prog="gravpy",
        description="Dynamic Newtonian gravity between rotating bars and a resonant beam detector.",
    )
    parser.add_argument("--version", action="version", version=f"gravpy {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    common = _common_options()
    modules = [m for m, commands in _COMMAND_MODULES.items() if command in commands]
    for name in modules or _COMMAND_MODULES:
        importlib.import_module(f"{__package__}.{name}").register(sub, common)
    return parser


def _setup(args: argparse.Namespace) -> Union[Setup, "TestMassSetup"]:
    if not args.setup:
        return paper_setup()
    # Imported here: the setup-file reader (its schema, its tables) is not needed otherwise.
    from ..io.setup_file import load_setup

    return load_setup(args.setup)


def _resolution(args: argparse.Namespace) -> Resolution:
    r = Resolution.paper() if args.resolution == "paper" else Resolution.default()
    changes: dict[str, Any] = {}
    if args.model:
        changes["model"] = args.model
    if args.bar_model:
        changes["bar_model"] = args.bar_model
    if args.angles is not None:
        changes["angles"] = args.angles
    for part in ("bar", "detector"):  # --bar-cells/-order/-cross, --detector-cells/-order/-cross
        cells, order, cross = (getattr(args, f"{part}_{o}") for o in ("cells", "order", "cross"))
        if cells is not None or order is not None:
            along: AxisRule = getattr(r, f"{part}_length")
            changes[f"{part}_length"] = AxisRule(cells if cells is not None else along.cells,
                                                 order if order is not None else along.order)
        if cross is not None:
            changes[f"{part}_width"] = changes[f"{part}_height"] = AxisRule(1, cross)
    return r.replace(**changes) if changes else r


def _check_out(args: argparse.Namespace) -> None:
    """Fail before any computation when ``--out`` cannot be written."""
    if getattr(args, "out", None) is None:
        return
    p = Path(args.out)
    allowed = tuple(getattr(args, "out_formats", RESULT_FORMATS))
    if p.suffix.lower() not in allowed:
        raise InvalidValueError(
            f"--out {args.out}: the file must end in {', '.join(allowed[:-1])} or {allowed[-1]} "
            f"for `{args.command}`"
        )
    if not p.parent.is_dir():
        raise InvalidValueError(f"--out {args.out}: the directory {str(p.parent)!r} does not exist")
    if p.is_dir():
        raise InvalidValueError(f"--out {args.out}: is a folder, not a file")
    if p.suffix.lower() in NETCDF_FORMATS:
        check("xarray", extra="xarray", what="NetCDF output", verb="needs")
    # Every file the command reads (a setup, a sweep or measurement CSV, ...) is an option or
    # argument naming an existing file; writing over one would destroy the user's data.
    inputs = [v for k, vs in vars(args).items() if k != "out"
              for v in (vs if isinstance(vs, list) else [vs])
              if isinstance(v, str) and os.path.isfile(v)]
    same = same_file_as(p, inputs)
    if same is not None:
        raise InvalidValueError(f"--out {args.out}: is the input {same}; write the results to another file")


def _error(message: object) -> int:
    print(f"gravpy: error: {one_line(short_numbers(str(message)))}", file=sys.stderr)
    return 2


def _print_warnings(caught: list[warnings.WarningMessage]) -> None:
    seen: set[str] = set()
    for w in caught:
        if issubclass(w.category, RuntimeWarning) and "encountered in" in str(w.message):
            continue  # numpy's floating-point noise: results are checked for finiteness
        text = one_line(short_numbers(str(w.message)))
        if text not in seen:
            seen.add(text)
            print(f"gravpy: warning: {text}", file=sys.stderr)


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Run the CLI; returns the exit status."""
    configure_streams()
    previous = install_sigterm_handler()
    try:
        return _main(argv)
    except KeyboardInterrupt:  # while the parser is built or the arguments are parsed
        print(INTERRUPTED, file=sys.stderr)
        return INTERRUPTED_STATUS
    finally:
        restore_sigterm_handler(previous)


def _main(argv: Optional[Sequence[str]]) -> int:
    # argparse's parsing is quadratic in the number of options: count the repeatable
    # distances before it does (the cap is checked again while parsing).
    given = sys.argv[1:] if argv is None else list(argv)
    repeated = sum(1 for a in given if a == "--d0" or a.startswith("--d0="))
    if repeated > MAX_D0_COUNT:
        return _error(f"--d0 is given {repeated} times: more than {MAX_D0_COUNT} distances, the cap")
    # The first argument names the command (the top level has no option that takes a value).
    parser = build_parser(given[0] if given else None)
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help(sys.stderr)
        return 2
    if sys.stdout is None:  # started with stdout closed (`gravpy ... >&-`)
        return _error("cannot write to stdout: it is closed")
    # Warnings (a numerical error above tolerance, numpy's on the way to a failed fit) are
    # held back: after a result they follow it as one plain line each; after an error only
    # the error line is printed.
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("default")
        status = _run(args, argv)
    if status == 0:
        _print_warnings(caught)
    return status


def _run(args: argparse.Namespace, argv: Optional[Sequence[str]]) -> int:
    try:
        _check_out(args)
        check_dependencies = getattr(args, "check_dependencies", None)
        if check_dependencies is not None:
            check_dependencies(args)
        setup = _setup(args)
        if getattr(args, "yukawa", None) is not None:
            import dataclasses

            from .._engine.setups import Yukawa

            setup = dataclasses.replace(setup, yukawa=Yukawa(*args.yukawa))
        run = args.run
        # Anything but a beam's Setup is a test mass's (imported only then: `gravpy table2`
        # runs without numpy).
        if not isinstance(setup, Setup):
            from .test_mass import test_mass_resolution

            run = getattr(args, "run_test_mass", None)
            if run is None:
                raise InvalidValueError(
                    f"--setup {args.setup} is a test mass: `gravpy {args.command}` takes a beam's "
                    "setup (force, spectrum, setup and plot test-mass-force take a test mass)"
                )
            res = test_mass_resolution(args)
        else:
            res = _resolution(args)
        progress = not args.json and not args.no_progress and sys.stderr.isatty()
        with forcing(args.force):
            out = run(args, setup, res, progress)
        if args.json:
            out["meta"] = provenance(setup, res)
            # Strict JSON: NaN and infinities as null, the same as --out FILE.json.
            json.dump(json_safe(out), sys.stdout, indent=2, allow_nan=False)
            sys.stdout.write("\n")
            sys.stdout.flush()
        suffix = Path(args.out).suffix.lower() if getattr(args, "out", None) is not None else ""
        command = "gravpy " + " ".join(shlex.quote(a) for a in (sys.argv[1:] if argv is None else argv))
        if suffix in RESULT_FORMATS:
            write_results(args.out, out, {**provenance(setup, res), "command": command}, what="--out")
        elif suffix in NETCDF_FORMATS:
            write_netcdf(args.out, args.labelled_result.to_xarray(), command=command, what="--out")
    except KeyboardInterrupt:
        print(INTERRUPTED, file=sys.stderr)
        return INTERRUPTED_STATUS
    except BrokenPipeError:
        # The reader (e.g. `head`) went away: stop quietly, as Unix tools do.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
    except (ValueError, OSError, ImportError, OverflowError) as e:
        # User errors; files that cannot be written, a scheduler that cannot be reached, a
        # missing optional dependency (its message is the install hint), ...
        return _error(e)
    except MemoryError:
        return _error("out of memory: ask for fewer samples, distances or nodes")
    return 0
