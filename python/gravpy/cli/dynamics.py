"""CLI commands of the detector dynamics: ``jitter``, ``modes`` and ``energy`` (registered by
:func:`gravpy.cli.build_parser`)."""

from __future__ import annotations

import argparse
import math
from typing import Any, Optional

from ..analysis.dynamics.modes import MODE_NAMES, PAPER_PENDULUM_FREQUENCY, higher_modes
from .._engine.resolution import Resolution
from .._engine.setups import Setup
from ..errors import InvalidValueError

__all__ = ["register"]


def _assignment(text: str) -> tuple[str, float]:
    """``NAME=VALUE`` for --frequency and --q."""
    name, sep, value = text.partition("=")
    if not sep or name not in MODE_NAMES:
        raise argparse.ArgumentTypeError(
            f"{text!r} is not NAME=VALUE with NAME one of {', '.join(MODE_NAMES)}"
        )
    try:
        return name, float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: {value!r} is not a number") from None


def register(subparsers: Any, common: argparse.ArgumentParser) -> None:
    """Add the ``jitter``, ``modes`` and ``energy`` commands."""
    j = subparsers.add_parser(
        "jitter", parents=[common],
        help="phase jitter: detector low-pass cut-off and a simulation of the detector under phase noise",
        description="The detector passes excitation phase noise through a first-order low-pass of "
        "cut-off omega0/(2Q) (paper Sec. 'Dynamic influence of phase jitter'). Simulates the detector "
        "driven by F0 cos(omega0 t + J_p(t)) by exact envelope integration and reports the relative "
        "amplitude deviation (largest after the transient) and the RMS phase deviation.",
    )
    j.set_defaults(run=_run_jitter)
    j.add_argument("--rms-deg", type=float, default=0.03, metavar="X", help="RMS of the excitation phase J_p, deg (default: %(default)s)")
    j.add_argument("--noise", choices=["white", "lowpass", "randomwalk", "sine"], default="white", help="phase noise kind (default: %(default)s)")
    j.add_argument("--correlation-time", type=float, metavar="S", help="correlation time (lowpass) or time scale (randomwalk), s")
    j.add_argument("--modulation-frequency", type=float, metavar="HZ", help="frequency of the sine modulation, Hz")
    j.add_argument("--harmonic", type=int, default=1, metavar="N", help="treat --rms-deg as the bars' angle jitter, which harmonic N carries N-fold (default: 1, J_p itself)")
    j.add_argument("--quality-factor", type=float, metavar="Q", help="Q instead of the setup's")
    j.add_argument("--step", type=float, metavar="S", help="noise sample-and-hold step, s (default: one excitation period)")
    j.add_argument("--settle", type=float, metavar="S", help="time before the statistics, s (default: 5 tau)")
    j.add_argument("--duration", type=float, metavar="S", help="time of the statistics, s (default: 50 tau)")
    j.add_argument("--seed", type=int, default=0, metavar="N", help="noise seed (default: %(default)s)")

    m = subparsers.add_parser(
        "modes", parents=[common],
        help="higher modes and suspension: each mode at the lasers and the error in the extracted bending amplitude",
        description="Modal superposition of bending1..3, translation and rotation on two springs at "
        "the nodes of mode 1 (paper App. B) at the excitation frequency, with the gravitational modal "
        "forces at d0. Reports each mode's response at the three lasers and the error of the bending "
        "amplitude extracted by the paper's three-point combination. The laser positions are not in "
        "the paper: the default 0, L/2, L reproduces its 0.58 uncertainty factor.",
    )
    m.set_defaults(run=_run_modes)
    m.add_argument("--d0", type=float, required=True, metavar="M", help="distance, m")
    m.add_argument("--config", default="CW-CCW", metavar="NAME", help="configuration (default: %(default)s)")
    m.add_argument("--harmonic", type=int, default=2, metavar="N", help="harmonic n (default: %(default)s)")
    m.add_argument("--laser", type=float, action="append", metavar="X", help="laser position, m (give it 3 times; default: 0, L/2, L)")
    m.add_argument("--frequency", type=_assignment, action="append", metavar="MODE=HZ", help="frequency of a bending mode on the springs, e.g. bending2=42.65 (repeatable)")
    m.add_argument("--q", type=_assignment, action="append", metavar="MODE=Q", help="Q of a mode, e.g. bending2=381 (repeatable; default: setup Q, 381, 5150, 2900, 2900)")
    m.add_argument("--pendulum-frequency", type=float, default=PAPER_PENDULUM_FREQUENCY, metavar="HZ", help="translational pendulum frequency, Hz (default: %(default)s)")

    e = subparsers.add_parser(
        "energy", parents=[common],
        help="energy flow: gravitational power into the detector vs gravitational-wave power (Sec. 3, App. C)",
        description="P = Q |F_n|^2 / (2 m* omega0) delivered to the detector at steady state, the "
        "gravitational-wave luminosity 32/5 G/c^5 Omega^6 I_z^2 of one rotor, and their ratio.",
    )
    e.set_defaults(run=_run_energy)
    e.add_argument("--d0", type=float, required=True, metavar="M", help="distance, m")
    e.add_argument("--harmonic", type=int, default=2, metavar="N", help="harmonic n (default: %(default)s)")
    e.add_argument("--config", default="CW-CCW", metavar="NAME", help="configuration (default: %(default)s)")


def _run_jitter(args: argparse.Namespace, setup: Setup, res: Resolution, progress: bool) -> dict[str, Any]:
    from ..analysis.dynamics.jitter import simulate_jitter  # on use: keeps the CLI start-up light

    r = simulate_jitter(
        setup,
        rms_deg=args.rms_deg,
        noise=args.noise,
        correlation_time=args.correlation_time,
        modulation_frequency=args.modulation_frequency,
        harmonic=args.harmonic,
        quality_factor=args.quality_factor,
        step=args.step,
        settle=args.settle,
        duration=args.duration,
        seed=args.seed,
    )
    out = r.to_dict()
    if not args.json:
        print(f"Phase jitter: {args.noise} noise, {math.degrees(r.rms):.4g} deg RMS, Q = {r.quality_factor:.6g}")
        print(f"  cut-off omega0/(2Q)        {r.cutoff_frequency * 1e3:.4f} mHz")
        print(f"  time constant 2Q/omega0    {r.time_constant:.1f} s ({r.time_constant / 60:.2f} min)")
        print(f"  amplitude deviation (max)  {r.amplitude_deviation_max:.3e}   "
              f"(mean {r.amplitude_deviation_mean:.3e}, theory {_fmt(out['theory_amplitude_deviation_rel'])})")
        print(f"  phase deviation (RMS)      {out['phase_deviation_deg']:.3e} deg "
              f"(max {out['phase_deviation_deg_max']:.3e}, theory {_fmt(out['theory_phase_deviation_deg'])})")
        print(f"  simulated {r.simulated_hours:.2f} h in {r.steps} steps of {r.step:.4g} s, "
              f"{r.wall_time:.3f} s wall time")
    return out


def _fmt(v: Optional[float]) -> str:
    return "n/a" if v is None else f"{v:.3e}"


def _run_modes(args: argparse.Namespace, setup: Setup, res: Resolution, progress: bool) -> dict[str, Any]:
    if args.laser is not None and len(args.laser) != 3:
        raise InvalidValueError(f"--laser was given {len(args.laser)} times: give it exactly 3 times (m)")
    r = higher_modes(
        setup,
        args.d0,
        config=args.config,
        harmonic=args.harmonic,
        quality_factors=dict(args.q or []),
        frequencies=dict(args.frequency or []),
        pendulum_frequency=args.pendulum_frequency,
        laser_positions=args.laser,
        resolution=res,
        threads=args.threads,
    )
    out = r.to_dict()
    if not args.json:
        lasers = ", ".join(f"{x:.3f}" for x in r.laser_positions)
        print(f"Modes at {r.omega / (2 * math.pi):.6f} Hz, {args.config}, n = {args.harmonic}, d0 = {args.d0} m; "
              f"lasers at x = {lasers} m")
        print(f"{'mode':<12} {'f (Hz)':>11} {'Q':>8} {'|F| (N)':>10} {'|q| (m)':>10} "
              f"{'|v| at lasers (m/s)':>32} {'share of A_b':>12}")
        for mode in r.modes:
            v = "  ".join(f"{abs(z):9.3e}" for z in mode.laser_velocity)
            print(f"{mode.name:<12} {mode.frequency:11.4f} {mode.quality_factor:8.0f} {abs(mode.force):10.3e} "
                  f"{abs(mode.amplitude):10.3e} {v:>32} {abs(mode.contribution):12.3e}")
        print(f"error of the extracted bending amplitude: {abs(r.bending_error):.3e} "
              f"(all Q = Q1: {abs(r.bending_error_equal_damping):.3e})")
        print(f"spring stiffness {r.spring_stiffness:.4f} N/m each; laser uncertainty factor "
              f"{r.laser_uncertainty_factor:.3f}")
    return out


def _run_energy(args: argparse.Namespace, setup: Setup, res: Resolution, progress: bool) -> dict[str, Any]:
    from ..analysis.dynamics.energy import energy_flow  # on use: keeps the CLI start-up light

    r = energy_flow(setup, args.d0, config=args.config, harmonic=args.harmonic, resolution=res, threads=args.threads)
    out = r.to_dict()
    if not args.json:
        print(f"Energy flow, {args.config}, n = {args.harmonic}, d0 = {args.d0} m")
        print(f"  power into the detector      {r.power:.4e} W")
        print(f"  GW power of one rotor        {r.gw_power:.4e} W")
        if r.gw_power_coherent is not None:
            print(f"  GW power, all rotors         {r.gw_power_coherent:.4e} W")
        print(f"  ratio                        {r.ratio:.3e}")
    return out
