"""The figures (issue 7): every ``gravpy plot NAME`` writes a valid, non-empty image, and the
numbers behind every figure are the numbers the API returns."""

from __future__ import annotations

import csv
import json
import math
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import gravpy
from gravpy import plots
from gravpy.cli import main

MAGIC = {".png": b"\x89PNG\r\n\x1a\n", ".pdf": b"%PDF-", ".svg": b"<?xml"}
MIN_BYTES = {".png": 20_000, ".pdf": 8_000, ".svg": 10_000}


@pytest.fixture(scope="module")
def measurement_csv(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Six synthetic measurements (the estimate-g CSV format)."""
    campaign = gravpy.synthetic_campaign(6, seed=3)
    path = tmp_path_factory.mktemp("plots") / "measurements.csv"
    gravpy.write_measurements_csv(campaign.measurements, path)
    return path


# Small but complete settings per figure, so that the suite stays fast.
def fast_args(name: str, measurements: Path) -> list[str]:
    return {
        "field": ["--points", "15"],
        "spectrum": ["--max-harmonic", "8"],
        "distance": ["--d0-count", "5"],
        "phasors": [],
        "prediction": ["--samples", "4", "--measurements", str(measurements)],
        "g-estimate": ["--measurements", str(measurements)],
        "yukawa": ["--ranges", "0.05", "0.2", "2"],
        "test-mass-force": ["--setup", str(Path(__file__).resolve().parents[1] / "examples" / "setups"
                                          / "ligo-ncal.toml"), "--d0", "0.933", "--max-harmonic", "4"],
    }[name]


def assert_image(path: Path) -> None:
    data = path.read_bytes()
    assert data.startswith(MAGIC[path.suffix]), f"{path.name} is not a {path.suffix} file"
    assert len(data) > MIN_BYTES[path.suffix], f"{path.name} is only {len(data)} bytes"


@pytest.mark.parametrize("name", list(plots.FIGURES))
def test_plot_command_writes_an_image(name: str, tmp_path: Path, measurement_csv: Path,
                                      capsys: pytest.CaptureFixture[str]) -> None:
    suffix = ".pdf" if name in ("spectrum", "phasors") else ".png"
    out = tmp_path / f"{name}{suffix}"
    assert main(["plot", name, "--out", str(out), *fast_args(name, measurement_csv)]) == 0
    assert_image(out)
    assert f"wrote {out}" in capsys.readouterr().out


def test_plot_default_path_and_svg(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    assert main(["plot", "spectrum", "--max-harmonic", "4"]) == 0
    assert_image(tmp_path / "spectrum.png")
    assert main(["plot", "spectrum", "--max-harmonic", "4", "--out", "s.svg"]) == 0
    assert_image(tmp_path / "s.svg")


def test_plot_entry_point_from_a_fresh_interpreter(tmp_path: Path) -> None:
    """The installed command, as a user runs it."""
    out = tmp_path / "phasors.png"
    p = subprocess.run([sys.executable, "-m", "gravpy", "plot", "phasors", "--out", str(out)],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert_image(out)


def read_csv(path: Path) -> tuple[list[str], list[dict[str, str]]]:
    lines = path.read_text(encoding="utf-8").splitlines()
    comments = [ln for ln in lines if ln.startswith("#")]
    rows = list(csv.DictReader(ln for ln in lines if not ln.startswith("#")))
    return comments, rows


def test_plot_data_as_csv_and_json(tmp_path: Path) -> None:
    csv_path, json_path = tmp_path / "d.csv", tmp_path / "d.json"
    args = ["plot", "distance", "--d0-count", "4", "--config", "CCW-CW", "--config", "CCW-CCW"]
    assert main([*args, "--out", str(csv_path)]) == 0
    assert main([*args, "--out", str(json_path)]) == 0
    comments, rows = read_csv(csv_path)
    assert comments[0] == f"# gravpy {gravpy.__version__}"
    setup_line = next(c for c in comments if c.startswith("# setup: "))
    assert json.loads(setup_line[len("# setup: "):]) == gravpy.paper_setup().to_dict()
    data = plots.distance_data(d0=np.round(np.linspace(0.3, 0.6, 4), 12), configs=["CCW-CW", "CCW-CCW"])
    assert len(rows) == len(data.records()) == 2 * 2 * 4
    for row, ref in zip(rows, data.records()):
        assert row["config"] == ref["config"]
        assert float(row["amplitude_scaled"]) == pytest.approx(ref["amplitude_scaled"], rel=1e-12)
    doc = json.loads(json_path.read_text(encoding="utf-8"))
    assert doc["meta"]["gravpy_version"] == gravpy.__version__
    assert doc["meta"]["setup"] == gravpy.paper_setup().to_dict()
    assert doc["figure"] == "distance" and doc["file"] is None
    fits = {(f["config"], f["harmonic"]): f["exponent"] for f in doc["fits"]}
    assert fits[("CCW-CW", 2)] == pytest.approx(data.fits[0][0].exponent, rel=1e-9)
    assert not (tmp_path / "distance.png").exists()


@pytest.mark.parametrize("argv, message", [
    (["plot", "nope"], "invalid choice"),
    (["plot"], "required"),
    (["plot", "spectrum", "--out", "x.txt"], "--out x.txt"),
    (["plot", "field", "--bar-angle", "90"], "angles_deg has 1 values"),
    (["plot", "spectrum", "--config", "CW-XX"], "config"),
    (["plot", "g-estimate", "--measurements", "/no/such.csv"], "cannot read"),
    (["plot", "distance", "--d0-count", "2"], "--d0-count"),
])
def test_plot_errors_are_one_line(argv: list[str], message: str,
                                  capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) if argv[-1] in ("nope", "plot") else _no_raise():
        assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err
    assert err.count("\n") == 1 and "Traceback" not in err


class _no_raise:
    def __enter__(self) -> None:
        return None

    def __exit__(self, *exc: Any) -> bool:
        return False


def test_figures_are_matplotlib_figures_without_pyplot() -> None:
    from matplotlib.figure import Figure

    fig = plots.spectrum_figure(max_harmonic=4)
    assert isinstance(fig, Figure)
    assert "matplotlib.pyplot" not in sys.modules
    assert fig.axes[0].get_xlabel() and fig.axes[0].get_ylabel()


def test_import_gravpy_does_not_import_matplotlib() -> None:
    code = "import sys, gravpy, gravpy.plots; print('matplotlib' in sys.modules)"
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert p.stdout.strip() == "False", p.stderr


def test_palette_is_colour_blind_safe() -> None:
    allowed = set(plots.OKABE_ITO.values()) | {"#7F7F7F"}
    setup = gravpy.paper_setup()
    colours = [plots.config_color(c, i) for i, c in enumerate(setup.configuration_names())]
    assert set(colours) <= allowed
    assert len(set(colours)) == len(colours)
    assert plots.OKABE_ITO["yellow"] not in colours  # too light for lines on white


# -- the numbers behind each figure are the API's -------------------------------------------


def test_field_data_is_the_api_field() -> None:
    setup = gravpy.paper_setup()
    d = plots.field_data(setup, 0.3, [98.0, 98.0], points=5, turn_samples=8)
    pts = np.column_stack([d.x, np.zeros(5), np.zeros(5)])
    mu = setup.detector.mass / setup.detector.length
    total = gravpy.field(pts, setup, 0.3, [98.0, 98.0])
    mean = sum(gravpy.field(pts, setup, 0.3, [98.0 + 45.0 * j, 98.0 + 45.0 * j]) for j in range(8)) / 8
    np.testing.assert_allclose(d.force_density, mu * (total - mean), rtol=1e-12, atol=1e-30)
    static = plots.field_data(setup, 0.3, [98.0, 98.0], points=5, dynamic=False)
    np.testing.assert_allclose(static.force_density, mu * total, rtol=1e-12)
    assert d.records()[0]["U"] == pytest.approx(1.0)  # U(0) = 1
    assert d.records()[2]["U"] == pytest.approx(-0.60782, abs=1e-5)  # U(L/2)


def test_spectrum_data_is_the_api_spectrum() -> None:
    d = plots.spectrum_data(d0=0.32, config="CW-CCW", max_harmonic=6)
    lines = gravpy.spectrum(d0=0.32, config="CW-CCW", max_harmonic=6)
    assert d.harmonics.tolist() == [ln.harmonic for ln in lines]
    np.testing.assert_array_equal(d.ratio, [ln.ratio for ln in lines])
    np.testing.assert_array_equal(d.amplitude, [ln.amplitude for ln in lines])


@pytest.fixture(scope="module")
def distance() -> plots.DistanceData:
    return plots.distance_data(d0=np.round(np.linspace(0.3, 0.6, 7), 12))


def test_distance_data_is_the_api_sweep_and_table2(distance: plots.DistanceData) -> None:
    d = distance
    r = gravpy.sweep(d0=d.d0, harmonics=[2, 4])
    assert d.configs == r.configs
    np.testing.assert_array_equal(d.gamma, r.gamma)
    ref = np.max(np.abs(r.gamma[:, 0, :]))
    np.testing.assert_allclose(d.amplitude, np.abs(r.gamma) / ref, rtol=1e-14)
    assert d.reference[1:] == (2, 0.3) and d.reference[0] in ("CCW-CW", "CW-CCW")
    # Phase relative to the mean of the same-direction configurations.
    same = np.angle(r.gamma[2]) + np.angle(r.gamma[3])
    expected = np.degrees(np.angle(np.exp(1j * (np.angle(r.gamma) - same / 2))))
    np.testing.assert_allclose(d.phase_deg, expected, atol=1e-9)
    rows = gravpy.table2(d0=d.d0)
    for row in rows:
        i, j = d.configs.index(row.config), d.harmonics.index(row.harmonic)
        assert d.fits[i][j].exponent == pytest.approx(row.exponent, rel=1e-12)
        assert d.fits[i][j].gamma == pytest.approx(row.gamma, rel=1e-12)


def test_distance_figure_draws_the_data(distance: plots.DistanceData) -> None:
    fig = plots.distance_figure(data=distance)
    amp_ax = fig.axes[0]
    drawn = [line.get_ydata() for line in amp_ax.get_lines()]
    # Each configuration and harmonic: its curve, then its fit.
    np.testing.assert_allclose(np.asarray(drawn[0], dtype=float), distance.amplitude[0, 0])
    fit = distance.fits[0][0]
    np.testing.assert_allclose(np.asarray(drawn[1], dtype=float),
                               fit(distance.d0) / distance.reference_gamma)
    assert "mm" in amp_ax.get_xlabel() and fig.axes[1].get_ylabel().endswith("(deg)")


def test_phasor_data_superposes_the_bars() -> None:
    setup = gravpy.paper_setup()
    d = plots.phasor_data(setup, 0.31, 2)
    assert d.configs == ("CCW-CW", "CW-CCW", "CCW-CCW", "CW-CW")
    r = gravpy.sweep(setup, [0.31], configs=list(d.configs), harmonics=[2])
    np.testing.assert_allclose(d.total, 2 * r.coefficient[:, 0, 0], rtol=1e-14)
    np.testing.assert_allclose(d.rotor_forces.sum(axis=1), d.total, rtol=1e-12)
    # Each bar's phasor from its own-angle coefficient A_2 (docs/design.md#configurations): CCW gives
    # A e^{i n 90deg}, CW gives conj(A) e^{-i n 90deg}.
    a = r.bar_coefficients[0, :, 2]
    rot = np.exp(1j * 2 * math.pi / 2)
    expected = {"CCW": lambda x: x * rot, "CW": lambda x: np.conj(x) / rot}
    for i, c in enumerate(d.configs):
        for k, direction in enumerate(c.split("-")):
            assert d.rotor_forces[i, k] == pytest.approx(2 * expected[direction](a[k]), rel=1e-12)
    # App. A: opposite directions c1 = c2; same direction c1 = conj(c2).
    assert d.rotor_forces[0, 0] == pytest.approx(d.rotor_forces[0, 1], rel=1e-3)
    assert d.rotor_forces[2, 0] == pytest.approx(np.conj(d.rotor_forces[2, 1]), rel=1e-3)


def test_phasor_data_of_a_single_bar_configuration() -> None:
    d = plots.phasor_data(configs=["off-CW"])
    assert d.rotor_forces[0, 0] == 0 and d.rotor_forces[0, 1] == d.total[0]


def test_prediction_data_is_the_api_velocity_and_qmc(measurement_csv: Path) -> None:
    setup = gravpy.paper_setup()
    u = gravpy.model_uncertainty(setup, [0.30, 0.42], configs=["CW-CCW", "CCW-CCW"],
                                 harmonics=[2], samples=4)
    d0 = np.round(np.linspace(0.30, 0.42, 5), 12)
    d = plots.prediction_data(setup, d0, configs=["CW-CCW", "CCW-CCW"], harmonics=[2],
                              uncertainty=u, measurements=measurement_csv)
    r = gravpy.sweep(setup, d0, configs=["CW-CCW", "CCW-CCW"], harmonics=[2])
    assert r.velocity is not None
    np.testing.assert_array_equal(d.velocity, r.velocity)
    others = d.q_rel_su**2 + d.f0_rel_su**2 + d.g_rel_su**2
    np.testing.assert_allclose(d.rel_su[..., 0], np.sqrt(u.gamma_rel_su[..., 0] ** 2 + others))
    np.testing.assert_allclose(d.rel_su[..., -1], np.sqrt(u.gamma_rel_su[..., -1] ** 2 + others))
    np.testing.assert_allclose(d.phase_su_deg[..., 0], u.phase_su_deg[..., 0])
    low, high = d.band
    np.testing.assert_allclose(high - low, 2 * 1.96 * d.rel_su * np.abs(r.velocity))
    # Measured points: scaled to the model's Q and omega0 (v ~ Q / omega0, Fig. 4).
    meas = gravpy.read_measurements_csv(measurement_csv)
    assert len(d.measured) == len(meas)
    f_model = setup.angular_frequency / (2 * math.pi)
    for p, m in zip(d.measured, meas):
        assert p.amplitude == pytest.approx(m.amplitude * setup.detector.quality_factor / m.q
                                            * m.f0_hz / f_model, rel=1e-12)
        assert -180 <= p.phase_deg <= 180
    # Synthetic data made with the model's G: within a few per cent of the model.
    shown = [p for p in d.measured if not math.isnan(p.model_amplitude)]
    assert shown and all(abs(p.deviation_percent) < 5 for p in shown)


def test_g_estimate_data_is_the_api_estimate(measurement_csv: Path) -> None:
    d = plots.g_estimate_data(measurement_csv)
    est = gravpy.estimate_g(gravpy.read_measurements_csv(measurement_csv))
    assert d.estimate.g == est.g and d.estimate.combined == est.combined
    np.testing.assert_array_equal(d.g, [v.g for v in est.values])
    np.testing.assert_allclose(d.g_su, [v.g * v.statistical for v in est.values])
    assert d.records()[0]["weighted_mean"] == est.g
    fig = plots.g_estimate_figure(data=d)
    ys = sorted({round(float(line.get_ydata()[0]), 9) for line in fig.axes[0].get_lines()
                 if len(line.get_ydata()) == 2 and line.get_ydata()[0] == line.get_ydata()[1]})
    low, high = est.band
    for value in (est.g, low, high, est.reference):
        assert round(value * 1e11, 9) in ys


def test_save_figure_rejects_other_formats(tmp_path: Path) -> None:
    fig = plots.spectrum_figure(max_harmonic=2)
    with pytest.raises(ValueError, match="path"):
        plots.save_figure(fig, tmp_path / "x.jpg")
    with pytest.raises(ValueError, match="does not exist"):
        plots.save_figure(fig, tmp_path / "missing" / "x.png")


def test_data_functions_reject_bad_input() -> None:
    with pytest.raises(ValueError, match="points"):
        plots.field_data(points=1)
    with pytest.raises(ValueError, match="d0"):
        plots.distance_data(d0=[0.3, 0.4])
    with pytest.raises(ValueError, match="config"):
        plots.phasor_data(configs=["CCW"])
    with pytest.raises(ValueError, match="k = "):
        plots.prediction_data(k=-1.0)
    with pytest.raises(ValueError, match="would|clear|hit|distance"):
        plots.field_data(d0=0.1)
