"""Hostile cases, bounded resources (issue 11, "What to build" 2): every count a user controls
has a cap checked before anything is allocated, a cost estimate refuses work over budget
unless ``--force``, and a refusal comes at once and names the cap. Each case runs in a child
under an address-space limit, so that a runaway cannot take the machine with it."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

import gravpy

from _hostile import (
    FAST,
    FORCE_OPTION,
    MAX_D0_COUNT,
    MAX_QMC_SAMPLES,
    MAX_ROTORS,
    MEASUREMENTS_CSV,
    MEMORY_GUARD,
    QUICK_SECONDS,
    Job,
    Outcome,
    assert_success,
    assert_user_error,
    max_harmonic,
    probe,
    probe_result,
    run_all,
    strict_json,
    without_meta,
)

#: A runaway is killed after this; the cases must end well within QUICK_SECONDS anyway.
TIMEOUT = QUICK_SECONDS + 4


def _setup_toml(bars: int, points: int = 0) -> str:
    """A valid setup of ``bars`` small bars and ``points`` point bodies along the detector,
    written by hand (the API may rightly refuse to build it)."""
    head = gravpy.paper_setup().to_toml().split("[[bars]]")[0]
    blocks = []
    for i in range(bars + points):
        x = 0.025 + 0.05 * i
        if i < bars:
            blocks.append(f"[[bars]]\nlength = 0.02\nwidth = 0.005\nheight = 0.005\nmass = 0.01\nx = {x!r}\n")
        else:
            blocks.append(f'[[bodies]]\nkind = "points"\nx = {x!r}\nx_points = [0.008, -0.008]\n'
                          "y_points = [0.0, 0.0]\nz_points = [0.0, 0.0]\nmasses = [0.005, 0.005]\n")
    return head + "\n".join(blocks)


ROTOR_FILES = {"r8": (8, 0), "r9": (9, 0), "r12": (12, 0), "r20": (20, 0), "r10-mixed": (5, 5)}

ONE_CONFIG_8 = "-".join(["CW"] * 8)
ONE_CONFIG_20 = "-".join(["CW"] * 20)

#: (arguments, what the refusal names, the cap it states). The CLI runs in a folder with the
#: rotor files and ``m50.csv`` (the example measurements with one row at d0 = 50 m).
REFUSED: dict[str, tuple[tuple[str, ...], tuple[str, ...], tuple[str, ...]]] = {
    "rotors/setup-9": (("setup", "--setup", "r9.toml"), (), (str(MAX_ROTORS),)),
    "rotors/setup-20": (("setup", "--setup", "r20.toml"), (), (str(MAX_ROTORS),)),
    "rotors/setup-10-mixed": (("setup", "--setup", "r10-mixed.toml"), (), (str(MAX_ROTORS),)),
    "rotors/force-20-one-config": (("force", "--setup", "r20.toml", "--d0", "0.3", "--config", ONE_CONFIG_20, *FAST), (), (str(MAX_ROTORS),)),
    "harmonics/spectrum-1e9": (("spectrum", "--max-harmonic", "1000000000"), ("max-harmonic",), (str(max_harmonic(64)),)),
    "harmonics/plot-spectrum-1e9": (("plot", "spectrum", "--max-harmonic", "1000000000", "--out", "s.csv"), ("max-harmonic",), (str(max_harmonic(64)),)),
    "harmonics/force-2e9": (("force", "--d0", "0.3", "--harmonic", "2000000000"), ("harmonic",), (str(max_harmonic(64)),)),
    "distances/plot-distance-1e6": (("plot", "distance", "--d0-count", "1000000", "--out", "d.csv"), ("d0-count",), (str(MAX_D0_COUNT),)),
    "distances/plot-distance-cap+1": (("plot", "distance", "--d0-count", str(MAX_D0_COUNT + 1), "--out", "d.csv"), ("d0-count",), (str(MAX_D0_COUNT),)),
    "distances/table2-1e6": (("table2", "--d0-count", "1000000"), ("d0-count",), (str(MAX_D0_COUNT),)),
    "distances/force-repeated-d0": (("force", *[a for _ in range(MAX_D0_COUNT + 1) for a in ("--d0", "0.3")], *FAST), ("d0",), (str(MAX_D0_COUNT),)),
    "samples/uncertainty-2^21": (("uncertainty", "--samples", str(2 * MAX_QMC_SAMPLES), "--d0", "0.3"), ("samples",), ()),
    "samples/plot-prediction-2^21": (("plot", "prediction", "--samples", str(2 * MAX_QMC_SAMPLES), "--out", "p.csv"), ("samples",), ()),
    "cost/force-big-detector": (("force", "--d0", "0.3", "--detector-cells", "5000", "--detector-order", "64", "--angles", "4096", "--no-progress"), (FORCE_OPTION,), ()),
    "cost/force-big-bars": (("force", "--d0", "0.3", "--bar-cells", "100000", "--bar-order", "64", "--no-progress"), (FORCE_OPTION,), ()),
    "cost/table2-many-angles": (("table2", "--angles", "65536", "--detector-cells", "2000", "--no-progress"), (FORCE_OPTION,), ()),
    "cost/convergence-big": (("convergence", "--d0", "0.3", "--detector-cells", "20000", "--detector-order", "16", "--angles", "1024"), (FORCE_OPTION,), ()),
    "cost/jitter-tiny-step": (("jitter", "--step", "1e-9", "--duration", "1e4"), ("step",), ()),
    "input-size/fit-sdof-dev-zero": (("fit-sdof", "/dev/zero"), ("/dev/zero",), ()),
    "input-size/setup-dev-zero": (("setup", "--setup", "/dev/zero"), ("/dev/zero",), ()),
}

#: Work that is legitimately small or within the caps: it finishes, quickly.
QUICK_OK: dict[str, tuple[str, ...]] = {
    "rotors/setup-8": ("setup", "--setup", "r8.toml"),
    "rotors/force-8-one-config": ("force", "--setup", "r8.toml", "--d0", "0.3", "--config", ONE_CONFIG_8, *FAST),
    "harmonics/spectrum-at-the-cap": ("spectrum", "--max-harmonic", str(max_harmonic(16)), *FAST),
    "force-option/force": ("force", "--d0", "0.3", FORCE_OPTION, *FAST),
    "force-option/table2": ("table2", "--d0-count", "3", FORCE_OPTION, *FAST),
    "force-option/estimate-g": ("estimate-g", "m.csv", FORCE_OPTION, *FAST),
    "force-option/plot-distance": ("plot", "distance", "--d0-count", "3", FORCE_OPTION, "--out", "d.csv", *FAST),
}

#: A measurement at d0 = 50 m: refused naming d0, or computed without a 5 mm grid up to 50 m.
#: At the default resolution (a 5 mm grid up to 50 m is ~10 000 distances: minutes).
FAR_MEASUREMENT = {
    "estimate-g": ("estimate-g", "m50.csv"),
    "plot-g-estimate": ("plot", "g-estimate", "--measurements", "m50.csv", "--out", "g.csv"),
    "plot-prediction-d0-max-50": ("plot", "prediction", "--d0-max", "50", "--samples", "2", "--out", "p.csv"),
}


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    d = tmp_path_factory.mktemp("resources")
    for name, (bars, points) in ROTOR_FILES.items():
        (d / f"{name}.toml").write_text(_setup_toml(bars, points), encoding="utf-8")
    shutil.copy(MEASUREMENTS_CSV, d / "m.csv")
    rows = MEASUREMENTS_CSV.read_text(encoding="utf-8").splitlines()
    cells = rows[1].split(",")
    cells[2] = "50"
    (d / "m50.csv").write_text("\n".join([rows[0], ",".join(cells), *rows[2:]]) + "\n", encoding="utf-8")
    return d


@pytest.fixture(scope="module")
def cli_runs(folder: Path) -> dict[str, Outcome]:
    jobs = {k: Job(args=a, cwd=folder, memory_limit=MEMORY_GUARD, timeout=TIMEOUT) for k, (a, _, _) in REFUSED.items()}
    jobs.update({k: Job(args=a, cwd=folder, memory_limit=MEMORY_GUARD, timeout=TIMEOUT) for k, a in QUICK_OK.items()})
    jobs.update({f"far/{k}": Job(args=a, cwd=folder, memory_limit=MEMORY_GUARD, timeout=TIMEOUT) for k, a in FAR_MEASUREMENT.items()})
    jobs["force-option/same-numbers-without"] = Job(args=("force", "--d0", "0.3", "--json", *FAST), cwd=folder)
    jobs["force-option/same-numbers-with"] = Job(args=("force", "--d0", "0.3", "--json", FORCE_OPTION, *FAST), cwd=folder)
    return run_all(jobs)


@pytest.mark.parametrize("case", list(REFUSED))
def test_an_oversized_request_is_refused_at_once_naming_the_cap(case: str, cli_runs: dict[str, Outcome]) -> None:
    _, names, caps = REFUSED[case]
    o = cli_runs[case]
    line = assert_user_error(o, *names, allowed=caps)
    if case.startswith("rotors/"):
        assert re.search(r"rotor|bars", line), line
    if case.startswith("samples/"):
        assert "2^20" in line or str(MAX_QMC_SAMPLES) in line, line
    assert o.elapsed < QUICK_SECONDS, o.describe()


@pytest.mark.parametrize("case", list(QUICK_OK))
def test_work_within_the_caps_finishes_quickly(case: str, cli_runs: dict[str, Outcome]) -> None:
    o = cli_runs[case]
    assert_success(o)
    assert o.elapsed < QUICK_SECONDS, o.describe()


def test_the_force_option_does_not_change_the_numbers(cli_runs: dict[str, Outcome]) -> None:
    without, with_force = cli_runs["force-option/same-numbers-without"], cli_runs["force-option/same-numbers-with"]
    assert_success(without)
    assert_success(with_force)
    assert without_meta(strict_json(without.stdout)) == without_meta(strict_json(with_force.stdout))


@pytest.mark.parametrize("case", list(FAR_MEASUREMENT))
def test_a_far_measurement_is_refused_or_cheap(case: str, cli_runs: dict[str, Outcome]) -> None:
    o = cli_runs[f"far/{case}"]
    assert not o.timed_out, o.describe()
    if o.returncode == 2:
        assert_user_error(o, "d0")
    else:
        assert_success(o)
    assert o.elapsed < QUICK_SECONDS, o.describe()


# --- the API ------------------------------------------------------------------------------------

_BARS_20 = ("s = paper_setup(); b = s.bars[0]; import dataclasses; "
            "bars = tuple(dataclasses.replace(b, length=0.02, width=0.005, height=0.005, mass=0.01, "
            "x=0.025 + 0.05 * i) for i in range({n})); t = Setup(detector=s.detector, bars=bars); "
            "sweep(t, 0.3, configs=['-'.join(['CW'] * {n})], harmonics=[2])")

#: A setup whose one rotor is a disc of radius 0.1 m with {n} holes of radius 1e-4 m (120 to a
#: ring, rings 0.3 mm apart: none overlap), 576 point masses each at the default resolution.
_HOLED = ("s = paper_setup(); holes = tuple(Hole(radius=1e-4, distance=0.01 + 3e-4 * (i // 120), "
          "angle_deg=3.0 * (i % 120)) for i in range({n})); c = Cylinder(radius=0.1, height=0.02, "
          "density=7800.0, x=s.detector.length / 2, holes=holes); "
          "t = Setup(detector=s.detector, bars=(), bodies=(c,)); ")

#: A resolution whose cylinder rule is 100 000 radial points by 100 000 per ring.
_HUGE_RULE = ("import dataclasses; r = dataclasses.replace(Resolution.default(), "
              "body=BodyRule(radial=AxisRule(100000, 1), azimuthal=100000)); ")

#: (statement, what the ValueError names). Each refusal must come within QUICK_SECONDS.
API_REFUSED: dict[str, tuple[str, str]] = {
    # Issue 23, item 1: the Rust body_field aborted on this rule.
    "points/body-field-huge-rule": (
        _HUGE_RULE + "body_field(Cylinder(radius=0.1, height=0.02, density=7800.0, x=0.0), "
        "([0.5], [0.0], [0.0]), resolution=r)", "resolution.body"),
    # Issue 23, item 2: 15 000 holes were 8.6e6 point masses, over the cap, and 260 s of work.
    "points/rotor-series-15000-holes": (_HOLED.format(n=15000) + "rotor_series(0.3, setup=t)", "bodies[0]"),
    # The sweep's own estimate counts them now (it counted bar points for every rotor); past
    # it (force) the engine's cap on point masses refuses them.
    "points/sweep-15000-holes": (
        _HOLED.format(n=15000) + "sweep(t, 0.3, configs=['CW'], harmonics=[2])", "interactions"),
    "points/sweep-15000-holes-forced": (
        _HOLED.format(n=15000) + "sweep(t, 0.3, configs=['CW'], harmonics=[2], force=True)",
        "bodies[0]"),
    "points/body-field-15000-holes": (
        _HOLED.format(n=15000) + "body_field(c, ([0.5], [0.0], [0.0]))", "body"),
    "rotors/setup-20-bars": (_BARS_20.format(n=20), "bars"),
    "rotors/load-setup-12": ("load_setup('r12.toml').configuration_names()", "bars"),
    "rotors/from-toml-mixed": ("Setup.from_toml(open('r10-mixed.toml').read()).configuration_names()", "rotor"),
    "harmonics/spectrum-1e9": ("spectrum(max_harmonic=10**9)", "max_harmonic"),
    "harmonics/sweep-range-1e7": ("sweep(d0=0.3, harmonics=range(1, 10**7))", "harmonic"),
    "distances/sweep-1e6": ("sweep(d0=np.linspace(0.3, 1.0, 10**6), configs=['CCW-CW'], harmonics=[2])", "d0"),
    "distances/distance-data-1e6": ("gravpy.plots.distance_data(d0=np.linspace(0.3, 0.6, 10**6))", "d0"),
    "distances/estimate-g-grid-1e6": ("estimate_g(read_measurements_csv('m.csv'), grid=np.linspace(0.3, 0.5, 10**6))", "grid"),
    "samples/synthetic-sweep-1e9": ("synthetic_sweep(42.65, 44819.0, 8e-8, points=10**9)", "points"),
    "samples/model-uncertainty-2^21": (f"model_uncertainty(d0=0.3, samples={2 * MAX_QMC_SAMPLES})", "samples"),
    "samples/field-1e7-points": ("field(np.zeros((10**7, 3)) + [0.5, 0.0, 0.0], d0=0.3)", "points"),
    "samples/jitter-1e15-s": ("simulate_jitter(duration=1e15)", "duration"),
}


@pytest.fixture(scope="module")
def api_runs(folder: Path) -> dict[str, Outcome]:
    jobs = {k: probe(s, cwd=folder, memory_limit=MEMORY_GUARD, timeout=TIMEOUT) for k, (s, _) in API_REFUSED.items()}
    jobs["far/estimate-g-50-m"] = probe(
        "estimate_g(read_measurements_csv('m50.csv'))",
        cwd=folder, memory_limit=MEMORY_GUARD, timeout=TIMEOUT)
    jobs["rotors/sweep-8-one-config"] = probe(
        f"sweep(load_setup('r8.toml'), 0.3, configs=['{ONE_CONFIG_8}'], harmonics=[2])",
        cwd=folder, memory_limit=MEMORY_GUARD, timeout=TIMEOUT)
    return run_all(jobs)


@pytest.mark.parametrize("case", list(API_REFUSED))
def test_an_oversized_api_request_raises_value_error_at_once(case: str, api_runs: dict[str, Outcome]) -> None:
    r = probe_result(api_runs[case])
    assert "ValueError" in r["mro"], r
    _, name = API_REFUSED[case]
    if case.startswith("rotors/"):
        assert re.search(r"rotor|bars", r["message"]) and str(MAX_ROTORS) in r["message"], r
    else:
        assert name in r["message"], r
    assert r["elapsed"] < QUICK_SECONDS, r


def test_an_api_measurement_at_50_m_is_refused_or_cheap(api_runs: dict[str, Outcome]) -> None:
    r = probe_result(api_runs["far/estimate-g-50-m"])
    assert r["raised"] is None or ("ValueError" in r["mro"] and "d0" in r["message"]), r
    assert r["elapsed"] < QUICK_SECONDS, r


def test_an_api_setup_at_the_rotor_cap_computes_one_configuration_quickly(api_runs: dict[str, Outcome]) -> None:
    r = probe_result(api_runs["rotors/sweep-8-one-config"])
    assert r["raised"] is None, r
    assert r["elapsed"] < QUICK_SECONDS, r

