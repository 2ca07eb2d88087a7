"""The rigid test mass (docs/design.md#rigid-test-masses) through the Python API and the CLI:
the LIGO calibrator's published forces, an independent numpy reference, the error bar
against converged references on random setups, the suspended response, setup files, and
bad input refused in one line."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import gravpy
from gravpy import AxisRule, BodyRule, Cylinder, PointBody, Resolution, Rotor, Sector, TestMass, TestMassSetup

import _test_mass_reference as ref

ROOT = Path(__file__).resolve().parents[1]
LIGO = ROOT / "examples" / "setups" / "ligo-ncal.toml"
VIRGO = ROOT / "examples" / "setups" / "virgo-ncal.toml"
#: rho sin(Phi) of the LIGO NCal (the file's header).
LIGO_D0 = 0.933045713903854


def _ligo() -> TestMassSetup:
    s = gravpy.load_setup(LIGO)
    assert isinstance(s, TestMassSetup)
    return s


def test_ligo_ncal_reaches_the_finite_element_forces_within_half_a_per_cent() -> None:
    r = gravpy.sweep(_ligo(), LIGO_D0, configs="CCW", harmonics=[2, 3])
    fx = 2 * np.abs(r.force[0, :, 0, 0])
    # Ross et al. 2021: finite-element model 19.18 pN (2f) and 9.07 pN (3f).
    np.testing.assert_allclose(fx, [19.18e-12, 9.07e-12], rtol=5e-3)
    # The independent numpy reference (python_tests/_test_mass_reference.py, converged to
    # about 9 digits by doubling every rule): 19.15202 and 9.05787 pN.
    np.testing.assert_allclose(fx, [19.15202e-12, 9.05787e-12], rtol=2e-6)
    assert r.force_error is not None
    bar = 2 * r.force_error[0, :, 0, 0]
    assert np.all(bar < 1e-6 * fx), bar / fx


def test_against_the_numpy_reference_phase_included() -> None:
    # A cuboid test mass and one 60 deg sector off-centre in its rotor: every component of
    # force and torque, amplitude and phase, against an independent brute-force integral.
    centre = (0.05, 0.0, 0.03)
    d0 = 0.42
    sector = Sector(radius=0.12, inner_radius=0.04, opening_angle_deg=60.0, height=0.03, density=8000.0,
                    x=0.02, phase_offset_deg=30.0)
    setup = TestMassSetup(TestMass("cuboid", mass=5.0, length=0.2, width=0.1, height=0.08),
                          (Rotor(parts=(sector,), x=centre[0], z=centre[2]),))
    res = Resolution.test_mass().replace(angles=24, body=BodyRule(AxisRule(1, 8), 48, AxisRule(1, 6)),
                                         detector_length=AxisRule(1, 10), detector_width=AxisRule(1, 10),
                                         detector_height=AxisRule(1, 10))
    r = gravpy.sweep(setup, d0, configs="CCW", harmonics=[1, 2, 3], resolution=res)
    part = ref.SectorPart(r1=0.04, r2=0.12, alpha=math.radians(60), theta=math.radians(30), t=0.03, z=0.0,
                          rho=8000.0)
    # The sector's own axis sits 2 cm off the rotor's: the reference places points by polar
    # coordinates about the rotor axis, so give it the same body as point masses.
    sx, sm = ref.part_points(part, 8, 24, 6)
    shifted = [ref.PointPart(r=math.hypot(x + 0.02, y), theta=math.atan2(y, x + 0.02), z=z, mass=m)
               for (x, y, z), m in zip(sx, sm)]
    f, t = ref.force_torque_coefficients(ref.CuboidTM(0.2, 0.1, 0.08, 5.0), shifted, (centre[0], d0, centre[2]),
                                         angles=24, harmonics=(1, 2, 3), tm_rules=(10, 10, 10))
    # gravpy's coefficients are in time: all rotors CCW start at 90 deg (docs/design.md#conventions).
    turn = np.exp(1j * np.array([1, 2, 3]) * np.pi / 2)[:, None]
    np.testing.assert_allclose(r.force[0, :, 0], f * turn, rtol=1e-7, atol=1e-9 * np.abs(f).max())
    np.testing.assert_allclose(r.torque[0, :, 0], t * turn, rtol=1e-7, atol=1e-9 * np.abs(t).max())


def _random_setup(rng: np.random.Generator) -> tuple[TestMassSetup, float]:
    shape = rng.choice(["cylinder", "cuboid", "sphere"])
    mass = float(rng.uniform(1.0, 50.0))
    if shape == "cylinder":
        radius = float(rng.uniform(0.05, 0.2))
        flats = float(rng.uniform(0.2, 1.6)) * radius if rng.random() < 0.5 else None
        tm = TestMass("cylinder", mass, radius=radius, length=float(rng.uniform(0.05, 0.3)), flat_width=flats)
    elif shape == "cuboid":
        tm = TestMass("cuboid", mass, length=float(rng.uniform(0.05, 0.3)), width=float(rng.uniform(0.05, 0.3)),
                      height=float(rng.uniform(0.05, 0.3)))
    else:
        tm = TestMass("sphere", mass, radius=float(rng.uniform(0.05, 0.2)))
    parts: list[Cylinder | Sector | PointBody] = []
    for _ in range(int(rng.integers(1, 4))):
        while True:
            angle = float(rng.uniform(0, 360))
            radius = float(rng.uniform(0.03, 0.15))
            x, y = radius * math.cos(math.radians(angle)), radius * math.sin(math.radians(angle))
            if rng.random() < 0.5:
                part: Cylinder | PointBody = Cylinder(radius=float(rng.uniform(0.005, 0.02)),
                                                      height=float(rng.uniform(0.01, 0.06)), density=19000.0, x=x, y=y)
            else:
                part = PointBody((0.0,), (0.0,), (0.0,), (float(rng.uniform(0.1, 2.0)),), x=x, y=y)
            # Parts may not share volume (gravpy refuses it): draw again until this one is
            # clear of the cylinders before it (2 cm is the largest radius).
            if all(math.hypot(x - p.x, y - p.y) > 0.04 for p in parts):
                break
        parts.append(part)
    z = float(rng.uniform(-0.3, 0.3))
    setup = TestMassSetup(tm, (Rotor(parts=tuple(parts), x=float(rng.uniform(-0.5, 0.5)), z=z),))
    # Gaps from near contact (1 cm) to far (2 m), log-uniform.
    d0 = max(setup.min_distances()[0], 0.0) + 0.35 + 10 ** float(rng.uniform(-2, math.log10(2.0)))
    return setup, d0


def _converged(order: int, azimuthal: int, angles: int) -> Resolution:
    return Resolution.test_mass().replace(
        angles=angles, body=BodyRule(AxisRule(1, order - 6), azimuthal, AxisRule(1, order - 6)),
        detector_length=AxisRule(1, order), detector_width=AxisRule(1, order),
        detector_height=AxisRule(1, order))


def test_the_error_bar_covers_the_error_on_random_setups() -> None:
    """The contract of the default bar on a test mass: over random shapes (flats or none),
    rotors of cylinders and point masses, heights and gaps from 1 cm to 2 m, at least 99 % of
    the decided entries lie within their bar, and where the error is above rounding the
    median bar is within 30x it. An entry is decided where two converged references agree to
    a tenth of it."""
    import warnings

    warnings.simplefilter("ignore", gravpy.NumericalAccuracyWarning)  # the 1f lines are rounding
    rng = np.random.default_rng(20261225)
    first, second = _converged(16, 48, 48), _converged(14, 40, 40)
    decided, covered, ratios = 0, 0, []
    for _ in range(12):
        setup, d0 = _random_setup(rng)
        r = gravpy.sweep(setup, d0, configs="CCW", harmonics=[1, 2, 3, 4])
        a = gravpy.sweep(setup, d0, configs="CCW", harmonics=[1, 2, 3, 4], resolution=first, error_bar=False)
        b = gravpy.sweep(setup, d0, configs="CCW", harmonics=[1, 2, 3, 4], resolution=second, error_bar=False)
        assert r.force_error is not None and r.torque_error is not None
        for value, bar, exact, check in ((r.force, r.force_error, a.force, b.force),
                                         (r.torque, r.torque_error, a.torque, b.torque)):
            error = np.abs(value - exact)
            keep = (np.abs(exact - check) <= 0.1 * np.maximum(bar, error)) & (np.maximum(bar, error) > 0)
            decided += int(keep.sum())
            covered += int((error <= bar)[keep].sum())
            # Tightness where the error is the quadrature's, above rounding (1e-12 of its
            # vector): below it the bar's floor, the capped rate, dominates by design.
            size = np.linalg.norm(np.abs(exact), axis=-1, keepdims=True)
            resolvable = keep & (error > 1e-12 * size)
            ratios.extend((bar[resolvable] / error[resolvable]).tolist())
    assert decided > 200
    assert covered >= 0.99 * decided, f"{decided - covered} of {decided} entries outside their bar"
    assert float(np.median(ratios)) <= 30.0, np.median(ratios)


def test_a_sphere_gives_the_point_mass_force_shell_theorem() -> None:
    rotor = Rotor(parts=(PointBody((0.0,), (0.0,), (0.0,), (1.0,), x=0.1),), x=0.0, z=0.05)
    sphere = TestMassSetup(TestMass("sphere", 10.0, radius=0.1), (rotor,))
    point = ref.force_torque_coefficients(ref.PointTM(10.0), [ref.PointPart(0.1, 0.0, 0.0, 1.0)], (0.0, 0.3, 0.05),
                                          angles=32, harmonics=(1, 2, 3))[0]
    r = gravpy.sweep(sphere, 0.3, configs="CCW", harmonics=[1, 2, 3],
                     resolution=Resolution.test_mass().replace(detector_length=AxisRule(2, 12),
                                                               detector_width=AxisRule(4, 12),
                                                               detector_height=AxisRule(1, 64)))
    turn = np.exp(1j * np.array([1, 2, 3]) * np.pi / 2)[:, None]
    np.testing.assert_allclose(r.force[0, :, 0], point * turn, rtol=1e-10)
    # A sphere feels no torque about its centre from any field that is a gradient: its
    # torque is the rounding of zero.
    assert np.abs(r.torque).max() < 1e-12 * np.abs(r.force).max() * 0.1


def test_a_one_part_rotor_is_the_body_itself_bit_for_bit() -> None:
    disc = Cylinder(radius=0.05, height=0.02, density=8000.0, x=0.5, z=0.01)
    alone = gravpy.Setup(gravpy.paper_setup().detector, bars=(), bodies=(disc,))
    as_part = gravpy.Setup(gravpy.paper_setup().detector, bars=(),
                           bodies=(Rotor(parts=(disc.__class__(radius=0.05, height=0.02, density=8000.0, x=0.0),),
                                         x=0.5, z=0.01),))
    a = gravpy.sweep(alone, [0.3], configs="CCW", harmonics=[2], error_bar=False)
    b = gravpy.sweep(as_part, [0.3], configs="CCW", harmonics=[2], error_bar=False)
    assert np.array_equal(a.gamma, b.gamma)


def test_the_free_mass_response_and_the_strain() -> None:
    r = gravpy.sweep(_ligo(), LIGO_D0, configs="CCW", harmonics=[2])
    f_rot, arm = 5.0, 4000.0
    free = r.response(f_rot, arm_length=arm)
    w = 2 * np.pi * 2 * f_rot
    np.testing.assert_allclose(free.displacement, -r.force / (39.68 * w**2), rtol=1e-12)
    assert free.strain is not None
    np.testing.assert_allclose(free.strain, free.displacement[..., 0] / arm, rtol=1e-15)
    inertia = np.array(_ligo().moments_of_inertia)
    np.testing.assert_allclose(free.angle, -r.torque / (inertia * w**2), rtol=1e-12)
    # Well above a 1 Hz pendulum the mass is nearly free: x / x_free = w^2 / (w^2 - w0^2).
    hung = r.response(f_rot, pendulum_frequency=1.0, quality_factor=1e6)
    ratio = np.abs(hung.displacement / free.displacement)
    np.testing.assert_allclose(ratio, w**2 / (w**2 - (2 * np.pi) ** 2), rtol=1e-9)


def test_the_setup_round_trips_through_toml() -> None:
    s = _ligo()
    assert TestMassSetup.from_toml(s.to_toml()) == s
    assert TestMassSetup.from_dict(s.to_dict()) == s


@pytest.mark.parametrize(
    "change, field",
    [
        ('flat_width = 0.0956', "detector.flat_width", ),
        ('shape = "cylinder"', "shape"),
        ("radius = 0.17011", "radius"),
    ],
)
def test_a_bad_test_mass_file_is_one_line_naming_the_key(tmp_path: Path, change: str, field: str) -> None:
    replacement = {"flat_width = 0.0956": "flat_width = 0.5", 'shape = "cylinder"': 'shape = "cone"',
                   "radius = 0.17011": ""}[change]
    bad = tmp_path / "bad.toml"
    bad.write_text(LIGO.read_text().replace(change, replacement, 1))
    p = _cli("force", "--setup", str(bad), "--d0", "1.0")
    assert p.returncode == 2, p.stderr
    assert p.stderr.count("\n") == 1 and field in p.stderr and "Traceback" not in p.stderr, p.stderr


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "gravpy", *args], capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("path", sorted((ROOT / "examples" / "setups").glob("*.toml")), ids=lambda p: p.name)
def test_the_command_an_example_file_shows_runs(path: Path) -> None:
    """Each shipped setup's header names the command that computes its numbers: it must be
    one the CLI takes (a positional file and --harmonics once stood there and exited 2)."""
    import shlex

    commands = [line[1:].strip() for line in path.read_text(encoding="utf-8").splitlines()
                if line.startswith("#") and line[1:].strip().startswith("gravpy ")]
    assert commands, f"{path.name} shows no gravpy command"
    for command in commands:
        args = shlex.split(command)[1:]
        p = subprocess.run([sys.executable, "-m", "gravpy", *args], capture_output=True, text=True,
                           timeout=120, cwd=ROOT)
        assert p.returncode == 0, (command, p.stderr)


def test_force_json_gives_force_and_torque_per_axis() -> None:
    p = _cli("force", "--setup", str(LIGO), "--d0", str(LIGO_D0), "--harmonic", "2", "--harmonic", "3",
             "--config", "CCW", "--rotor-frequency", "5", "--arm-length", "4000", "--json")
    assert p.returncode == 0, p.stderr
    rows = json.loads(p.stdout)["results"]
    assert [r["harmonic"] for r in rows] == [2, 3]
    for r in rows:
        for key in ("force", "torque"):
            assert len(r[key]["amplitude"]) == 3 and len(r[key]["phase_deg"]) == 3
            assert len(r[key]["amplitude_error"]) == 3
        assert len(r["displacement_amplitude"]) == 3 and r["strain_amplitude"] > 0
    assert abs(rows[0]["force"]["amplitude"][0] - 19.152e-12) < 1e-15


@pytest.mark.parametrize(
    "args, field",
    [
        (["table2"], "test mass"),
        (["force", "--d0", "-1"], "d0"),
        (["force", "--d0", "nan"], "d0"),
        (["force", "--d0", "1", "--rotor-frequency", "-5"], "rotor_frequency"),
        (["force", "--d0", "1", "--rotor-frequency", "5", "--pendulum-q", "0"], "quality_factor"),
        (["force", "--d0", "1", "--model", "1d"], "--model"),
        (["force", "--d0", "1", "--config", "CCW-CW"], "CCW-CW"),
    ],
)
def test_bad_input_on_a_test_mass_is_one_line_and_exit_2(args: list[str], field: str) -> None:
    virgo_or_ligo = str(LIGO)
    p = _cli(*args[:1], "--setup", virgo_or_ligo, *args[1:])
    assert p.returncode == 2, (p.returncode, p.stderr)
    assert p.stderr.count("\n") == 1 and field in p.stderr and "Traceback" not in p.stderr, p.stderr


def test_setup_describes_a_test_mass() -> None:
    p = _cli("setup", "--setup", str(LIGO), "--json")
    assert p.returncode == 0, p.stderr
    props = json.loads(p.stdout)["properties"]
    assert props["mass"] == 39.68 and props["configurations"] == ["CCW", "CW"]
    # A round cylinder has I_xx = M R^2 / 2; flats take material from the rim, so less.
    assert props["moments_of_inertia"][0] < 0.5 * 39.68 * 0.17011**2


def test_the_geometry_uncertainty_by_qmc_and_linear_agree_and_follow_the_distance_law() -> None:
    from gravpy.analysis.test_mass_uncertainty import test_mass_inputs, test_mass_uncertainty

    s = _ligo()
    linear = test_mass_uncertainty(s, LIGO_D0, configs=["CCW"], method="linear")
    qmc = test_mass_uncertainty(s, LIGO_D0, configs=["CCW"], samples=64)
    np.testing.assert_allclose(qmc.force_rel_su[0, :, 0, 0], linear.force_rel_su[0, :, 0, 0], rtol=0.1)
    # The distance dominates: |F(2f)| falls as rho^-4, |F(3f)| as rho^-5 at leading order, so
    # 1 mm in 1180.2 mm is 4 and 5 parts in 1180.2 (up to the (r/rho)^2 corrections).
    distance = [i.name for i in test_mass_inputs(s)].index("bodies[0].distance")
    share = linear.force_shares[distance, 0, :, 0, 0]
    assert np.all(share > 0.9), share
    np.testing.assert_allclose(linear.force_rel_su[0, :, 0, 0] * np.sqrt(share),
                               [4e-3 / 1.1802, 5e-3 / 1.1802], rtol=0.05)


def test_uncertainty_on_a_test_mass_from_the_command_line() -> None:
    p = _cli("uncertainty", "--setup", str(LIGO), "--d0", str(LIGO_D0), "--method", "linear", "--json")
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert out["method"] == "linear" and len(out["rows"]) == 4  # CCW, CW x 2f, 3f
    assert all(r["dominant_x"] == "bodies[0].distance" for r in out["rows"])
    missing = _cli("uncertainty", "--setup", str(LIGO))
    assert missing.returncode == 2 and "--d0" in missing.stderr and missing.stderr.count("\n") == 1


def test_a_yukawa_term_on_a_test_mass_and_a_range_too_short_for_its_rules() -> None:
    import dataclasses

    s = _ligo()
    newton = gravpy.sweep(s, LIGO_D0, configs="CCW", harmonics=[2], error_bar=False)
    # A range far beyond the setup multiplies Newton by 1 + alpha.
    long = gravpy.sweep(dataclasses.replace(s, yukawa=gravpy.Yukawa(0.3, 1e6)), LIGO_D0, configs="CCW",
                        harmonics=[2], error_bar=False)
    np.testing.assert_allclose(long.force, 1.3 * newton.force, rtol=1e-9)
    with pytest.raises(ValueError, match="yukawa.range"):
        gravpy.sweep(dataclasses.replace(s, yukawa=gravpy.Yukawa(0.3, 1e-4)), LIGO_D0, configs="CCW", harmonics=[2])
    # A rotor of parts on a beam is held to its parts' rules too.
    part = Cylinder(radius=0.02, height=0.02, density=19000.0, x=0.0)
    beam = gravpy.Setup(gravpy.paper_setup().detector, bars=(), bodies=(Rotor(parts=(part,), x=0.5),),
                        yukawa=gravpy.Yukawa(1.0, 1e-4))
    with pytest.raises(ValueError, match="yukawa.range"):
        gravpy.sweep(beam, 0.3, configs="CCW", harmonics=[2])


def test_a_line_within_its_error_bar_warns_as_a_beams_does() -> None:
    import warnings

    s = _ligo()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        gravpy.sweep(s, LIGO_D0, configs="CCW", harmonics=[2, 3])  # resolved: no warning
    # The rotor has no 1f line (its quadrupole and hexapole give 2f, 3f, 4f, 6f, ...): the
    # computed one is rounding, its bar far larger than it.
    with pytest.warns(gravpy.NumericalAccuracyWarning, match="n = 1"):
        gravpy.sweep(s, LIGO_D0, configs="CCW", harmonics=[1])
