"""Hostile input to the rigid test mass (issue 24): each case was once answered with NaN or
inf, a traceback-level error that named no field, or a failure on a shipped example."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

import gravpy
from gravpy.analysis import test_mass_uncertainty as tmu
from gravpy.analysis.uncertainty import UncertainInput

ROOT = Path(__file__).resolve().parents[1]
LIGO = ROOT / "examples" / "setups" / "ligo-ncal.toml"
VIRGO = ROOT / "examples" / "setups" / "virgo-ncal.toml"
LIGO_D0 = 0.933045713903854
VIRGO_D0 = 0.31504947591320764


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "gravpy", *args], capture_output=True, text=True, timeout=120)


def _refused(p: subprocess.CompletedProcess[str], *words: str) -> None:
    assert p.returncode == 2, p.stdout + p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("gravpy: error:"), p.stderr
    for w in words:
        assert w in lines[0], lines[0]


@pytest.mark.parametrize("args, field", [
    (("--rotor-frequency", "1e-162"), "rotor_frequency"),
    (("--rotor-frequency", "1e300"), "rotor_frequency"),
    (("--rotor-frequency", "5", "--arm-length", "1e-320"), "arm_length"),
    (("--harmonic", "-1"), "harmonic"),
])
def test_force_refuses_what_would_be_inf_or_nan(args: tuple[str, ...], field: str) -> None:
    _refused(_cli("force", "--setup", str(LIGO), "--d0", str(LIGO_D0), "--config", "CCW", *args), field)


def test_test_mass_d0_has_the_beams_cap() -> None:
    _refused(_cli("force", "--setup", str(LIGO), "--d0", "1e10"), "d0", "at most")


def test_virgo_uncertainty_runs_with_its_default_inputs() -> None:
    """Virgo's sectors sit on the rotor's axis: no radius to vary (it gave x = NaN), and its
    odd harmonics are exact zeros (their relative SU was NaN)."""
    virgo = gravpy.load_setup(VIRGO)
    assert not any(i.name.endswith(".distance") and ".parts[" in i.name for i in tmu.test_mass_inputs(virgo))
    p = _cli("uncertainty", "--setup", str(VIRGO), "--d0", str(VIRGO_D0), "--samples", "8", "--json")
    assert p.returncode == 0, p.stderr
    rows = json.loads(p.stdout)["rows"]
    assert {r["harmonic"] for r in rows} == {2}
    assert all(v is not None for r in rows for v in r["force_rel_su"] + r["torque_rel_su"])


def test_uncertainty_refuses_a_part_on_the_axis_and_an_exact_zero() -> None:
    virgo = gravpy.load_setup(VIRGO)
    with pytest.raises(ValueError, match=r"parts\[0\]\.distance.*axis"):
        tmu.test_mass_uncertainty(virgo, VIRGO_D0, inputs=[UncertainInput("bodies[0].parts[0].distance", 1e-4)],
                              harmonics=[2], samples=4)
    with pytest.raises(ValueError, match="harmonic 3"):
        tmu.test_mass_uncertainty(virgo, VIRGO_D0, harmonics=[3], method="linear")


def test_uncertainty_names_the_input_that_moved_a_sample_out_of_range() -> None:
    ligo = gravpy.load_setup(LIGO)
    with pytest.raises(ValueError, match=r"perturbed sample \(d0 by .*too large"):
        tmu.test_mass_uncertainty(ligo, LIGO_D0, inputs=[UncertainInput("d0", 1.0)], configs=["CCW"], samples=64)


def test_response_and_sweep_refuse_bad_values_in_the_api() -> None:
    r = gravpy.sweep(gravpy.load_setup(LIGO), LIGO_D0, configs="CCW", harmonics=[2])
    for f in (1e-162, 1e300):
        with pytest.raises(ValueError, match="rotor_frequency"):
            r.response(f)
    with pytest.raises(ValueError, match="arm_length"):
        r.response(5.0, arm_length=1e-320)
    with pytest.raises(ValueError, match="harmonic"):
        gravpy.sweep(gravpy.load_setup(LIGO), LIGO_D0, harmonics=[-1])


def test_spectrum_runs_with_the_default_config() -> None:
    """The beam's default --config (CCW-CW) names two bars; the test mass takes its first."""
    p = _cli("spectrum", "--setup", str(LIGO), "--d0", str(LIGO_D0), "--max-harmonic", "3", "--json")
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert out["config"] == "CCW" and [r["harmonic"] for r in out["rows"]] == [1, 2, 3]


@pytest.mark.parametrize("args", [("--arm-length", "4000"), ("--pendulum-frequency", "1"), ("--pendulum-q", "10")])
def test_response_options_without_rotor_frequency_are_refused(args: tuple[str, ...]) -> None:
    _refused(_cli("force", "--setup", str(LIGO), "--d0", str(LIGO_D0), *args), "--rotor-frequency")
    _refused(_cli("force", "--d0", "0.3", *args), "test-mass")


def test_a_rotor_placed_absurdly_far_is_refused_naming_its_coordinate(tmp_path: Path) -> None:
    """A rotor's axis at x = 1e300 m gave "the force ... is not finite", naming no key or range."""
    huge = tmp_path / "huge.toml"
    huge.write_text(LIGO.read_text().replace("x = 0.7227016921009989", "x = 1e300"))
    _refused(_cli("force", "--setup", str(huge), "--d0", "1"), "bodies[0].x", "at most")


def test_a_dumped_test_mass_setup_has_no_empty_bars_table(tmp_path: Path) -> None:
    out = tmp_path / "dump.toml"
    p = _cli("setup", "--setup", str(LIGO), "--dump", "--out", str(out))
    assert p.returncode == 0, p.stderr
    text = out.read_text()
    assert "bars" not in text.split("[detector]")[0], text[:200]
    assert gravpy.load_setup(out) == gravpy.load_setup(LIGO)


def test_a_collision_names_both_clear_sides_for_a_rotor_offset_past_the_test_mass(tmp_path: Path) -> None:
    """A rotor offset by y = -1 m collides for d0 in (0.7135, 1.2865) m; the message said only
    "d0 must be greater than 1.286451 m", though every d0 below 0.7135 m is clear too."""
    offset = tmp_path / "offset.toml"
    offset.write_text(LIGO.read_text().replace("x = 0.7227016921009989", "x = 0.0\ny = -1.0"))
    _refused(_cli("force", "--setup", str(offset), "--d0", "1"), "greater than 1.286451 m", "less than 0.713549 m")
    _refused(_cli("force", "--setup", str(offset), "--d0", "0.72"), "less than 0.713549 m")
    assert _cli("force", "--setup", str(offset), "--d0", "0.71", "--config", "CCW").returncode == 0
    # A rotor that is never past the detector offers no second side.
    from gravpy.errors import ClearanceError

    beam = gravpy.paper_setup()
    with pytest.raises(ClearanceError) as e:
        gravpy.sweep(beam, [0.05], harmonics=[2])
    assert "less than" not in str(e.value)


def test_overlapping_parts_are_refused_naming_the_later_one(tmp_path: Path) -> None:
    """Two cylinders of one rotor that share volume counted its mass twice, silently."""
    text = LIGO.read_text()
    overlapping = tmp_path / "overlap.toml"
    # The second quadrupole cylinder moved onto the first, 1 cm beside it.
    overlapping.write_text(text.replace("x = -0.06033", "x = 0.07033", 1))
    _refused(_cli("force", "--setup", str(overlapping), "--d0", str(LIGO_D0)), "bodies[0].parts[1]", "overlaps",
             "bodies[0].parts[0]")
