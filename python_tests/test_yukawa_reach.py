"""The reach of a campaign for a Yukawa term (docs/design.md#yukawa-reach): at the reported
|alpha| the full model, refitted with G free, misfits the campaign by exactly k standard
deviations; repeats and the distance law scale it as they must; bad input is one line."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import gravpy
from gravpy import Yukawa, paper_setup
from gravpy.analysis.yukawa_reach import yukawa_reach

D0 = [0.30, 0.34, 0.38, 0.42]
CONFIGS = ["CW-CCW", "CCW-CCW"]


def test_at_the_reach_the_refitted_model_misfits_by_k() -> None:
    lam = 0.1
    reach = yukawa_reach(d0=D0, configs=CONFIGS, ranges=[lam], k=2.0)
    alpha = float(reach.alpha[0])
    assert 0 < alpha < 1
    # The full (nonlinear) model at that alpha, against Newton: G_i = |Gamma_Y| / |Gamma_N|
    # per measurement, G fitted as their mean (equal weights); the misfit in units of the
    # measurement's SU must be k.
    newton = gravpy.sweep(paper_setup(), D0, configs=CONFIGS, harmonics=[2], error_bar=False)
    yukawa = gravpy.sweep(paper_setup().replace(yukawa=Yukawa(alpha, lam)), D0, configs=CONFIGS,
                          harmonics=[2], error_bar=False)
    ratio = np.abs(yukawa.gamma[:, 0, :]) / np.abs(newton.gamma[:, 0, :])
    sigma = np.sqrt(0.0146**2 + 0.0014**2)
    chi = np.sqrt(np.sum(((ratio - ratio.mean()) / sigma) ** 2))
    assert abs(chi - 2.0) < 0.02, chi


def test_repeats_and_long_ranges_scale_the_reach() -> None:
    one = yukawa_reach(d0=D0, configs=CONFIGS, ranges=[0.1, 3.0, 10.0], model_su=0.0)
    four = yukawa_reach(d0=D0, configs=CONFIGS, ranges=[0.1], model_su=0.0, repeats=4)
    np.testing.assert_allclose(four.alpha[0], one.alpha[0] / 2, rtol=1e-12)
    # Far beyond the setup (1 + r/lambda) e^(-r/lambda) = 1 - r^2 / (2 lambda^2) + ...: G
    # absorbs the constant, so the reach grows as lambda^2.
    np.testing.assert_allclose(one.alpha[2] / one.alpha[1], (10.0 / 3.0) ** 2, rtol=0.02)
    assert one.best()[0] == 0.1


def test_a_range_far_below_the_gap_has_no_reach() -> None:
    reach = yukawa_reach(d0=D0, configs=CONFIGS, ranges=[1e-4, 0.1])
    assert np.isinf(reach.alpha[0]) and np.isfinite(reach.alpha[1])
    assert reach.records()[0]["alpha"] is None


@pytest.mark.parametrize("kwargs, field", [
    ({"d0": [0.3]}, "d0"),
    ({"d0": D0, "measurement_su": 0.0, "model_su": 0.0}, "measurement_su"),
    ({"ranges": [0.0]}, "ranges"),
    ({"ranges": [float("nan")]}, "ranges"),
    ({"repeats": 0}, "repeats"),
    ({"k": -1.0}, "k"),
    ({"d0": [0.1, 0.3]}, "d0"),  # the bars would hit the detector at 0.1 m
])
def test_bad_input_names_the_argument(kwargs: dict[str, object], field: str) -> None:
    with pytest.raises(ValueError, match=field):
        yukawa_reach(**kwargs)  # type: ignore[arg-type]


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "gravpy", *args], capture_output=True, text=True, timeout=300)


def test_the_command_prints_the_reach_and_refuses_bad_ranges() -> None:
    p = _cli("yukawa-reach", "--ranges", "0.03", "0.3", "3", "--d0", "0.3", "--d0", "0.4", "--json")
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert [round(r["range_m"], 6) for r in out["rows"]] == [0.03, 0.094868, 0.3]
    assert out["best"]["alpha"] == min(r["alpha"] for r in out["rows"] if r["alpha"] is not None)
    bad = _cli("yukawa-reach", "--ranges", "1", "0.1", "3")
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "--ranges" in bad.stderr


def test_a_campaign_of_measurements_uses_each_ones_uncertainty() -> None:
    campaign = gravpy.synthetic_campaign(8, seed=5).measurements
    reach = yukawa_reach(measurements=campaign, ranges=[0.1, 10.0])
    assert len(reach.points) == 8
    assert np.all(np.isfinite(reach.alpha)) and reach.alpha[0] < reach.alpha[1]
    # The statistical uncertainties of the synthetic fits are far below the planned 1.46 %,
    # so the measured campaign reaches further than a planned one at the same points with it.
    planned = yukawa_reach(d0=sorted({m.d0 for m in campaign}), configs=CONFIGS, ranges=[0.1])
    assert reach.alpha[0] < planned.alpha[0]
    with pytest.raises(ValueError, match="not both"):
        yukawa_reach(d0=D0, measurements=campaign)
