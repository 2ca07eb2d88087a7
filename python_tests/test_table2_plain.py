"""The command line's Table 2 without numpy (gravpy.analysis.table2_plain): the same rows,
distances, warnings and refusals as the general path of a sweep and power-law fits."""

from __future__ import annotations

import contextlib
import io
import json
import warnings
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import gravpy
from gravpy.analysis.table2_plain import table2_distances
from gravpy.cli import main
from gravpy import NumericalAccuracyWarning


def _cli(*argv: str) -> tuple[int, str, list[str]]:
    out = io.StringIO()
    with warnings.catch_warnings(record=True) as caught, contextlib.redirect_stdout(out):
        warnings.simplefilter("always")
        status = main(list(argv))
    return status, out.getvalue(), [str(w.message) for w in caught
                                   if issubclass(w.category, NumericalAccuracyWarning)]


def _general_rows(resolution: gravpy.Resolution, d0: Any, **kw: Any) -> list[tuple[str, int, float, float, float]]:
    """Table 2 the general way: a sweep, then gravpy.fit_power_law on |Gamma| per row."""
    r = gravpy.sweep(d0=d0, harmonics=[2, 4], resolution=resolution, **kw)
    rows = []
    for i, config in enumerate(r.configs):
        for j, n in enumerate(r.harmonics.tolist()):
            fit = gravpy.fit_power_law(r.d0, np.abs(r.gamma[i, j]))
            rows.append((config, n, fit.exponent, fit.gamma, fit.r2))
    return rows


def test_the_command_line_rows_are_the_api_rows_and_the_general_path_s() -> None:
    """`gravpy table2 --json` gives gravpy.table2's rows bit for bit (one code path), and the
    sweep-and-fit path's to 1e-12 (it takes |Gamma| through numpy)."""
    res = gravpy.Resolution.default().replace(model="1d")
    status, text, caught = _cli("table2", "--model", "1d", "--json")
    assert status == 0 and caught == []
    out = json.loads(text)
    assert out["d0"] == gravpy.TABLE2_DISTANCES.tolist()
    cli = [(r["config"], r["harmonic"], r["exponent"], r["gamma"], r["r2"]) for r in out["rows"]]
    api = [(r.config, r.harmonic, r.exponent, r.gamma, r.r2) for r in gravpy.table2(resolution=res)]
    assert cli == api
    general = _general_rows(res, gravpy.TABLE2_DISTANCES)
    assert [row[:2] for row in cli] == [row[:2] for row in general]
    for mine, theirs in zip(cli, general):
        np.testing.assert_allclose(mine[2:], theirs[2:], rtol=1e-12, err_msg=str(mine[:2]))


@settings(max_examples=200, deadline=None)
@given(st.floats(0.05, 5.0), st.floats(1e-3, 10.0), st.integers(3, 400))
def test_the_distances_are_numpy_s_to_the_bit(d0_min: float, span: float, count: int) -> None:
    want = np.round(np.linspace(d0_min, d0_min + span, count), 12).tolist()
    assert table2_distances(d0_min, d0_min + span, count) == want


def test_a_warning_is_worded_as_the_sweep_s(capsys: pytest.CaptureFixture[str]) -> None:
    """An under-resolved Table 2 warns once (one stderr line after the table), with the
    sweep's words."""
    options = ["--detector-cells", "2", "--bar-cells", "2", "--d0-count", "5"]
    status, text, _ = _cli("table2", *options)
    lines = capsys.readouterr().err.strip().splitlines()
    assert status == 0 and "CCW-CW" in text and len(lines) == 1, lines
    default = gravpy.Resolution.default()
    res = default.replace(detector_length=gravpy.AxisRule(2, default.detector_length.order),
                          bar_length=gravpy.AxisRule(2, default.bar_length.order))
    with warnings.catch_warnings(record=True) as swept:
        warnings.simplefilter("always")
        gravpy.sweep(d0=np.round(np.linspace(0.3, 0.6, 5), 12), harmonics=[2, 4], resolution=res)
    messages = [str(w.message) for w in swept if issubclass(w.category, NumericalAccuracyWarning)]
    assert lines == [f"gravpy: warning: {m}" for m in messages]


def test_far_field_noise_is_refused_as_by_the_sweep(capsys: pytest.CaptureFixture[str]) -> None:
    """Round-off noise far out: the same refusal as the sweep's, one line and status 2; with
    --force the rows are reported."""
    status, _, _ = _cli("table2", "--d0-min", "5000", "--d0-max", "20000", "--d0-count", "4")
    assert status == 2
    line = capsys.readouterr().err.strip()
    with pytest.raises(gravpy.errors.GravpyError) as refused:
        gravpy.sweep(d0=[5000.0, 10000.0, 15000.0, 20000.0], harmonics=[2, 4])
    assert line == f"gravpy: error: {refused.value}"
    status, text, _ = _cli("table2", "--d0-min", "5000", "--d0-max", "20000", "--d0-count", "4",
                           "--force", "--json")
    assert status == 0 and len(json.loads(text)["rows"]) == 16


def test_values_without_a_bound_are_warned_about_as_by_the_sweep(
        tmp_path: Any, capsys: pytest.CaptureFixture[str]) -> None:
    """A point body beside the detector, nearer than half its node spacing at the nearest d0:
    the command line's Table 2 warns with the sweep's words (no error bound there)."""
    paper = gravpy.paper_setup()
    body = gravpy.PointBody((0.0073, -0.0073), (0.0, 0.0), (0.0, 0.0), (0.5, 0.5), x=0.5)
    setup = paper.replace(bars=(), bodies=(body,))  # no bar, which would hit the detector there
    path = tmp_path / "setup.toml"
    path.write_text(setup.to_toml(), encoding="utf-8")
    options = ["--setup", str(path), "--model", "1d", "--detector-cells", "2", "--detector-order",
               "3", "--d0-min", "0.0139", "--d0-max", "0.4", "--d0-count", "3", "--force"]
    status, _, _ = _cli("table2", *options)
    lines = capsys.readouterr().err.strip().splitlines()
    assert status == 0, lines
    res = gravpy.Resolution.default().replace(model="1d", detector_length=gravpy.AxisRule(2, 3))
    d0 = table2_distances(0.0139, 0.4, 3)
    with warnings.catch_warnings(record=True) as swept:
        warnings.simplefilter("always")
        gravpy.sweep(setup, d0, harmonics=[2, 4], resolution=res, force=True)
    messages = [str(w.message) for w in swept if issubclass(w.category, NumericalAccuracyWarning)]
    assert any("no numerical error bound" in m for m in messages), messages
    assert lines == [f"gravpy: warning: {m}" for m in messages]


def test_a_failing_fit_is_worded_by_the_general_path_without_a_warning() -> None:
    """n = 1 of symmetric bars is exactly zero, with a bar of exactly zero (issue 23: it used to
    warn that its bar reached inf of |Gamma|): the power-law fit fails with the general path's
    error, and the guard says nothing."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with pytest.raises(gravpy.errors.OutOfRangeError, match="finite and > 0 for a power-law fit"):
            gravpy.table2(harmonics=[1], force=True)
    assert [w for w in caught if issubclass(w.category, NumericalAccuracyWarning)] == []


def test_the_checks_come_in_the_sweep_s_order() -> None:
    """Work over the budget is refused before the threads or the harmonics are looked at, as
    by gravpy.sweep."""
    huge = gravpy.Resolution.default().replace(angles=2**16)
    for call in (lambda: gravpy.table2(resolution=huge, threads=0),
                 lambda: gravpy.sweep(d0=gravpy.TABLE2_DISTANCES, resolution=huge, threads=0)):
        with pytest.raises(gravpy.errors.TooLargeError):
            call()


def test_a_distance_beyond_the_float_range_is_refused_by_name(capsys: pytest.CaptureFixture[str]) -> None:
    status, _, _ = _cli("table2", "--d0-max", "1e300")
    assert status == 2
    assert capsys.readouterr().err.startswith("gravpy: error: d0 = inf is not allowed")
