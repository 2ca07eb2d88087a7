"""The Yukawa term of a setup (docs/design.md#yukawa-interaction): carried through the
dict and TOML forms, (1 + alpha) times Newton at a range far beyond the setup, and a range
too short for the quadrature refused in one line naming ``yukawa.range``."""

from __future__ import annotations

import numpy as np
import pytest

import gravpy
from gravpy import Resolution, Setup, Yukawa, paper_setup


def test_the_setup_carries_its_yukawa_term_through_dict_and_toml() -> None:
    setup = paper_setup().replace(yukawa=Yukawa(alpha=-0.25, range=0.05))
    assert setup.to_dict()["yukawa"] == {"alpha": -0.25, "range": 0.05}
    assert Setup.from_dict(setup.to_dict()) == setup
    assert Setup.from_toml(setup.to_toml()) == setup
    assert "[yukawa]" in setup.to_toml()
    assert "yukawa" not in paper_setup().to_dict()


def test_a_long_range_multiplies_newton_by_one_plus_alpha() -> None:
    alpha, d0 = 0.4, [0.3, 0.45]
    res = Resolution.default()
    newton = gravpy.sweep(paper_setup(), d0, resolution=res, error_bar=False)
    # lambda = 1e6 m: (1 + r/lambda) e^(-r/lambda) = 1 to 1e-12 over a metre.
    yukawa = gravpy.sweep(
        paper_setup().replace(yukawa=Yukawa(alpha, 1e6)), d0, resolution=res, error_bar=False
    )
    np.testing.assert_allclose(yukawa.gamma, (1 + alpha) * newton.gamma, rtol=1e-6)
    np.testing.assert_allclose(yukawa.bar_coefficients, (1 + alpha) * newton.bar_coefficients,
                               rtol=1e-6, atol=1e-6 * np.abs(newton.bar_coefficients).max())


@pytest.mark.parametrize("value", [0.0, -1.0, float("inf"), float("nan")])
def test_a_bad_range_is_a_one_line_error_naming_it(value: float) -> None:
    with pytest.raises(ValueError) as info:
        Yukawa(alpha=1.0, range=value)
    message = str(info.value)
    assert message.startswith("yukawa.range") and "\n" not in message


def test_a_range_the_rules_cannot_resolve_is_refused_in_one_line() -> None:
    setup = paper_setup().replace(yukawa=Yukawa(alpha=1.0, range=1e-6))
    with pytest.raises(ValueError) as info:
        gravpy.sweep(setup, 0.3, error_bar=False)
    message = str(info.value)
    assert message.startswith("yukawa.range = ") and "at least" in message, message
    assert "\n" not in message


def test_body_field_of_a_point_mass_has_the_yukawa_factor() -> None:
    # One point mass: g = G m / r^2 (1 + alpha (1 + r/lambda) e^(-r/lambda)), towards it.
    mass, alpha, lam = 2.0, 0.8, 0.3
    body = gravpy.PointBody((0.0,), (0.0,), (0.0,), (mass,), x=0.0)
    r = np.array([0.1, 0.5, 2.0])
    g = gravpy.body_field(body, (r, 0.0, 0.0), yukawa=Yukawa(alpha, lam))
    exact = -gravpy.G_CODATA_2018 * mass / r**2 * (1 + alpha * (1 + r / lam) * np.exp(-r / lam))
    np.testing.assert_allclose(g[0], exact, rtol=1e-14)


def test_a_range_just_above_the_shortest_runs_with_its_error_bar() -> None:
    # The error bar's coarser embedded rules may not resolve the range the user's rule does:
    # they are not refused, their larger indicator is the point.
    with pytest.raises(ValueError) as info:
        gravpy.sweep(paper_setup().replace(yukawa=Yukawa(1.0, 1e-6)), 0.3)
    shortest = float(str(info.value).split("at least ")[1].split(" m")[0])
    setup = paper_setup().replace(yukawa=Yukawa(1.0, 1.2 * shortest))
    result = gravpy.sweep(setup, 0.3, harmonics=[2])
    assert result.gamma_error is not None and np.all(np.isfinite(result.gamma_error))


def _cli(*args: str) -> "subprocess.CompletedProcess[str]":
    import subprocess
    import sys

    return subprocess.run([sys.executable, "-m", "gravpy", *args], capture_output=True, text=True, timeout=120)


def test_every_command_takes_yukawa_and_records_it() -> None:
    import json

    newton = json.loads(_cli("force", "--d0", "0.3", "--harmonic", "2", "--config", "CW-CCW", "--json").stdout)
    p = _cli("force", "--d0", "0.3", "--harmonic", "2", "--config", "CW-CCW", "--yukawa", "0.5,1e6", "--json")
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    ratio = out["results"][0]["gamma_abs"] / newton["results"][0]["gamma_abs"]
    assert abs(ratio - 1.5) < 1e-6
    # The provenance names the interaction.
    assert out["meta"]["setup"]["yukawa"] == {"alpha": 0.5, "range": 1e6}


@pytest.mark.parametrize("value", ["1,0", "1,-2", "nan,0.1", "1", "a,b", "1,2,3", "1,inf"])
def test_a_bad_yukawa_option_is_one_line_and_exit_2(value: str) -> None:
    p = _cli("force", "--d0", "0.3", "--yukawa", value)
    assert p.returncode == 2 and p.stderr.count("\n") == 1 and "--yukawa" in p.stderr, p.stderr
