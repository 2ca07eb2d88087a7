"""Hostile cases, finite and strict outputs (issue 11, "What to build" 4): ``--json`` is strict
JSON for every command (null, never a bare NaN or Infinity), no NaN or infinity is printed as
a result, NaN uncertainties fail the quality criteria, the Nyquist harmonic is refused or
computed right, and a precision guard (on by default) refuses or warns where round-off or an
unconverged near-contact integral swamps the result."""

from __future__ import annotations

import dataclasses
import re
import shutil
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import gravpy
from gravpy import NumericalAccuracyWarning, PointBody, Resolution, Setup

from _hostile import (
    FAST,
    MEASUREMENTS_CSV,
    PRECISION_WORDS,
    SWEEP_CSV,
    WARNING_PREFIX,
    Job,
    Outcome,
    assert_success,
    assert_user_error,
    finite_numbers,
    max_harmonic,
    run,
    run_all,
    strict_json,
)

#: Every command with --json, on small inputs (the folder has sweep.csv, m.csv, one.csv:
#: one measurement, whose reduced chi^2 is undefined, and s1e300.csv: sigma = 1e300).
JSON_COMMANDS: dict[str, tuple[str, ...]] = {
    "table2": ("table2", "--d0-count", "3", *FAST),
    "force": ("force", "--d0", "0.3", *FAST),
    "force-error-estimate": ("force", "--d0", "0.3", "--config", "CCW-CW", "--error-estimate", *FAST),
    "spectrum": ("spectrum", "--max-harmonic", "6", *FAST),
    "uncertainty": ("uncertainty", "--samples", "2", "--d0", "0.3", "--config", "CCW-CW", "--harmonic", "2", "--qmc-resolution", "base", *FAST),
    "budget": ("budget",),
    "fit-sdof": ("fit-sdof", "sweep.csv"),
    "estimate-g": ("estimate-g", "m.csv", *FAST),
    "estimate-g-one-measurement": ("estimate-g", "one.csv", *FAST),
    "setup": ("setup",),
    "convergence": ("convergence", "--d0", "0.3", "--config", "CCW-CW", *FAST),
    "jitter": ("jitter", "--duration", "3000"),
    "modes": ("modes", "--d0", "0.3", *FAST),
    "energy": ("energy", "--d0", "0.3", *FAST),
    "plot-field": ("plot", "field", "--out", "f.csv", *FAST),
    "plot-spectrum": ("plot", "spectrum", "--max-harmonic", "6", "--out", "s.csv", *FAST),
    "plot-distance": ("plot", "distance", "--d0-count", "3", "--out", "d.csv", *FAST),
    "plot-phasors": ("plot", "phasors", "--out", "p.csv", *FAST),
    "plot-prediction": ("plot", "prediction", "--samples", "2", "--out", "pr.csv", *FAST),
    "plot-g-estimate": ("plot", "g-estimate", "--synthetic", "3", "--out", "g.csv", *FAST),
}

#: Inputs that overflow or are meaningless: refused naming the option, or strict and finite.
EXTREME_JSON: dict[str, tuple[tuple[str, ...], str]] = {
    "budget-exponent-1e308": (("budget", "--exponent", "1e308"), "exponent"),
    "budget-exponent-1e200": (("budget", "--exponent", "1e200"), "exponent"),
    "jitter-rms-1e308": (("jitter", "--rms-deg", "1e308", "--duration", "3000"), "rms-deg"),
    "fit-sdof-sigma-1e300": (("fit-sdof", "s1e300.csv"), "sigma"),
    "budget-gamma-su-1e308": (("budget", "--gamma-su", "1e308"), "gamma-su"),
    "estimate-g-k-1e308": (("estimate-g", "m.csv", "--k", "1e308", *FAST), "k"),
}

#: Agreement asked of a Nyquist harmonic computed from more angles with the one from twice
#: the angles (their own aliasing differs by ~3e-3 at 16 angles; today's error is 50 %).
NYQUIST_RTOL = 5e-3
NYQUIST_PHASE_TOL_DEG = 0.5

NYQUIST = {  # (at the Nyquist harmonic, the same from twice the angles)
    "force-64": (("force", "--d0", "0.3", "--config", "CCW-CW", "--harmonic", "32"),
                 ("force", "--d0", "0.3", "--config", "CCW-CW", "--harmonic", "32", "--angles", "128")),
    "force-16": (("force", "--d0", "0.3", "--config", "CW-CCW", "--harmonic", "8", *FAST),
                 ("force", "--d0", "0.3", "--config", "CW-CCW", "--harmonic", "8", *FAST, "--angles", "32")),
    "spectrum-64": (("spectrum", "--max-harmonic", "32"), ("spectrum", "--max-harmonic", "32", "--angles", "128")),
}

#: Far-field distances where round-off swamps the n = 2 and 4 results (they fall as d0^-6
#: and faster): refused, or printed with a precision warning.
FAR_FIELD = {
    "force-1e6": ("force", "--d0", "1e6"),
    "force-1e4": ("force", "--d0", "1e4", "--config", "CCW-CCW"),
    "force-1e6-json": ("force", "--d0", "1e6", "--json"),
    "table2-1e4-1e6": ("table2", "--d0-min", "1e4", "--d0-max", "1e6", "--d0-count", "5", *FAST),
    "energy-1e6": ("energy", "--d0", "1e6"),
}


def _sweep_with_sigma(sigma: str) -> str:
    rows = SWEEP_CSV.read_text(encoding="utf-8").splitlines()
    head = rows[0].split(",")
    k = head.index("sigma")
    out = [rows[0]]
    for r in rows[1:]:
        cells = r.split(",")
        cells[k] = sigma
        out.append(",".join(cells))
    return "\n".join(out) + "\n"


def _point_body_setup() -> Setup:
    det = gravpy.paper_setup().detector
    return Setup(detector=det, bars=(), bodies=(PointBody((0.01, -0.01), (0.0, 0.0), (0.0, 0.0), (0.5, 0.5), x=0.5),))


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    d = tmp_path_factory.mktemp("outputs")
    shutil.copy(SWEEP_CSV, d / "sweep.csv")
    shutil.copy(MEASUREMENTS_CSV, d / "m.csv")
    rows = MEASUREMENTS_CSV.read_text(encoding="utf-8").splitlines()
    (d / "one.csv").write_text("\n".join(rows[:2]) + "\n", encoding="utf-8")
    (d / "s1e300.csv").write_text(_sweep_with_sigma("1e300"), encoding="utf-8")
    (d / "s1e-300.csv").write_text(_sweep_with_sigma("1e-300"), encoding="utf-8")
    (d / "pb.toml").write_text(_point_body_setup().to_toml(), encoding="utf-8")
    return d


@pytest.fixture(scope="module")
def runs(folder: Path) -> dict[str, Outcome]:
    jobs = {f"json/{k}": Job(args=(*a, "--json"), cwd=folder) for k, a in JSON_COMMANDS.items()}
    jobs.update({f"extreme/{k}": Job(args=(*a, "--json"), cwd=folder) for k, (a, _) in EXTREME_JSON.items()})
    for k, (a, ref) in NYQUIST.items():
        jobs[f"nyquist/{k}"] = Job(args=(*a, "--json"), cwd=folder)
        jobs[f"nyquist-ref/{k}"] = Job(args=(*ref, "--json"), cwd=folder)
    jobs.update({f"far/{k}": Job(args=a, cwd=folder) for k, a in FAR_FIELD.items()})
    dmin = _point_body_setup().min_distances()[0]
    jobs["near/point-body-5um"] = Job(args=("force", "--setup", "pb.toml", "--d0", repr(dmin + 5e-6), "--harmonic", "2"), cwd=folder)
    jobs["near/control-0.3"] = Job(args=("force", "--d0", "0.3"), cwd=folder)
    jobs["human/estimate-g-one-measurement"] = Job(args=("estimate-g", "one.csv", *FAST), cwd=folder)
    jobs["human/fit-sdof-sigma-1e300"] = Job(args=("fit-sdof", "s1e300.csv"), cwd=folder)
    jobs["human/fit-sdof-sigma-1e-300"] = Job(args=("fit-sdof", "s1e-300.csv"), cwd=folder)
    jobs["human/budget-exponent-1e308"] = Job(args=("budget", "--exponent", "1e308"), cwd=folder)
    return run_all(jobs)


@pytest.mark.parametrize("case", list(JSON_COMMANDS))
def test_json_output_is_strict_and_finite(case: str, runs: dict[str, Outcome]) -> None:
    o = runs[f"json/{case}"]
    assert_success(o)
    value = strict_json(o.stdout)
    assert finite_numbers(value)
    if case == "estimate-g-one-measurement":
        assert value["chi2_reduced"] is None  # undefined for one measurement: null, not NaN


@pytest.mark.parametrize("case", list(EXTREME_JSON))
def test_an_overflowing_input_is_refused_or_gives_strict_finite_json(case: str, runs: dict[str, Outcome]) -> None:
    o = runs[f"extreme/{case}"]
    _, name = EXTREME_JSON[case]
    if o.returncode == 2:
        assert_user_error(o, name)
        return
    assert_success(o)
    value = strict_json(o.stdout)
    assert finite_numbers(value)
    if case == "fit-sdof-sigma-1e300":  # uncertainties that come out NaN fail the criteria
        assert value["quality"]["passed"] is False and value["quality"]["failures"], value["quality"]


_NON_FINITE_WORD = re.compile(r"\b(nan|inf|infinity)\b", re.IGNORECASE)


@pytest.mark.parametrize("case", ["estimate-g-one-measurement", "budget-exponent-1e308"])
def test_printed_results_have_no_nan_or_inf(case: str, runs: dict[str, Outcome]) -> None:
    o = runs[f"human/{case}"]
    if case.startswith("budget") and o.returncode == 2:
        assert_user_error(o, "exponent")
        return
    assert_success(o)
    assert not _NON_FINITE_WORD.search(o.stdout), o.stdout


@pytest.mark.parametrize("sigma", ["1e300", "1e-300"])
def test_a_fit_with_absurd_sigma_fails_its_quality_criteria_without_numpy_noise(sigma: str, runs: dict[str, Outcome]) -> None:
    o = runs[f"human/fit-sdof-sigma-{sigma}"]
    if o.returncode == 2:
        assert_user_error(o, "sigma")
        return
    assert_success(o)
    assert "quality criteria: FAILED" in o.stdout, o.stdout
    assert "encountered in" not in o.stderr, o.stderr  # numpy's RuntimeWarnings are not for users


@pytest.mark.parametrize("sigma", [1e300, 1e-300])
def test_api_fit_with_non_finite_uncertainties_fails_quality(sigma: float) -> None:
    data = gravpy.read_sweep_csv(SWEEP_CSV)
    assert data.sigma is not None
    try:
        extreme = dataclasses.replace(data, sigma=np.full_like(data.sigma, sigma))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            fit = gravpy.fit_sdof(extreme)
    except ValueError as e:
        assert "sigma" in str(e), e
        return
    sus = [fit.f0_hz_su, fit.q_su, fit.amplitude_su, fit.phase_deg_su, fit.chi2_reduced]
    degenerate = not all(np.isfinite(sus)) or min(sus[:4]) == 0.0
    assert not (degenerate and fit.quality.passed), (sus, fit.quality)


# --- the Nyquist harmonic -----------------------------------------------------------------------


def _nyquist_values(o: Outcome) -> list[tuple[float, float]]:
    value = strict_json(o.stdout)
    rows = value["results"]
    if "force_amplitude" in rows[0]:
        return [(r["force_amplitude"], r["force_phase_deg"]) for r in rows]
    return [(r["amplitude"], 0.0) for r in rows]


@pytest.mark.parametrize("case", list(NYQUIST))
def test_the_nyquist_harmonic_is_refused_or_computed_right(case: str, runs: dict[str, Outcome]) -> None:
    o, ref = runs[f"nyquist/{case}"], runs[f"nyquist-ref/{case}"]
    angles = 16 if case.endswith("-16") else 64
    if o.returncode == 2:
        assert_user_error(o, "harmonic", allowed=(str(max_harmonic(angles)),))
        return
    assert_success(o)
    assert_success(ref)
    # The Nyquist line only (lower spectrum lines differ by aliasing between the two counts).
    (a, p), (b, q) = _nyquist_values(o)[-1], _nyquist_values(ref)[-1]
    assert a == pytest.approx(b, rel=NYQUIST_RTOL, abs=0), (a, b)
    assert abs((p - q + 180) % 360 - 180) < NYQUIST_PHASE_TOL_DEG, (p, q)


def _coefficient(harmonic: int, angles: int, config: str = "CCW-CW") -> complex:
    r = gravpy.sweep(d0=0.3, configs=[config], harmonics=[harmonic],
                     resolution=Resolution.default().replace(angles=angles))
    return complex(r.coefficient[0, 0, 0])


@pytest.mark.parametrize("angles", [64, 16])
def test_api_nyquist_harmonic_is_refused_or_computed_right(angles: int) -> None:
    n = angles // 2
    try:
        got = _coefficient(n, angles)
    except ValueError as e:
        assert "harmonic" in str(e) and str(max_harmonic(angles)) in str(e), e
        return
    want = _coefficient(n, 2 * angles)
    assert abs(got - want) <= NYQUIST_RTOL * abs(want), (got, want)


def test_api_spectrum_to_the_nyquist_harmonic_is_refused_or_right() -> None:
    try:
        lines = gravpy.spectrum(max_harmonic=32)
    except ValueError as e:
        assert "max_harmonic" in str(e) and "31" in str(e), e
        return
    ref = gravpy.spectrum(max_harmonic=32, resolution=Resolution.default().replace(angles=128))
    assert lines[32].amplitude == pytest.approx(ref[32].amplitude, rel=NYQUIST_RTOL, abs=0)


def test_api_energy_flow_at_the_nyquist_harmonic_is_refused_or_right() -> None:
    res = Resolution.default().replace(angles=16)
    try:
        got = gravpy.energy_flow(d0=0.3, harmonic=8, resolution=res)
    except ValueError as e:
        assert "harmonic" in str(e) and "7" in str(e), e
        return
    want = gravpy.energy_flow(d0=0.3, harmonic=8, resolution=res.replace(angles=32))
    assert got.power == pytest.approx(want.power, rel=2 * NYQUIST_RTOL, abs=0)


# --- the precision guard ----------------------------------------------------------------------


def _warned_about_precision(o: Outcome) -> bool:
    return any(line.startswith(WARNING_PREFIX) and PRECISION_WORDS.search(line)
               for line in o.stderr.splitlines())


@pytest.mark.parametrize("case", list(FAR_FIELD))
def test_far_field_results_are_refused_or_warned_about(case: str, runs: dict[str, Outcome]) -> None:
    o = runs[f"far/{case}"]
    if o.returncode == 2:
        line = assert_user_error(o, "d0")
        assert PRECISION_WORDS.search(line), line
        return
    assert_success(o)
    assert _warned_about_precision(o), f"printed without a precision warning: {o.describe()}"
    if case.endswith("-json"):
        strict_json(o.stdout)


def test_a_point_body_5_um_from_the_detector_is_warned_about(runs: dict[str, Outcome]) -> None:
    o = runs["near/point-body-5um"]
    if o.returncode == 2:
        line = assert_user_error(o, "d0")
        assert PRECISION_WORDS.search(line), line
        return
    assert_success(o)
    assert _warned_about_precision(o), o.describe()


def test_the_paper_distance_is_not_warned_about(runs: dict[str, Outcome]) -> None:
    o = runs["near/control-0.3"]
    assert_success(o)
    assert o.stderr == "", o.stderr  # the guard must not cry wolf at the paper's own setup


def _api_guard(call: Any) -> None:
    """``call()`` raises ValueError naming d0, or warns (NumericalAccuracyWarning or another
    warning about precision)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            call()
        except ValueError as e:
            assert "d0" in str(e) and PRECISION_WORDS.search(str(e)), e
            return
    assert any(issubclass(w.category, NumericalAccuracyWarning) or PRECISION_WORDS.search(str(w.message))
               for w in caught), [str(w.message) for w in caught]


FAST_RES = Resolution.default().replace(angles=16)


def test_api_far_field_sweep_is_refused_or_warned() -> None:
    _api_guard(lambda: gravpy.sweep(d0=1e6, configs=["CW-CCW"], harmonics=[2], resolution=FAST_RES))


def test_api_far_field_table2_is_refused_or_warned() -> None:
    _api_guard(lambda: gravpy.table2(d0=np.geomspace(1e4, 1e6, 5), resolution=FAST_RES))


def test_api_near_contact_point_body_is_refused_or_warned() -> None:
    s = _point_body_setup()
    _api_guard(lambda: gravpy.sweep(s, d0=s.min_distances()[0] + 5e-6, harmonics=[2]))


def test_api_point_body_well_clear_is_not_warned_about() -> None:
    s = _point_body_setup()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        gravpy.sweep(s, d0=s.min_distances()[0] + 0.1, harmonics=[2])


def test_api_paper_distance_is_not_warned_about() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        gravpy.sweep(d0=[0.3, 1.0], harmonics=[2, 4])


# --- numbers in messages (issue 23, item 7) -----------------------------------------------------

#: The longest error line a value of any magnitude may give (a 1e-300 radius gave 1 090
#: characters: the number written out in full).
MAX_ERROR_LINE = 300


@pytest.mark.parametrize(("radius", "inner_radius"), [(1e-300, 0.5), (1e300, 2e300)])
def test_an_extreme_value_in_an_error_is_printed_short(radius: float, inner_radius: float, tmp_path: Path) -> None:
    """Values in messages are shown as %.6g (1e-300), never written out digit by digit."""
    body = gravpy.Cylinder(radius=0.05, height=0.01, density=1000.0, x=0.4)
    setup = dataclasses.replace(gravpy.paper_setup(), bodies=(body,))
    text = setup.to_toml().replace("radius = 0.05", f"radius = {radius!r}").replace(
        "inner_radius = 0.0", f"inner_radius = {inner_radius!r}")
    assert f"\nradius = {radius!r}" in text and f"inner_radius = {inner_radius!r}" in text
    (tmp_path / "s.toml").write_text(text, encoding="utf-8")
    o = run(Job(args=("setup", "--setup", "s.toml"), cwd=tmp_path))
    line = assert_user_error(o, "inner_radius")
    assert len(line) <= MAX_ERROR_LINE and f"{radius:.6g}" in line, line


@pytest.mark.parametrize("harmonic", [0, 32, 10**6])
def test_every_refused_harmonic_names_the_same_allowed_range(harmonic: int) -> None:
    """A harmonic below 1 and one at or past Nyquist are refused with the one range the sweep
    takes, 1 to angles/2 - 1 (the zero's message once said "1 to 32" for 64 angles)."""
    with pytest.raises(gravpy.errors.OutOfRangeError, match=r"from 1 to 31, below the Nyquist harmonic angles/2 = 32"):
        gravpy.sweep(d0=0.3, configs=["CCW-CW"], harmonics=[harmonic],
                     resolution=gravpy.Resolution.default().replace(angles=64))
