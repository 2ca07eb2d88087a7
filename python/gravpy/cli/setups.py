"""``gravpy setup``: check a setup and show what follows from it, or write it as a commented
TOML template (``--dump``), registered by :func:`gravpy.cli.build_parser`."""

from __future__ import annotations

import argparse
import math
import os
from pathlib import Path
from typing import Any

from .._engine.resolution import Resolution
from .._engine.setups import Setup, paper_setup
from ..io.files import write_text
from ..io.setup_file import setup_template
from ..errors import OutputFileError

__all__ = ["register"]


def register(subparsers: Any, common: argparse.ArgumentParser) -> None:
    """Add the ``setup`` command."""
    p = subparsers.add_parser(
        "setup", parents=[common],
        help="check a setup and show its derived quantities; --dump writes it as a commented TOML template",
        description="Without --dump: validate the setup (--setup FILE, default the paper's) and "
        "print its detector's resonance, modal mass and time constant, each rotor's smallest "
        "distance and the configurations. With --dump: print the setup as a commented TOML "
        "file, every key with its unit and meaning, to start your own from (--out FILE.toml "
        "writes it to a file; an existing file is replaced only with --force).",
    )
    p.add_argument("--dump", action="store_true", help="print the setup as a commented TOML template")
    p.set_defaults(run=_run, run_test_mass=_run_test_mass, out_formats=(".toml", ".json"))


def _run_test_mass(args: argparse.Namespace, setup: Any, res: Resolution, progress: bool) -> dict[str, Any]:
    from .test_mass import run_setup

    return run_setup(args, setup, res, progress)


def _properties(s: Setup) -> dict[str, Any]:
    omega0 = s.angular_frequency
    return {
        "resonance_frequency_hz": omega0 / (2 * math.pi),
        "angular_frequency": omega0,
        "modal_mass": s.modal_mass,
        "time_constant": s.time_constant,
        "min_distances": s.min_distances(),
        "configurations": s.configuration_names(),
    }


def _run(args: argparse.Namespace, setup: Setup, res: Resolution, progress: bool) -> dict[str, Any]:
    # A setup file is written to be edited: a second --dump must not silently replace the
    # edited one (the results other commands write to --out are theirs to replace).
    if args.out is not None and os.path.lexists(args.out) and not args.force:
        raise OutputFileError(f"--out {args.out}: the file exists; pass --force to overwrite it")
    to_file = args.out is not None and Path(args.out).suffix.lower() == ".toml"
    out: dict[str, Any] = {"setup": setup.to_dict(), "properties": _properties(setup)}
    if args.dump or to_file:
        text = setup_template(setup)
        out["toml"] = text
        if to_file:
            write_text(args.out, text)
            if not args.json:
                print(f"wrote {args.out}: edit it, then run any command with --setup {args.out}")
        elif not args.json:
            print(text, end="")
        return out
    if not args.json:
        props = out["properties"]
        d = setup.detector
        if not args.setup:
            print("The paper's setup (Table S1, Sec. 3): valid")
        else:
            same = " (the same as the paper's)" if setup == paper_setup() else ""
            print(f"Setup {args.setup}{same}: valid")
        print(f"detector: {1e3 * d.length:g} x {1e3 * d.width:g} x {1e3 * d.height:g} mm, "
              f"{1e3 * d.mass:g} g, Q = {d.quality_factor:g}")
        print(f"  first bending resonance f0 = {props['resonance_frequency_hz']:.6f} Hz"
              f"{' (measured)' if d.resonance_frequency is not None else ' (from the stiffness)'}, "
              f"modal mass m* = {1e3 * props['modal_mass']:.4g} g, "
              f"time constant tau = 2Q/omega0 = {props['time_constant'] / 60:.2f} min")
        for k, bar in enumerate(setup.bars):
            print(f"bar {k + 1}: {1e3 * bar.length:g} x {1e3 * bar.width:g} x {1e3 * bar.height:g} mm, "
                  f"{1e3 * bar.mass:g} g, centre x = {1e3 * bar.x:g} mm; "
                  f"clears the detector from d0 = {1e3 * props['min_distances'][k]:.1f} mm")
        for k, body in enumerate(setup.bodies):
            i = len(setup.bars) + k
            print(f"rotor {i + 1}: {type(body).__name__.lower()} at x = {1e3 * body.x:g} mm; "
                  f"clears the detector from d0 = {1e3 * props['min_distances'][i]:.1f} mm")
        print(f"configurations: {', '.join(props['configurations'])}")
        print("(gravpy setup --dump writes this setup as a commented TOML template)")
    return out
