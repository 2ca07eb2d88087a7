"""The paper's Table 2: power-law exponents of |Gamma| over d0 = 300..600 mm (docs/design.md#distance-law, #reference-numbers)."""

from __future__ import annotations

import numpy as np
import pytest

import gravpy
from gravpy import PAPER_TABLE2, Table2Row

from _support import curve_fit_exponent, refined_exponent

OPPOSITE = ("CCW-CW", "CW-CCW")
SAME = ("CCW-CCW", "CW-CW")
SINGLE = ("CCW-off", "CW-off", "off-CCW", "off-CW")


def _by_key(rows: list[Table2Row]) -> dict[tuple[str, int], Table2Row]:
    return {(r.config, r.harmonic): r for r in rows}


def test_table2_has_every_paper_cell_once(table2_rows: list[Table2Row]) -> None:
    keys = [(r.config, r.harmonic) for r in table2_rows]
    assert len(keys) == 16
    assert len(set(keys)) == 16
    assert set(keys) == set(PAPER_TABLE2)


@pytest.mark.parametrize("key", sorted(PAPER_TABLE2), ids=lambda k: f"{k[0]}-n{k[1]}")
def test_table2_exponent_matches_paper(table2_rows: list[Table2Row], key: tuple[str, int]) -> None:
    row = _by_key(table2_rows)[key]
    assert row.exponent == pytest.approx(PAPER_TABLE2[key], abs=0.05)


def test_table2_fit_quality(table2_rows: list[Table2Row]) -> None:
    r2 = np.array([r.r2 for r in table2_rows])
    assert np.all(r2 >= 0.999), r2
    assert np.all(r2 < 1.0), "a fit of a real distance law is never exact"
    # Paper caption: average R^2 = 99.97 %.
    assert float(np.mean(r2)) == pytest.approx(0.9997, abs=1.5e-4)


def test_table2_prefactors_are_physical(table2_rows: list[Table2Row]) -> None:
    rows = _by_key(table2_rows)
    for n in (2, 4):
        # The opposite-direction pair adds in phase: twice a single bar (nearly equal bars).
        single = rows[("CCW-off", n)].gamma + rows[("off-CW", n)].gamma
        assert rows[("CCW-CW", n)].gamma == pytest.approx(single, rel=0.05)
        # The fitted law reproduces |Gamma| at 0.3 m (from an independent sweep) to a few %
        # (a power law is only approximately the distance law: 1.5 % at the grid's edge).
        r = gravpy.sweep(d0=0.3, configs=["CCW-CW"], harmonics=[n])
        law = rows[("CCW-CW", n)]
        assert law.gamma / 0.3**law.exponent == pytest.approx(abs(r.gamma[0, 0, 0]), rel=0.03)


def test_table2_time_reversed_pairs_are_identical(table2_rows: list[Table2Row]) -> None:
    """CW-CCW is CCW-CW run backwards in time (c -> conj c): same |Gamma|, same fit."""
    rows = _by_key(table2_rows)
    for a, b in [("CCW-CW", "CW-CCW"), ("CCW-CCW", "CW-CW"), ("CCW-off", "CW-off"), ("off-CCW", "off-CW")]:
        for n in (2, 4):
            assert rows[(a, n)].exponent == pytest.approx(rows[(b, n)].exponent, abs=1e-9)
            assert rows[(a, n)].gamma == pytest.approx(rows[(b, n)].gamma, rel=1e-9)


def test_same_direction_has_steeper_n2_law(table2_rows: list[Table2Row]) -> None:
    """Table 2: at n = 2 same-direction pairs fall faster (4.65) than opposite pairs (4.35);
    at n = 4 the order reverses (5.78 < 5.83)."""
    rows = _by_key(table2_rows)
    assert rows[("CCW-CCW", 2)].exponent - rows[("CCW-CW", 2)].exponent > 0.2
    assert rows[("CCW-CCW", 4)].exponent < rows[("CCW-CW", 4)].exponent


def test_loglog_fit_gives_visibly_different_exponents(
    table2_rows: list[Table2Row], table2_loglog_rows: list[Table2Row]
) -> None:
    nonlinear, loglog = _by_key(table2_rows), _by_key(table2_loglog_rows)
    assert set(nonlinear) == set(loglog)
    diffs = {k: abs(nonlinear[k].exponent - loglog[k].exponent) for k in nonlinear}
    assert max(diffs.values()) > 0.05, diffs
    for k in nonlinear:
        # The nonlinear fit minimises the linear-scale residual, on which R^2 is computed, so
        # no other law (the log-log one included) may have a better R^2.
        assert nonlinear[k].r2 >= loglog[k].r2 - 1e-12, k


def test_table2_exponents_match_curve_fit() -> None:
    """Every Table 2 row: the variable-projection exponent is the least-squares one to 1e-11
    (Newton on both parameters in extended precision, started from curve_fit's exponent), and
    agrees with a tightly converged scipy curve_fit to 1e-8.

    scipy cannot place the minimum more closely: its three solvers ("lm", "trf", "dogbox"),
    with or without the analytic Jacobian and even restarted from their own answer, all stop
    3e-9 to 6e-9 from the extended-precision minimum, on which this fit lands to 1e-14. So
    "the same exponents as curve_fit to 1e-9" holds against the minimum curve_fit approximates,
    not against curve_fit's own stopping point."""
    r = gravpy.sweep(d0=gravpy.TABLE2_DISTANCES, harmonics=[2, 4])
    rows = _by_key(gravpy.table2())
    for i, config in enumerate(r.configs):
        for j, n in enumerate(r.harmonics.tolist()):
            y = np.abs(r.gamma[i, j])
            a = rows[(config, n)].exponent
            a_cf = curve_fit_exponent(r.d0, y)
            assert a == pytest.approx(a_cf, abs=1e-8), (config, n)
            assert a == pytest.approx(refined_exponent(r.d0, y, a_cf), abs=1e-11), (config, n)


def test_import_and_table2_leave_scipy_matplotlib_and_tqdm_unimported() -> None:
    """The fast path: ``import gravpy`` and a whole ``gravpy table2 --model 1d`` run without
    importing numpy (gravpy.analysis.table2_plain), scipy, matplotlib or tqdm (they are imported
    only where used),
    multiprocessing and concurrent.futures (for workers and executors), or the other commands'
    modules and analyses (each command's run imports its own)."""
    import subprocess
    import sys

    code = (
        "import contextlib, io, sys\n"
        "heavy = ('numpy', 'scipy', 'matplotlib', 'tqdm', 'gravpy._engine.sweep',\n"
        "         'gravpy.analysis.paper', 'gravpy.analysis.fits', 'gravpy.analysis.estimate',\n"
        "         'gravpy.analysis.sdof', 'gravpy.analysis.uncertainty', 'gravpy.analysis.budget',\n"
        "         'gravpy.io.measurements', 'gravpy.io.sweeps', 'multiprocessing',\n"
        "         'concurrent.futures', 'gravpy.cli.plots', 'gravpy.cli.dynamics',\n"
        "         'gravpy.cli.analysis', 'gravpy.cli.convergence', 'gravpy.cli.setups')\n"
        "import gravpy\n"
        "print(sorted(m for m in heavy if m in sys.modules))\n"
        "from gravpy.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()) as out:\n"
        "    status = main(['table2', '--model', '1d'])\n"
        "assert status == 0 and 'CCW-CW' in out.getvalue(), out.getvalue()\n"
        "print(sorted(m for m in heavy if m in sys.modules))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.split("\n")[:2] == ["[]", "[]"], done.stdout + done.stderr
