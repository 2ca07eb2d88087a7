"""The error budget of G (paper Table 1 and Sec. "Measurement uncertainty").

G follows from Eq. 2 as G = |v_b0| omega0 / (Q_d |Gamma|), with |Gamma| ~ gamma / d0^a. A
first-order Taylor expansion with uncorrelated inputs (Sec. MU) gives relative contributions
Delta G / G = c_i u_i with sensitivities c = 1 for v_b0, omega0, Q_d and Gamma, and c = a (the
power-law exponent, Table 2) for the distance d0. Phase rows are listed but do not contribute:
G is the modulus.

Two combinations are reported, as in Table 1:

- **single measurement**: the root sum of squares of every systematic and statistical row;
- **all measurements**: the systematic rows (common to all measurements) with the statistical
  rows replaced by the statistical uncertainty of the weighted mean of all measurements
  ("Statistical errors of all measurements"; by default the single-measurement statistical
  part divided by sqrt(N)).

:func:`paper_budget` rebuilds Table 1 from its standard uncertainties. The paper's rows are the
largest value of each row over its 28 measurements (Table 1 caption) and its "single
measurement" value is the largest per-measurement combination (Sec. MU), so the root sum of
squares of the rows, which mixes several measurements' worst cases, is an upper bound of it:
see :attr:`Budget.combined_single` and the notes in :func:`paper_budget`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Literal, Optional

from .._engine.arguments import checked
from ..errors import OutOfRangeError

__all__ = [
    "BudgetRow",
    "Budget",
    "Systematics",
    "PAPER_SYSTEMATICS",
    "measurement_budget",
    "paper_budget",
]

Kind = Literal["systematic", "statistical"]


@dataclass(frozen=True)
class BudgetRow:
    """One row of the budget.

    Parameters
    ----------
    name : str
        What the row is.
    kind : {"systematic", "statistical"}
        Systematic rows are common to all measurements.
    standard_uncertainty : str
        The input's standard uncertainty as printed (e.g. ``"0.67 %"``, ``"0.20 mm"``).
    relative : float or None
        The input's relative standard uncertainty (fraction) that enters G, or ``None`` when
        the row does not contribute (phases, and the model inputs already in Gamma).
    sensitivity : float
        |d ln G / d ln x|: 1, or the power-law exponent for d0.
    note : str
        Where the row comes from.
    paper_percent : float or None
        The paper's Delta G / G (%) for comparison.
    """

    name: str
    kind: Kind
    standard_uncertainty: str
    relative: Optional[float] = None
    sensitivity: float = 1.0
    note: str = ""
    paper_percent: Optional[float] = None

    @property
    def contribution(self) -> Optional[float]:
        """Delta G / G of this row (fraction), or ``None``."""
        return None if self.relative is None else abs(self.sensitivity * self.relative)


def _rss(values: list[float]) -> float:
    return math.sqrt(sum(v * v for v in values))


@dataclass(frozen=True)
class Budget:
    """An error budget of G: its rows and their combinations (all fractions, not %).

    Parameters
    ----------
    rows : tuple of BudgetRow
    statistical_all : float, optional
        Relative statistical uncertainty of the mean of all measurements; default: the
        single-measurement statistical part over sqrt(n_measurements).
    n_measurements : int
        Measurements combined (the paper's 28).
    """

    rows: tuple[BudgetRow, ...]
    statistical_all: Optional[float] = None
    n_measurements: int = 1
    notes: tuple[str, ...] = field(default=())

    def _part(self, kind: Kind) -> float:
        return _rss([c for r in self.rows if r.kind == kind and (c := r.contribution) is not None])

    @property
    def systematic(self) -> float:
        """Root sum of squares of the systematic rows."""
        return self._part("systematic")

    @property
    def statistical_single(self) -> float:
        """Root sum of squares of one measurement's statistical rows."""
        return self._part("statistical")

    @property
    def statistical_all_measurements(self) -> float:
        """Statistical uncertainty of the mean of all measurements."""
        if self.statistical_all is not None:
            return self.statistical_all
        return self.statistical_single / math.sqrt(max(self.n_measurements, 1))

    @property
    def combined_single(self) -> float:
        """Combined standard uncertainty of G from one measurement (relative)."""
        return math.hypot(self.systematic, self.statistical_single)

    @property
    def combined_all(self) -> float:
        """Combined standard uncertainty of G from all measurements (relative)."""
        return math.hypot(self.systematic, self.statistical_all_measurements)

    def expanded(self, k: float = 1.96, single: bool = False) -> float:
        """Expanded uncertainty k * u (relative), the 95 % band for k = 1.96."""
        return k * (self.combined_single if single else self.combined_all)

    def to_dict(self) -> dict[str, Any]:
        """JSON form; every uncertainty in percent."""
        def pct(x: Optional[float]) -> Optional[float]:
            return None if x is None else 100.0 * x

        return {
            "rows": [
                {
                    "name": r.name,
                    "kind": r.kind,
                    "standard_uncertainty": r.standard_uncertainty,
                    "sensitivity": r.sensitivity,
                    "delta_g_percent": pct(r.contribution),
                    "paper_percent": r.paper_percent,
                    "note": r.note,
                }
                for r in self.rows
            ],
            "systematic": pct(self.systematic),
            "statistical_single": pct(self.statistical_single),
            "statistical_all": pct(self.statistical_all_measurements),
            "combined_single": pct(self.combined_single),
            "combined_all": pct(self.combined_all),
            "expanded_all_k1.96": pct(self.expanded()),
            "n_measurements": self.n_measurements,
            "notes": list(self.notes),
        }

    def table(self) -> str:
        """The budget printed like the paper's Table 1."""
        lines = [
            f"{'':<46} {'standard unc.':>22} {'c':>5} {'dG/G (%)':>9} {'paper':>7}",
        ]

        def fmt(x: Optional[float]) -> str:
            if x is None:
                return "-"
            p = 100.0 * x
            return "<0.01" if 0 < p < 0.005 else f"{p:.2f}"

        for kind, title in (("systematic", "Systematic errors"), ("statistical", "Statistical errors")):
            lines.append(title)
            for r in self.rows:
                if r.kind != kind:
                    continue
                paper = "-" if r.paper_percent is None else f"{r.paper_percent:.2f}"
                sens = "" if r.relative is None else f"{r.sensitivity:.2f}"
                lines.append(
                    f"  {r.name:<44} {r.standard_uncertainty:>22} {sens:>5} "
                    f"{fmt(r.contribution):>9} {paper:>7}"
                )
        lines.append(
            f"  {'Statistical errors of all measurements':<44} {'':>22} {'':>5} "
            f"{fmt(self.statistical_all_measurements):>9}"
        )
        lines.append("Combined error")
        lines.append(f"  {'Systematic part':<44} {'':>22} {'':>5} {fmt(self.systematic):>9}")
        lines.append(f"  {'Single measurement':<44} {'':>22} {'':>5} {fmt(self.combined_single):>9} {'1.46':>7}")
        lines.append(
            f"  {f'All measurements (N = {self.n_measurements})':<44} {'':>22} {'':>5} "
            f"{fmt(self.combined_all):>9} {'1.46':>7}"
        )
        lines.append(f"  {'95 % band of all (k = 1.96)':<44} {'':>22} {'':>5} {fmt(self.expanded()):>9} {'2.85':>7}")
        for n in self.notes:
            lines.append(f"note: {n}")
        return "\n".join(lines)


@dataclass(frozen=True)
class Systematics:
    """The systematic uncertainties of the measurement chain (Table 1, Sec. MU), fractions
    unless stated.

    Parameters
    ----------
    vibrometer : float
        Laser vibrometer amplitude, data sheet (0.67 %).
    vibrometer_factor : float
        Reduction because v_b0 is a linear combination of three laser signals (0.58).
    laser_misalignment : float
        Laser angular misalignment (up to 1 deg; 0.01 %).
    lockin : float
        Lock-in amplifier amplitude (0.01 %), reduced by ``vibrometer_factor`` as well.
    distance : float
        Transmitter/detector distance d0, m (0.5 mm: manual adjustment).
    crosstalk : float
        Mechanical crosstalk (1.00 %).
    """

    vibrometer: float = 0.0067
    vibrometer_factor: float = 0.58
    laser_misalignment: float = 0.0001
    lockin: float = 0.0001
    distance: float = 0.5e-3
    crosstalk: float = 0.01


#: The paper's values (Table 1, Sec. MU).
PAPER_SYSTEMATICS = Systematics()


def _check(name: str, value: float, low: float = 0.0, strict: bool = False) -> None:
    bad = not math.isfinite(value) or (value <= low if strict else value < low)
    if bad:
        op = ">" if strict else ">="
        raise OutOfRangeError(f"{name} = {value!r} is not allowed: it must be finite and {op} {low}")


@checked
def measurement_budget(
    *,
    d0: float,
    exponent: float,
    gamma_rel_su: float = 0.0014,
    gamma_phase_su_deg: Optional[float] = 0.24,
    amplitude_rel_su: float = 0.0010,
    q_rel_su: float = 0.0018,
    f0_rel_su: float = 0.000015 / 42.650759,
    d0_stat_su: float = 1e-6,
    phase_stat_su_deg: Optional[float] = 0.11,
    systematics: Systematics = PAPER_SYSTEMATICS,
    statistical_all: Optional[float] = None,
    n_measurements: int = 1,
    notes: tuple[str, ...] = (),
) -> Budget:
    """The budget of one measurement at distance ``d0`` (m) with power-law exponent ``a``.

    Parameters
    ----------
    d0 : float
        Distance, m (the distance rows are relative to it).
    exponent : float
        Power-law exponent a of |Gamma| at d0 (Table 2); the d0 rows are scaled by it.
    gamma_rel_su, gamma_phase_su_deg : float
        Model parameter uncertainties from the QMC (:func:`gravpy.model_uncertainty`).
    amplitude_rel_su, q_rel_su, f0_rel_su : float
        Statistical relative uncertainties of v_b0, Q_d and omega0 from the SDOF fit.
    d0_stat_su : float
        Statistical distance uncertainty, m (the positioning system: 1 um).
    phase_stat_su_deg : float, optional
        Statistical phase uncertainty at resonance (listed, does not contribute).
    systematics : Systematics
        The measurement chain's systematic uncertainties.
    statistical_all : float, optional
        Relative statistical uncertainty of the mean of all measurements.
    n_measurements : int
        Measurements combined.
    """
    _check("d0", d0, 0.0, strict=True)
    _check("exponent", exponent)
    for name, v in (
        ("gamma_rel_su", gamma_rel_su), ("amplitude_rel_su", amplitude_rel_su),
        ("q_rel_su", q_rel_su), ("f0_rel_su", f0_rel_su), ("d0_stat_su", d0_stat_su),
        ("systematics.vibrometer", systematics.vibrometer),
        ("systematics.vibrometer_factor", systematics.vibrometer_factor),
        ("systematics.laser_misalignment", systematics.laser_misalignment),
        ("systematics.lockin", systematics.lockin),
        ("systematics.distance", systematics.distance),
        ("systematics.crosstalk", systematics.crosstalk),
    ):
        _check(name, v)
    for name, opt in (("gamma_phase_su_deg", gamma_phase_su_deg),
                      ("phase_stat_su_deg", phase_stat_su_deg),
                      ("statistical_all", statistical_all)):
        if opt is not None:
            _check(name, opt)
    if isinstance(n_measurements, bool) or not isinstance(n_measurements, int) or n_measurements < 1:
        raise OutOfRangeError(f"n_measurements = {n_measurements!r} is not allowed: it must be an integer >= 1")
    s = systematics
    mm = 1e3
    phase = "-" if gamma_phase_su_deg is None else f"{gamma_phase_su_deg:.2f} deg"
    rows = (
        BudgetRow("Laser vibrometer amplitude", "systematic", f"{100 * s.vibrometer:.2f} %",
                  s.vibrometer, s.vibrometer_factor, "data sheet; three LDV signals combined", 0.39),
        BudgetRow("Laser angular misalignment", "systematic", f"{100 * s.laser_misalignment:.2f} %",
                  s.laser_misalignment, 1.0, "up to 1 deg", 0.01),
        BudgetRow("Lock-in amplifier", "systematic", f"{100 * s.lockin:.2f} %",
                  s.lockin, s.vibrometer_factor, "three lock-ins, as the LDVs", 0.00),
        BudgetRow("Transmitter/detector distance, d0", "systematic",
                  f"{s.distance * mm:.2f} mm = {100 * s.distance / d0:.2f} %",
                  s.distance / d0, exponent, f"manual adjustment, d0 = {d0 * mm:.0f} mm, x a", 0.98),
        BudgetRow("Mechanical crosstalk", "systematic", f"{100 * s.crosstalk:.2f} %",
                  s.crosstalk, 1.0, "estimate from chamber accelerations", 1.00),
        BudgetRow("Model parameter amplitude, |gamma|", "systematic", f"{100 * gamma_rel_su:.2f} %",
                  gamma_rel_su, 1.0, "Sobol QMC over the rows below", 0.14),
        BudgetRow("Model parameter phase, arg(gamma)", "systematic", phase, None, 1.0, "Sobol QMC"),
        BudgetRow("Transmitter/detector dimensions", "systematic", "0.01 mm", None, 1.0, "in gamma"),
        BudgetRow("Transmitter rotation centre x/z offset", "systematic", "0.20 mm", None, 1.0, "in gamma"),
        BudgetRow("Transmitter bar eccentricity", "systematic", "1.00 um", None, 1.0, "in gamma"),
        BudgetRow("Transmitter/detector angular misalignment", "systematic", "0.03 deg", None, 1.0, "in gamma"),
        BudgetRow("Transmitter/detector mass", "systematic", "100.00 mg", None, 1.0, "in gamma"),
        BudgetRow("Transmitter bar angle difference", "systematic", "0.10 deg", None, 1.0, "in gamma"),
        BudgetRow("Detector bending amplitude at resonance, v_b0", "statistical",
                  f"{100 * amplitude_rel_su:.2f} %", amplitude_rel_su, 1.0, "SDOF fit", 0.10),
        BudgetRow("Detector beam resonance frequency, omega0", "statistical",
                  f"{100 * f0_rel_su:.4f} %", f0_rel_su, 1.0, "SDOF fit", 0.0),
        BudgetRow("Detector beam phase shift at resonance", "statistical",
                  "-" if phase_stat_su_deg is None else f"{phase_stat_su_deg:.2f} deg", None, 1.0, "SDOF fit"),
        BudgetRow("Detector beam Q factor, Q_d", "statistical", f"{100 * q_rel_su:.2f} %",
                  q_rel_su, 1.0, "SDOF fit", 0.18),
        BudgetRow("Transmitter/detector distance, d0", "statistical",
                  f"{d0_stat_su * 1e6:.2f} um", d0_stat_su / d0, exponent, "positioning system, x a", 0.0),
    )
    return Budget(rows=rows, statistical_all=statistical_all, n_measurements=n_measurements, notes=notes)


def paper_budget() -> Budget:
    """Table 1 rebuilt from its standard uncertainties (Sec. MU, Table S1).

    The distance row is evaluated at the closest measured distance, d0 = 296 mm (Sec. 3),
    with the largest exponent, a = 5.83 (Table 2, n = 4): 0.5 mm / 296 mm = 0.17 % and
    Delta G / G = 0.98 %, the paper's values. The statistical error of all measurements is the
    paper's 0.02 %; N = 28.
    """
    notes = (
        "Rows are the largest value of each over the paper's 28 measurements (Table 1 caption); "
        "their root sum of squares is an upper bound of the largest single-measurement "
        "combination, which the paper reports as 1.46 % (Sec. MU).",
        "The printed rows give 1.460 % for the systematic part and 1.475 % with the "
        "single-measurement statistical rows (0.10 % and 0.18 %) included.",
        "Lock-in amplifier: 0.01 % x 0.58 = 0.006 % (the paper prints 0.00 %).",
    )
    return measurement_budget(
        d0=0.296, exponent=5.83, statistical_all=0.0002, n_measurements=28, notes=notes
    )
