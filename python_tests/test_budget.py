"""The error budget of G (paper Table 1, Sec. MU)."""

from __future__ import annotations

import math

import pytest

from gravpy import Systematics, measurement_budget, paper_budget

#: Table 1's Delta G / G column (%), rows that contribute.
PAPER_SYSTEMATIC = [0.39, 0.01, 0.00, 0.98, 1.00, 0.14]
PAPER_STATISTICAL = [0.10, 0.00, 0.18, 0.00]


def test_rows_reproduce_table1() -> None:
    b = paper_budget()
    by_name = {(r.name, r.kind): r for r in b.rows}
    for r in b.rows:
        if r.paper_percent is None or r.contribution is None:
            continue
        if r.name == "Lock-in amplifier":
            # 0.01 % x 0.58 = 0.006 %, which the paper prints as 0.00 %.
            assert 100 * r.contribution == pytest.approx(0.0058, abs=1e-4)
            continue
        assert round(100 * r.contribution, 2) == pytest.approx(r.paper_percent, abs=1e-9), r.name
    d0 = by_name[("Transmitter/detector distance, d0", "systematic")]
    # 0.5 mm at 296 mm, scaled by the exponent 5.83 (Table 2): "0.17 %" and "0.98 %".
    assert d0.sensitivity == 5.83 and "0.17 %" in d0.standard_uncertainty
    phase = by_name[("Model parameter phase, arg(gamma)", "systematic")]
    assert phase.contribution is None and phase.standard_uncertainty == "0.24 deg"


def test_combined_uncertainty_is_that_of_table1() -> None:
    """Table 1: 1.46 % for one measurement and for all 28. The systematic part and the
    all-measurements combination give 1.46 %; with one measurement's statistical rows the
    root sum of squares of the rows is 1.48 % (the printed rows: 1.475 %), an upper bound of
    the paper's largest per-measurement value because the rows are per-row maxima."""
    b = paper_budget()
    d = b.to_dict()
    assert round(d["systematic"], 2) == 1.46
    assert round(d["combined_all"], 2) == 1.46
    assert d["combined_single"] == pytest.approx(1.46, abs=0.02)
    assert d["statistical_all"] == pytest.approx(0.02)
    # The RSS of the paper's printed rows.
    assert math.sqrt(sum(x * x for x in PAPER_SYSTEMATIC)) == pytest.approx(1.460, abs=5e-4)
    assert math.sqrt(sum(x * x for x in PAPER_SYSTEMATIC + PAPER_STATISTICAL)) == pytest.approx(1.475, abs=5e-4)
    # Expanded (k = 1.96) band: the paper's +-2.85 %.
    assert 100 * b.expanded() == pytest.approx(2.85, abs=0.03)


def test_combinations_follow_their_definitions() -> None:
    b = measurement_budget(d0=0.35, exponent=4.35, n_measurements=16)
    sys_ = math.sqrt(sum(r.contribution**2 for r in b.rows if r.kind == "systematic" and r.contribution))
    stat = math.sqrt(sum(r.contribution**2 for r in b.rows if r.kind == "statistical" and r.contribution))
    assert b.systematic == pytest.approx(sys_)
    assert b.statistical_single == pytest.approx(stat)
    assert b.combined_single == pytest.approx(math.hypot(sys_, stat))
    assert b.statistical_all_measurements == pytest.approx(stat / 4)
    assert b.combined_all == pytest.approx(math.hypot(sys_, stat / 4))


def test_distance_row_scales_with_exponent_and_distance() -> None:
    def d0_row(**kw: float) -> float:
        b = measurement_budget(**kw)  # type: ignore[arg-type]
        row = next(r for r in b.rows if r.kind == "systematic" and "distance" in r.name)
        assert row.contribution is not None
        return row.contribution

    base = d0_row(d0=0.3, exponent=4.0)
    assert d0_row(d0=0.3, exponent=6.0) == pytest.approx(1.5 * base)
    assert d0_row(d0=0.6, exponent=4.0) == pytest.approx(0.5 * base)
    quiet = measurement_budget(d0=0.3, exponent=5.0, systematics=Systematics(distance=0.0, crosstalk=0.0))
    assert quiet.systematic < 0.005


def test_table_prints_like_table1() -> None:
    text = paper_budget().table()
    for needle in ("Systematic errors", "Statistical errors", "Mechanical crosstalk",
                   "Single measurement", "All measurements (N = 28)", "1.46", "0.98"):
        assert needle in text


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(d0=0.0, exponent=5.0), "d0"),
        (dict(d0=0.3, exponent=-1.0), "exponent"),
        (dict(d0=0.3, exponent=5.0, q_rel_su=float("nan")), "q_rel_su"),
        (dict(d0=0.3, exponent=5.0, systematics=Systematics(crosstalk=-0.01)), "crosstalk"),
        (dict(d0=0.3, exponent=5.0, n_measurements=0), "n_measurements"),
    ],
)
def test_bad_values_name_the_field(kwargs: dict[str, object], match: str) -> None:
    with pytest.raises(ValueError, match=match):
        measurement_budget(**kwargs)  # type: ignore[arg-type]
