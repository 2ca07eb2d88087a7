"""The commands that take a test-mass setup (``[detector] kind = "test-mass"``): ``force``,
``spectrum`` and ``setup`` on a rigid test mass, and its resolution from the common options.

Each command's parser names its test-mass runner (``run_test_mass``); :mod:`gravpy.cli.app`
calls it when ``--setup`` is a test mass, and refuses the file for a command without one.
"""

from __future__ import annotations

import argparse
from typing import Any

from .._engine.resolution import AxisRule, Resolution
from .._engine.test_masses import TestMassResult, TestMassSetup
from ..errors import InvalidValueError, OutOfRangeError

__all__ = ["test_mass_resolution", "run_force", "run_spectrum", "run_setup", "run_uncertainty", "AXES"]

#: The sensing axis first: x is the test mass's axis (a mirror's optical axis).
AXES = ("x", "y", "z")


def test_mass_resolution(args: argparse.Namespace) -> Resolution:
    """The test mass's default resolution with the command's options applied: ``--angles``,
    ``--detector-order`` (Gauss points along the axis), ``--detector-cells`` and
    ``--detector-cross`` (points across it); the bar and beam-model options are refused."""
    for option in ("model", "bar_model", "bar_cells", "bar_order", "bar_cross"):
        if getattr(args, option, None) is not None:
            flag = "--" + option.replace("_", "-")
            raise InvalidValueError(f"{flag} applies to a beam's setup, not to the test mass of {args.setup}")
    if getattr(args, "resolution", "default") == "paper":
        raise InvalidValueError(f"--resolution paper is the two-bar paper's; the test mass of {args.setup} has its own default")
    r = Resolution.test_mass()
    changes: dict[str, Any] = {}
    if args.angles is not None:
        changes["angles"] = args.angles
    cells, order, cross = args.detector_cells, args.detector_order, args.detector_cross
    if cells is not None or order is not None:
        along = r.detector_length
        changes["detector_length"] = AxisRule(cells if cells is not None else along.cells,
                                              order if order is not None else along.order)
    if cross is not None:
        changes["detector_width"] = changes["detector_height"] = AxisRule(1, cross)
    return r.replace(**changes) if changes else r


def _vector(values: Any) -> str:
    return " ".join(f"{v:11.4e}" for v in values)


def _sweep(args: argparse.Namespace, setup: TestMassSetup, res: Resolution, harmonics: list[int]) -> TestMassResult:
    from .._engine.sweep import sweep

    configs = args.config if isinstance(args.config, list) else ([args.config] if args.config else None)
    return sweep(setup, args.d0, configs=configs, harmonics=harmonics, resolution=res,
                 threads=args.threads, force=args.force)


def run_force(args: argparse.Namespace, setup: TestMassSetup, res: Resolution, progress: bool) -> dict[str, Any]:
    """``gravpy force`` on a test mass: per configuration, harmonic and d0, the force and the
    torque (amplitude 2 |c_n|, phase, error bar) along x, y, z, and with ``--rotor-frequency``
    the suspended test mass's displacement, angle and (with ``--arm-length``) strain."""
    if args.mode != "bending1" or args.error_estimate:
        raise InvalidValueError("--mode and --error-estimate apply to a beam; a test mass reports all six motions with their error bars")
    if args.rotor_frequency is None and (args.arm_length is not None or args.pendulum_frequency != 0.0
                                         or args.pendulum_q != float("inf")):
        raise InvalidValueError("--pendulum-frequency, --pendulum-q and --arm-length need --rotor-frequency "
                                "(the response is at n f_rot)")
    result = _sweep(args, setup, res, args.harmonic or [2, 3])
    args.labelled_result = None
    records = result.records()
    if args.rotor_frequency is not None:
        response = result.response(args.rotor_frequency, pendulum_frequency=args.pendulum_frequency,
                                   quality_factor=args.pendulum_q, arm_length=args.arm_length)
        i = 0
        for ci in range(len(result.configs)):
            for hi in range(len(result.harmonics)):
                for di in range(len(result.d0)):
                    row = records[i]
                    row["displacement_amplitude"] = [float(2 * abs(v)) for v in response.displacement[ci, hi, di]]
                    row["angle_amplitude"] = [float(2 * abs(v)) for v in response.angle[ci, hi, di]]
                    if response.strain is not None:
                        row["strain_amplitude"] = float(2 * abs(response.strain[ci, hi, di]))
                    i += 1
    if not args.json:
        print(f"{'config':<7} {'n':>2} {'d0 (m)':>9}  {'':<8} {'x':>11} {'y':>11} {'z':>11}")
        for r in records:
            head = f"{r['config']:<7} {r['harmonic']:>2} {r['d0']:9.5f}"
            print(f"{head}  |F| (N)  {_vector(r['force']['amplitude'])}")
            blank = " " * len(head)
            if "amplitude_error" in r["force"]:
                print(f"{blank}  +/- (N)  {_vector(r['force']['amplitude_error'])}")
            print(f"{blank}  phase    " + " ".join(f"{p:10.2f}°" for p in r['force']['phase_deg']))
            print(f"{blank}  |τ| (Nm) {_vector(r['torque']['amplitude'])}")
            if "displacement_amplitude" in r:
                print(f"{blank}  |x| (m)  {_vector(r['displacement_amplitude'])}")
                print(f"{blank}  |θ| (rad){_vector(r['angle_amplitude'])}")
            if "strain_amplitude" in r:
                print(f"{blank}  |h| = |x| / L = {r['strain_amplitude']:.4e}")
    return {"results": records}


def run_spectrum(args: argparse.Namespace, setup: TestMassSetup, res: Resolution, progress: bool) -> dict[str, Any]:
    """``gravpy spectrum`` on a test mass: |F_n| along x, y, z for n = 1 .. --max-harmonic."""
    if not 1 <= args.max_harmonic <= 1000:
        raise OutOfRangeError(f"--max-harmonic = {args.max_harmonic} is not allowed: it must be from 1 to 1000")
    if args.angles is None and 2 * args.max_harmonic >= res.angles:
        res = res.replace(angles=2 * args.max_harmonic + 2)
    config = args.config if args.config != "CCW-CW" else setup.configuration_names()[0]
    args.config = config  # the beam's default names two bars; sweep the one printed
    result = _sweep(args, setup, res, list(range(1, args.max_harmonic + 1)))
    rows = []
    for hi, n in enumerate(result.harmonics):
        amplitude = [float(2 * abs(v)) for v in result.force[0, hi, 0]]
        error = [float(2 * e) for e in result.force_error[0, hi, 0]] if result.force_error is not None else None
        rows.append({"harmonic": n, "force_amplitude": amplitude, "force_amplitude_error": error})
    if not args.json:
        print(f"force on the test mass at d0 = {args.d0} m, {config}: |F_n| (N) along x, y, z")
        for r in rows:
            print(f"{r['harmonic']:>3} {_vector(r['force_amplitude'])}")
    return {"d0": args.d0, "config": config, "rows": rows}


def run_setup(args: argparse.Namespace, setup: TestMassSetup, res: Resolution, progress: bool) -> dict[str, Any]:
    """``gravpy setup`` on a test mass: validate it and print its mass, shape, moments of
    inertia, each rotor's smallest clear d0 and the configurations."""
    from .._gravpy import test_mass_properties

    props = test_mass_properties(setup.to_dict())
    out: dict[str, Any] = {"setup": setup.to_dict(), "properties": {
        "mass": props["mass"], "volume": props["volume"], "density": props["density"],
        "moments_of_inertia": list(props["moments_of_inertia"]),
        "min_distances": list(props["min_distances"]),
        "configurations": setup.configuration_names(),
    }}
    if args.dump or (args.out is not None and args.out.lower().endswith(".toml")):
        import os

        from ..errors import OutputFileError
        from ..io.files import write_text

        if args.out is not None and os.path.lexists(args.out) and not args.force:
            raise OutputFileError(f"--out {args.out}: the file exists; pass --force to overwrite it")
        out["toml"] = text = setup.to_toml()
        if args.out is not None and args.out.lower().endswith(".toml"):
            write_text(args.out, text)
            if not args.json:
                print(f"wrote {args.out}: edit it, then run any command with --setup {args.out}")
        elif not args.json:
            print(text, end="")
        return out
    if not args.json:
        t = setup.test_mass
        dims = ", ".join(f"{k} = {1e3 * v:g} mm" for k in ("radius", "length", "width", "height", "flat_width")
                         if (v := getattr(t, k)) is not None)
        print(f"Setup {args.setup}: valid")
        print(f"test mass: {t.shape}, {dims}, {t.mass:g} kg, density {props['density']:.6g} kg/m^3")
        i = props["moments_of_inertia"]
        print(f"  moments of inertia I_xx, I_yy, I_zz = {i[0]:.6g}, {i[1]:.6g}, {i[2]:.6g} kg m^2")
        for k, d in enumerate(props["min_distances"]):
            clear = "clear at any d0" if d == 0 else f"smallest clear d0 = {d:.6g} m"
            print(f"rotor {k + 1} (bodies[{k}]): {clear}")
        print("configurations: " + ", ".join(out["properties"]["configurations"]))
    return out


def run_uncertainty(args: argparse.Namespace, setup: TestMassSetup, res: Resolution, progress: bool) -> dict[str, Any]:
    """``gravpy uncertainty`` on a test mass: the relative SU of each force amplitude and the
    SU of its phase from the geometry's inputs (:func:`gravpy.analysis.test_mass_uncertainty.
    test_mass_inputs`), by QMC (``--samples``) or ``--method linear``."""
    from ..analysis.test_mass_uncertainty import test_mass_qmc_resolution, test_mass_uncertainty

    if not args.d0:
        raise InvalidValueError(f"--d0 is missing: a test-mass setup ({args.setup}) has no default distance")
    resolution = test_mass_qmc_resolution() if args.qmc_resolution == "coarse" else res
    harmonics = args.harmonic
    if not harmonics:
        # The default lines, less those that are exact zeros by symmetry (Virgo's odd ones).
        from .._engine.test_masses import test_mass_sweep

        nominal = test_mass_sweep(setup, args.d0, args.config, [2, 3], resolution, args.threads, error_estimate=False)
        harmonics = [n for i, n in enumerate(nominal.harmonics)
                     if (nominal.force[:, i] != 0).all() and (nominal.torque[:, i] != 0).all()] or [2, 3]
    result = test_mass_uncertainty(setup, args.d0, configs=args.config, harmonics=harmonics,
                                   method=args.method, samples=args.samples, seed=args.seed,
                                   resolution=resolution, threads=args.threads)
    rows = result.records()
    out: dict[str, Any] = {
        "method": result.method, "samples": result.samples, "seed": args.seed,
        "inputs": [{"name": i.name, "standard_uncertainty": i.standard_uncertainty, "group": i.group}
                   for i in result.inputs],
        "rows": rows, "qmc_resolution": resolution.to_dict(),
    }
    if not args.json:
        what = f"Sobol QMC, {result.samples} samples (seed {args.seed})" if result.method == "qmc" \
            else f"linear propagation, {result.samples} sweeps"
        print(f"{what}, {len(result.inputs)} inputs; relative SU of |F| along x, y, z (%)")
        for r in rows:
            su = " ".join(f"{100 * v:8.4f}" for v in r["force_rel_su"])
            print(f"{r['config']:<5} {r['harmonic']:>2} d0 = {r['d0']:.6g} m  |F_x| = {r['force_amplitude'][0]:.5e} N  "
                  f"SU {su}  phase SU x {r['force_phase_su_deg'][0]:.4f} deg; dominant {r['dominant_x']} "
                  f"({100 * r['dominant_x_share']:.0f} %)")
    return out
