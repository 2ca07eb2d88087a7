"""The ``gravpy`` command line, run as a subprocess (``python -m gravpy`` and the installed script)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import pytest

import gravpy

from _support import EXAMPLE_TOML

FORCE_KEYS = {
    "config", "harmonic", "d0", "force_amplitude", "force_phase_deg", "gamma_abs",
    "gamma_phase_deg", "velocity_amplitude", "displacement_amplitude", "power",
}


def run(args: Sequence[str], *, script: bool = False, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    cmd = ([shutil.which("gravpy") or "gravpy"] if script else [sys.executable, "-m", "gravpy"]) + list(args)
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120, cwd=cwd, env=env)


def run_many(commands: list[list[str]]) -> list[subprocess.CompletedProcess[str]]:
    """Run independent CLI calls concurrently (they are mostly interpreter start-up)."""
    with ThreadPoolExecutor(max_workers=4) as pool:
        return list(pool.map(run, commands))


@pytest.fixture(scope="module")
def setup_files(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    d = tmp_path_factory.mktemp("cli")
    files = {
        "example": EXAMPLE_TOML,
        "typo": EXAMPLE_TOML.replace("length = 1.0", "lenght = 1.0", 1),
        "heavy": EXAMPLE_TOML.replace("mass = 0.9708", "mass = 1.9416"),
    }
    paths = {}
    for name, text in files.items():
        paths[name] = d / f"{name}.toml"
        paths[name].write_text(text, encoding="utf-8")
    paths["missing"] = d / "no-such-file.toml"
    return paths


@pytest.fixture(scope="module")
def table2_json() -> dict[str, Any]:
    p = run(["table2", "--json"])
    assert p.returncode == 0, p.stderr
    out: dict[str, Any] = json.loads(p.stdout)
    return out


def test_table2_json(table2_json: dict[str, Any], table2_rows: list[gravpy.Table2Row]) -> None:
    rows = table2_json["rows"]
    assert len(rows) == 16
    for row in rows:
        assert set(row) == {"config", "harmonic", "exponent", "gamma", "r2"}
    assert table2_json["method"] == "nonlinear"
    np.testing.assert_allclose(table2_json["d0"], gravpy.TABLE2_DISTANCES, rtol=0, atol=1e-12)
    api = {(r.config, r.harmonic): r for r in table2_rows}
    for row in rows:
        ref = api[(row["config"], row["harmonic"])]
        # The CLI's grid is linspace(0.3, 0.6, 31), the API's the same rounded to 1e-12 m.
        assert row["exponent"] == pytest.approx(ref.exponent, rel=1e-7)
        assert row["gamma"] == pytest.approx(ref.gamma, rel=1e-6)
        assert row["r2"] == pytest.approx(ref.r2, rel=1e-9)
        assert row["exponent"] == pytest.approx(gravpy.PAPER_TABLE2[(row["config"], row["harmonic"])], abs=0.05)
    meta = table2_json["meta"]
    assert meta["gravpy_version"] == gravpy.__version__
    assert meta["setup"] == gravpy.paper_setup().to_dict()


def test_table2_loglog_text() -> None:
    p = run(["table2", "--d0-count", "7", "--method", "loglog"])
    assert p.returncode == 0, p.stderr
    api = gravpy.table2(d0=np.linspace(0.3, 0.6, 7), method="loglog")
    assert "loglog" in p.stdout and "average R^2" in p.stdout
    lines = [line.split() for line in p.stdout.splitlines()]
    rows = [line for line in lines if line and line[0] in gravpy.paper_setup().configuration_names()]
    assert len(rows) == 16
    for row, ref in zip(rows, api):
        assert (row[0], int(row[1])) == (ref.config, ref.harmonic)
        assert float(row[2]) == pytest.approx(ref.exponent, abs=1e-3)  # printed with 3 decimals


def test_force_json(paper_sweep: gravpy.SweepResult) -> None:
    p = run(["force", "--d0", "0.3", "--config", "CW-CCW", "--harmonic", "2", "--json"])
    assert p.returncode == 0, p.stderr
    results = json.loads(p.stdout)["results"]
    assert len(results) == 1
    rec = results[0]
    assert FORCE_KEYS <= set(rec), set(rec) ^ FORCE_KEYS
    assert (rec["config"], rec["harmonic"], rec["d0"]) == ("CW-CCW", 2, 0.3)
    i, j = paper_sweep.index("CW-CCW", 2)
    k = 1  # d0 = 0.3
    assert rec["force_amplitude"] == pytest.approx(paper_sweep.force_amplitude[i, j, k], rel=1e-12)
    assert rec["gamma_abs"] == pytest.approx(abs(paper_sweep.gamma[i, j, k]), rel=1e-12)
    assert rec["gamma_phase_deg"] == pytest.approx(np.degrees(np.angle(paper_sweep.gamma[i, j, k])), abs=1e-9)
    assert rec["force_phase_deg"] == pytest.approx(rec["gamma_phase_deg"], abs=1e-9)
    assert rec["velocity_amplitude"] == pytest.approx(abs(paper_sweep.velocity[i, j, k]), rel=1e-12)
    assert rec["displacement_amplitude"] == pytest.approx(paper_sweep.displacement_amplitude[i, j, k], rel=1e-12)
    assert rec["power"] == pytest.approx(paper_sweep.power[i, j, k], rel=1e-12)


def test_force_defaults_and_repeats() -> None:
    p = run(["force", "--d0", "0.3", "--d0", "0.4", "--json"])
    assert p.returncode == 0, p.stderr
    results = json.loads(p.stdout)["results"]
    # All 8 configurations x harmonics 2 and 4 x 2 distances.
    assert len(results) == 8 * 2 * 2
    assert {r["harmonic"] for r in results} == {2, 4}
    assert {r["d0"] for r in results} == {0.3, 0.4}


def test_spectrum_json() -> None:
    p = run(["spectrum", "--json"])
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert out["config"] == "CCW-CW" and out["d0"] == 0.3
    lines = out["results"]
    assert [line["harmonic"] for line in lines] == list(range(17))
    assert lines[0]["ratio"] == 1.0
    assert all(line["amplitude"] <= 1e-12 * lines[2]["amplitude"] for line in lines[1::2])
    even = [line["amplitude"] for line in lines[2::2]]
    assert all(b < a for a, b in zip(even, even[1:]))
    api = gravpy.spectrum()
    assert [line["amplitude"] for line in lines] == pytest.approx([s.amplitude for s in api], rel=1e-12)


def test_version_and_help() -> None:
    version, helps, sub_help = run_many([["--version"], ["--help"], ["force", "--help"]])
    assert version.returncode == 0
    assert version.stdout.strip() == f"gravpy {gravpy.__version__}"
    assert helps.returncode == 0
    for command in ("table2", "force", "spectrum"):
        assert command in helps.stdout
    assert sub_help.returncode == 0 and "--d0" in sub_help.stdout and "--setup" in sub_help.stdout


USER_ERRORS = {
    "missing-setup-file": (["force", "--d0", "0.3", "--setup", "{missing}"], "no-such-file.toml"),
    "typo-in-setup-file": (["force", "--d0", "0.3", "--setup", "{typo}"], "lenght"),
    "bar-hits-detector": (["force", "--d0", "0.2"], "d0"),
    "unknown-config": (["force", "--d0", "0.3", "--config", "CCW-XX"], "CCW-XX"),
    "one-angle": (["force", "--d0", "0.3", "--angles", "1"], "angles"),
    "nan-distance": (["force", "--d0", "nan"], "d0"),
    "non-number-distance": (["force", "--d0", "far"], "--d0"),
    "harmonic-negative": (["force", "--d0", "0.3", "--harmonic", "-2"], "harmonic"),
    "threads-negative": (["force", "--d0", "0.3", "--threads", "-1"], "threads"),
    "spectrum-bad-config": (["spectrum", "--config", "CW"], "CW"),
    "unknown-option": (["force", "--d0", "0.3", "--colour"], "--colour"),
}


@pytest.fixture(scope="module")
def user_error_runs(setup_files: dict[str, Path]) -> dict[str, subprocess.CompletedProcess[str]]:
    names = sorted(USER_ERRORS)
    commands = [[a.format(**setup_files) for a in USER_ERRORS[n][0]] for n in names]
    return dict(zip(names, run_many(commands)))


@pytest.mark.parametrize("case", sorted(USER_ERRORS))
def test_user_errors_exit_2_with_one_line(user_error_runs: dict[str, subprocess.CompletedProcess[str]], case: str) -> None:
    p = user_error_runs[case]
    assert p.returncode == 2, (p.returncode, p.stderr)
    assert "Traceback" not in p.stderr + p.stdout
    lines = p.stderr.splitlines()
    assert len(lines) == 1 and lines[0].strip(), p.stderr
    assert USER_ERRORS[case][1] in lines[0], lines[0]
    assert p.stdout == ""


def test_setup_option_is_honoured(setup_files: dict[str, Path], paper_sweep: gravpy.SweepResult) -> None:
    base = ["force", "--d0", "0.3", "--harmonic", "2", "--json"]
    normal, heavy = run_many([
        base + ["--setup", str(setup_files["example"])],
        base + ["--setup", str(setup_files["heavy"])],
    ])
    for p in (normal, heavy):
        assert p.returncode == 0, p.stderr
    n = {r["config"]: r for r in json.loads(normal.stdout)["results"]}
    h = {r["config"]: r for r in json.loads(heavy.stdout)["results"]}
    assert set(n) == {"CCW", "CW"}  # a one-bar setup's configurations
    # Twice the bar mass, twice the force, four times the power.
    assert h["CCW"]["force_amplitude"] == pytest.approx(2 * n["CCW"]["force_amplitude"], rel=1e-12)
    assert h["CCW"]["power"] == pytest.approx(4 * n["CCW"]["power"], rel=1e-12)
    # The example's bar is the paper's bar 1 alone.
    ref = paper_sweep.select("force_amplitude", "CCW-off", 2)[1]
    assert n["CCW"]["force_amplitude"] == pytest.approx(ref, rel=1e-6)
    assert json.loads(normal.stdout)["meta"]["setup"] == gravpy.load_setup(setup_files["example"]).to_dict()


def test_resolution_options() -> None:
    p = run(["force", "--d0", "0.3", "--config", "CW-CCW", "--harmonic", "2", "--resolution", "paper",
             "--angles", "32", "--model", "1d", "--bar-cells", "33", "--json"])
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    res = gravpy.Resolution.paper().replace(angles=32, model="1d", bar_length=gravpy.AxisRule(33, 1))
    assert out["meta"]["resolution"] == res.to_dict()
    api = gravpy.sweep(d0=0.3, configs=["CW-CCW"], harmonics=[2], resolution=res)
    assert out["results"][0]["power"] == pytest.approx(api.power[0, 0, 0], rel=1e-12)
    # A coarse 1D model, but the same physics to about 1 %.
    assert out["results"][0]["power"] == pytest.approx(3.29e-18, rel=0.02)


@pytest.mark.skipif(shutil.which("gravpy") is None, reason="the gravpy script is not on PATH")
def test_installed_script(setup_files: dict[str, Path]) -> None:
    version = run(["--version"], script=True)
    assert version.returncode == 0 and version.stdout.strip() == f"gravpy {gravpy.__version__}"
    bad = run(["force", "--d0", "0.3", "--setup", str(setup_files["typo"])], script=True)
    assert bad.returncode == 2 and len(bad.stderr.splitlines()) == 1 and "Traceback" not in bad.stderr
