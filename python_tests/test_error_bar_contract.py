"""The error bar as a contract (issue 23): over random setups at the default resolution, it
covers the error against a converged reference in every regime, and it is as tight as the
contract asks (a median bar/error of at most 10, at most 2 % of the bars over 1000 times).

The setups, references and figures are ``_error_bar_study.py``'s; ``benches/error_bar.py``
prints the same table over more setups. ``pytest -s`` shows it.
"""

from __future__ import annotations

import numpy as np
import pytest

import gravpy
from _error_bar_study import (
    MAX_FRACTION_ABOVE_1000,
    MAX_MEDIAN_RATIO,
    MIN_COVERAGE,
    Summary,
    format_summary,
    study,
    summarise,
)

#: Random setups of the contract, and their seed: fixed, so that the test is deterministic, and
#: not the seed the estimator was tuned on (23, the bench's table).
SETUPS = 50
SEED = 20261222
#: The line detector model and references of at most 512 angles keep the test within a minute
#: (a case that needs more angles is left undecided); ``benches/error_bar.py`` runs the 3d
#: model and 2048 angles.
BASE = gravpy.Resolution.default().replace(model="1d")
MOST_ANGLES = 512
#: Fewer decided entries or setups than these in a regime would make its coverage a coin toss
#: (mirror configurations are counted once; entries of one setup are not independent).
MIN_DECIDED = 40
MIN_SETUPS = 8


@pytest.fixture(scope="module")
def summary() -> Summary:
    """The study of the contract's setups, once for the module."""
    s = summarise(study(SETUPS, SEED, BASE, MOST_ANGLES))
    print("\n" + format_summary(s))
    return s


def test_the_default_error_bar_covers_every_regime(summary: Summary) -> None:
    for regime in summary.regimes:
        assert regime.decided >= MIN_DECIDED, (regime, format_summary(summary))
        assert regime.setups >= MIN_SETUPS, (regime, format_summary(summary))
        assert regime.covered >= MIN_COVERAGE, (regime, format_summary(summary))
    # An exactly zero harmonic (a symmetric rotor's odd one) carries a bar of exactly zero.
    assert summary.zeros > 0 and summary.zeros_with_a_bar == 0, format_summary(summary)


def test_the_default_error_bar_is_as_tight_as_the_contract_asks(summary: Summary) -> None:
    """6.7 and 1.3 % on this seed (11 and 3.9 % before the bars' cross-section was measured
    directly: docs/design.md#error-model, "The contract")."""
    assert summary.median_ratio <= MAX_MEDIAN_RATIO, format_summary(summary)
    assert summary.above_1000 <= MAX_FRACTION_ABOVE_1000, format_summary(summary)


def test_a_half_turn_symmetric_rotor_adds_nothing_to_odd_harmonics() -> None:
    """The paper's setup with bar 2 off-centre by 0.1 mm: bar 1's odd harmonics are exact
    zeros, so the odd bar is bar 2's own (issue 23: 1.27e-6 against an error of 4.7e-9)."""
    paper = gravpy.paper_setup()
    bar2 = paper.bars[1]
    setup = paper.replace(bars=(paper.bars[0], type(bar2)(**{**bar2.__dict__, "eccentricity_x": 1e-4})))
    r = gravpy.sweep(setup, [0.296], configs=["CCW-CW", "CCW-off", "off-CCW"], harmonics=[1, 2])
    assert r.gamma_error is not None
    ccw_cw, bar1_only, bar2_only = r.gamma_error[:, 0, 0]
    # Bar 1 alone: exactly zero, with a zero bar and no warning.
    assert r.gamma[1, 0, 0] == 0 and bar1_only == 0
    # Both: bar 2's bar alone, far below the even harmonic's.
    assert ccw_cw == bar2_only
    assert 0 < ccw_cw < 1e-3 * r.gamma_error[0, 1, 0] + 1e-3 * abs(r.gamma[0, 0, 0])
    prism = gravpy.sweep(setup, [0.296], configs=["CCW-CW"], harmonics=[1],
                         resolution=gravpy.Resolution.default().replace(bar_model="prism", angles=256),
                         error_bar=False)
    error = abs(complex(r.gamma[0, 0, 0]) - complex(prism.gamma[0, 0, 0]))
    assert error <= ccw_cw < 1000 * error


def test_odd_harmonics_of_symmetric_bars_are_zero_without_a_warning() -> None:
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error", gravpy.NumericalAccuracyWarning)
        r = gravpy.sweep(d0=[0.3, 0.5], harmonics=[1, 3, 5])
    assert r.gamma_error is not None
    assert np.all(r.gamma == 0) and np.all(r.gamma_error == 0)


def test_convergence_with_its_defaults_warns_only_about_the_resolution_under_study() -> None:
    """Issue 23: `gravpy convergence` warned that the bar reaches 3.3e-2, its coarsened
    variant's own bar, while its table showed at most 1.3e-4. The variants are comparisons."""
    import subprocess
    import sys
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error", gravpy.NumericalAccuracyWarning)
        rows = gravpy.convergence_study()
    assert max(r.max_rel_change for r in rows if r.axis != "coarsened") < 1e-3
    # An unconverged resolution under study is still warned about, from its own bar.
    coarse = gravpy.Resolution.default().replace(detector_length=gravpy.AxisRule(2, 2))
    with pytest.warns(gravpy.NumericalAccuracyWarning, match="discretisation"):
        gravpy.convergence_study(d0=(0.3,), configs=["CW-CCW"], harmonics=(2,), resolution=coarse)
    shown = subprocess.run([sys.executable, "-m", "gravpy", "convergence"], capture_output=True,
                           text=True, timeout=300)
    assert shown.returncode == 0, shown.stderr
    assert "warning" not in shown.stderr, shown.stderr


def _bar_over_error(setup: gravpy.Setup, d0: float, gap: float, harmonics: list[int], config: str,
                    base: gravpy.Resolution) -> tuple[np.ndarray, np.ndarray]:
    """The default bar over the error against the study's two references, and the references'
    own disagreement over the error, per harmonic."""
    from _error_bar_study import Case, reference_resolution

    def run(res: gravpy.Resolution, bar: bool) -> gravpy.SweepResult:
        return gravpy.sweep(setup, [d0], configs=[config], harmonics=harmonics, resolution=res,
                            force=True, error_bar=bar, threads=1)

    r = run(base, True)
    case = Case(setup, d0, gap, "one bar" if len(setup.bars) == 1 else "two bars")
    ref = [run(reference_resolution(base, case, k, 1024), False).gamma[0, :, 0] for k in (1, 2)]
    err = np.abs(r.gamma[0, :, 0] - ref[1])
    return r.gamma_error[0, :, 0] / err, np.abs(ref[0] - ref[1]) / err


def test_a_cross_section_of_one_point_on_one_axis_keeps_the_embedded_bar() -> None:
    """A hostile review's case outside the contract's draws: bars of 3 x 1 points across, whose
    one-point axis the first embedded rule keeps, so the cross-section check could not see it
    (the bar was 0.63 of the error at n = 8)."""
    detector = gravpy.paper_setup().detector
    bar = gravpy.Bar(length=0.3142, width=0.1206, height=0.1255, mass=3.214, x=0.6086, z=0.0,
                     phase_offset_deg=-2.746)
    setup = gravpy.Setup(detector=detector, bars=(bar,))
    base = gravpy.Resolution.default().replace(model="1d", bar_height=gravpy.AxisRule(1, 1))
    ratio, uncertain = _bar_over_error(setup, max(setup.min_distances()) + 0.684, 0.684, [6, 8, 10],
                                       "CCW", base)
    assert np.all(uncertain < 0.1), uncertain
    assert np.all(ratio >= 1.0), ratio


def test_near_contact_the_carrier_must_itself_be_resolved() -> None:
    """A hostile review's case: two bars 4.4 mm from the detector, where the carrier's share of
    the first embedded change fell under a tenth by coincidence while its X was an eighth of the
    full rule's (the bar was 0.91 of the error at n = 1)."""
    detector = gravpy.paper_setup().detector
    bars = (
        gravpy.Bar(length=0.07809647158291294, width=0.13318338433394164, height=0.048826605077236455,
                   mass=5.691518854571354, x=0.13433314745583635, z=0.0, phase_offset_deg=18.2548737344966),
        gravpy.Bar(length=0.1776798087066408, width=0.10270389605745377, height=0.09075605774636854,
                   mass=5.378591124488648, x=0.8656668525441636, z=0.012762073399136473,
                   phase_offset_deg=9.106773617207637, eccentricity_x=0.0019193684391002341),
    )
    setup = gravpy.Setup(detector=detector, bars=bars)
    ratio, uncertain = _bar_over_error(setup, 0.1129293371183934, 0.0044, list(range(1, 17)), "CCW-CCW",
                                       gravpy.Resolution.default().replace(model="1d"))
    assert uncertain[0] < 0.1 and ratio[0] >= 1.0, (ratio[0], uncertain[0])
