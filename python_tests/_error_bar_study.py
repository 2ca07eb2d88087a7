"""The error bar's contract, measured: random setups against converged references.

Shared by ``python_tests/test_error_bar_contract.py`` (which fails when a target slips) and
``benches/error_bar.py`` (which prints the table). Each setup is drawn at random (one or two
bars, a point cloud, or a cylinder with holes; a gap to contact from 2 mm to 5 m; every
configuration; n = 1..8), computed at a base resolution with its default error bar, and
compared with two references the study computes itself: exact prism bars and a detector,
bodies and turn refined twice and three times over. The two references' difference bounds the
reference's own error, and an entry counts only where that difference cannot change the
verdict (docs/design.md#error-model, "The contract").
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from dataclasses import dataclass
from typing import Optional

import numpy as np

import gravpy
from gravpy import AxisRule, Bar, BodyRule, Cylinder, Hole, NumericalAccuracyWarning, PointBody
from gravpy import Resolution, Setup
from gravpy.errors import OverlapError

#: The contract (issue 23): coverage per regime, and how tight the bar is.
MIN_COVERAGE = 0.95
MAX_MEDIAN_RATIO = 10.0
MAX_FRACTION_ABOVE_1000 = 0.02
#: A gap to contact below this is "near contact".
NEAR = 0.01
#: An entry is decided where the references' difference is below this fraction of the larger
#: of the error and the bar (coverage), or of the error (tightness).
DECIDED = 0.1

HARMONICS = tuple(range(1, 9))


@dataclass(frozen=True)
class Case:
    """One random setup at one distance."""

    setup: Setup
    d0: float
    gap: float
    kind: str


@dataclass
class Entries:
    """Every (setup, configuration, harmonic) entry of a study, flat."""

    error: np.ndarray  # |Gamma - reference|, kg/m^2
    bar: np.ndarray  # the default error bar, kg/m^2
    uncertainty: np.ndarray  # |reference - coarser reference|
    gamma: np.ndarray  # |Gamma|
    gap: np.ndarray  # m
    harmonic: np.ndarray
    body: np.ndarray  # a point cloud or a cylinder is among the rotors
    setup: np.ndarray  # which setup of the study

    @classmethod
    def concat(cls, parts: list["Entries"]) -> "Entries":
        return cls(*(np.concatenate([getattr(p, f.name) for p in parts])
                     for f in dataclasses.fields(cls)))


def _bar(rng: np.random.Generator, x: float, band: float) -> Bar:
    length = float(rng.uniform(0.1, 0.6))
    eccentric = rng.random() < 0.3
    return Bar(length=length, width=float(rng.uniform(0.02, 0.1)),
               height=float(rng.uniform(0.02, 0.1)), mass=float(rng.uniform(0.5, 10.0)), x=x,
               z=float(rng.choice([0.0, rng.uniform(-band, band)])),
               phase_offset_deg=float(rng.uniform(-90, 90)),
               eccentricity_x=float(10 ** rng.uniform(-4, -2)) if eccentric else 0.0)


def _points(rng: np.random.Generator, x: float, band: float) -> PointBody:
    count = int(rng.integers(2, 6))
    r = rng.uniform(0.02, 0.2, count)
    phi = rng.uniform(0, 2 * np.pi, count)
    return PointBody(tuple(r * np.cos(phi)), tuple(r * np.sin(phi)),
                     tuple(rng.uniform(-band, band, count)), tuple(rng.uniform(0.1, 1.0, count)),
                     x=x, phase_offset_deg=float(rng.uniform(0, 360)))


def _cylinder(rng: np.random.Generator, x: float) -> Cylinder:
    radius = float(rng.uniform(0.05, 0.2))
    holes = []
    for _ in range(int(rng.integers(0, 4))):
        hole = float(rng.uniform(0.005, 0.2 * radius))
        holes.append(Hole(radius=hole, distance=float(rng.uniform(hole, radius - 1.01 * hole)),
                          angle_deg=float(rng.uniform(0, 360)),
                          fill_density=float(rng.choice([0.0, 19300.0]))))
    # Holes that overlap each other are refused by the setup: keep those that do not.
    kept: list[Hole] = []
    for h in holes:
        def apart(o: Hole) -> bool:
            ax = h.distance * math.cos(math.radians(h.angle_deg)) - o.distance * math.cos(math.radians(o.angle_deg))
            ay = h.distance * math.sin(math.radians(h.angle_deg)) - o.distance * math.sin(math.radians(o.angle_deg))
            return math.hypot(ax, ay) > 1.01 * (h.radius + o.radius)
        if all(apart(o) for o in kept):
            kept.append(h)
    return Cylinder(radius=radius, height=float(rng.uniform(0.02, 0.08)),
                    density=float(rng.choice([2700.0, 7800.0, 19300.0])), x=x,
                    phase_offset_deg=float(rng.uniform(0, 360)), holes=tuple(kept))


def draw_case(rng: np.random.Generator) -> Case:
    """A random setup at a random distance: the gap to contact of its nearest rotor is
    log-uniform from 2 mm to 5 m."""
    detector = gravpy.paper_setup().detector
    # Rotor centres and point masses stay within the detector's height, so that the gap to
    # contact is the horizontal one (a body above the detector passes over it).
    band = 0.8 * detector.height / 2
    kind = str(rng.choice(["one bar", "two bars", "points", "cylinder"]))
    length = detector.length
    if kind == "one bar":
        setup = Setup(detector=detector, bars=(_bar(rng, float(rng.uniform(0.2, 0.8)) * length, band),))
    elif kind == "two bars":
        # Two bars whose swept volumes overlap are refused by the setup: draw the pair again
        # (only such a draw takes more numbers from rng, so other seeds keep their setups).
        for _ in range(100):
            half = float(rng.uniform(0.25, 0.45)) * length
            pair = (_bar(rng, length / 2 - half, band), _bar(rng, length / 2 + half, band))
            try:
                setup = Setup(detector=detector, bars=pair)
                break
            except OverlapError:
                continue
        else:
            raise AssertionError("no two bars apart in 100 draws")
    elif kind == "points":
        setup = Setup(detector=detector, bars=(), bodies=(_points(rng, float(rng.uniform(0.2, 0.8)) * length, band),))
    else:
        setup = Setup(detector=detector, bars=(), bodies=(_cylinder(rng, float(rng.uniform(0.2, 0.8)) * length),))
    gap = float(np.exp(rng.uniform(np.log(2e-3), np.log(5.0))))
    least = setup.min_distances()
    assert min(least) > 0, least
    d0 = max(least) + gap
    return Case(setup, d0, gap, kind)


def _finer(rule: AxisRule, cells: int, order: int = 0) -> AxisRule:
    return AxisRule(rule.cells * cells, rule.order + order)


def _turning_radii(setup: Setup) -> list[tuple[float, float]]:
    """Per rotor: the radius of the mass that makes its harmonics (a disc's holes; a bar's or
    a point cloud's whole extent), and its outer radius, m."""
    out = []
    for b in setup.bars:
        r = math.hypot(b.length / 2 + abs(b.eccentricity_x), b.width / 2 + abs(b.eccentricity_y))
        out.append((r, r))
    for body in setup.bodies:
        if isinstance(body, Cylinder):
            # Only its holes turn: the disc itself is the same at every angle.
            out.append((max((h.distance + h.radius for h in body.holes), default=0.0), body.radius))
        else:
            r = max(math.hypot(x, y) for x, y in zip(body.x_points, body.y_points))
            out.append((r, r))
    return out


def reference_angles(base: Resolution, case: Case, level: int, most: int = 2048) -> int:
    """Angles that resolve the turn of ``case`` to round-off, at most ``most`` (level 2: twice
    level 1). Mass at radius a whose rotor's outer radius is R at a gap g from the detector has
    harmonics decaying as (a / (R + g))^n."""
    decay = math.inf
    for (a, outer), least in zip(_turning_radii(case.setup), case.setup.min_distances()):
        if a > 0:
            decay = min(decay, math.log((outer + case.d0 - least) / a))
    if not math.isfinite(decay):
        return 2 * base.angles * level
    harmonics = 40.0 / decay
    angles = max(2 * base.angles, 2 ** math.ceil(math.log2(2.5 * harmonics)))
    return min(angles, most) * level


def reference_resolution(base: Resolution, case: Case, level: int, most_angles: int = 2048) -> Resolution:
    """A converged reference for ``base`` at ``case``: exact prism bars, the turn resolved to
    round-off, and the detector and bodies refined (level 2 further than level 1)."""
    k = level + 1
    # A disc's harmonics n >= 1 come from its holes (the disc is the same at every angle but
    # for its azimuthal steps, whose harmonics are multiples of their count): a modest refinement.
    # A hole's own rule takes the disc's radial order and a quarter of its azimuthal steps.
    body = BodyRule(radial=_finer(base.body.radial, 1, level - 1), azimuthal=base.body.azimuthal * k,
                    height=_finer(base.body.height, 1, 2 * level))
    return base.replace(
        bar_model="prism", angles=reference_angles(base, case, level, most_angles), body=body,
        detector_length=_finer(base.detector_length, k, level - 1),
        detector_width=_finer(base.detector_width, 1, level + 1),
        detector_height=_finer(base.detector_height, 1, level + 1),
    )


def _gamma(case: Case, res: Resolution, bar: bool) -> tuple[np.ndarray, Optional[np.ndarray]]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NumericalAccuracyWarning)
        r = gravpy.sweep(case.setup, [case.d0], harmonics=list(HARMONICS), resolution=res,
                         force=True, error_bar=bar)
    return r.gamma[:, :, 0], (None if r.gamma_error is None else r.gamma_error[:, :, 0])


def measure(case: Case, base: Resolution, most_angles: int = 2048, index: int = 0) -> Entries:
    """The entries of one case: the base's Gamma and bar against two references (angles of
    the first at most ``most_angles``: a case that needs more is left undecided). A
    configuration that repeats an earlier one's entries exactly (a mirror image) is left out."""
    gamma, bar = _gamma(case, base, True)
    assert bar is not None
    coarse, _ = _gamma(case, reference_resolution(base, case, 1, most_angles), False)
    fine, _ = _gamma(case, reference_resolution(base, case, 2, most_angles), False)
    rows = np.stack([np.abs(gamma), bar, np.abs(gamma - fine)], axis=1)
    keep = [c for c in range(rows.shape[0])
            if not any(np.array_equal(rows[c], rows[d]) for d in range(c))]
    gamma, bar, coarse, fine = gamma[keep], bar[keep], coarse[keep], fine[keep]
    size = gamma.size
    has_body = case.kind in ("points", "cylinder")
    return Entries(
        error=np.abs(gamma - fine).ravel(), bar=bar.ravel(),
        uncertainty=np.abs(fine - coarse).ravel(), gamma=np.abs(gamma).ravel(),
        gap=np.full(size, case.gap),
        harmonic=np.broadcast_to(np.asarray(HARMONICS), gamma.shape).ravel().copy(),
        body=np.full(size, has_body), setup=np.full(size, index),
    )


def study(setups: int, seed: int, base: Optional[Resolution] = None, most_angles: int = 2048) -> Entries:
    """``setups`` random cases from ``seed`` at resolution ``base`` (the default one)."""
    rng = np.random.default_rng(seed)
    base = Resolution.default() if base is None else base
    return Entries.concat([measure(draw_case(rng), base, most_angles, i) for i in range(setups)])


@dataclass(frozen=True)
class Regime:
    """Coverage over one regime's decided entries."""

    name: str
    decided: int
    setups: int  # distinct setups among the decided entries
    undecided: int
    covered: float


@dataclass(frozen=True)
class Summary:
    """The contract's figures."""

    regimes: tuple[Regime, ...]
    median_ratio: float
    above_1000: float
    ratios: int
    zeros: int  # exactly zero entries (a symmetric rotor's odd harmonics)
    zeros_with_a_bar: int  # of those, the ones whose bar is not exactly zero


def summarise(e: Entries) -> Summary:
    """Coverage per regime, the median bar/error ratio and the fraction of bars over 1000 times
    the error. An entry's coverage is decided where the references' difference is below
    ``DECIDED`` of the larger of its error and its bar; its ratio where it is below ``DECIDED``
    of the error. An exactly zero entry (its value and the reference's) is not counted in
    either: it is checked on its own, for a bar of exactly zero."""
    zero = (e.gamma == 0) & (e.error == 0)
    scale = np.maximum(e.error, e.bar)
    decided = (e.uncertainty <= DECIDED * scale) & ~zero
    covered = e.error <= e.bar
    regimes = []
    for name, where in (("gap < 1 cm", e.gap < NEAR), ("gap >= 1 cm", e.gap >= NEAR),
                        ("odd harmonics", e.harmonic % 2 == 1), ("bodies", e.body),
                        ("all", np.ones_like(e.body))):
        sel = decided & where
        regimes.append(Regime(name, int(sel.sum()), int(np.unique(e.setup[sel]).size),
                              int((~decided & ~zero & where).sum()),
                              float(covered[sel].mean()) if sel.any() else math.nan))
    has_ratio = decided & np.isfinite(e.bar) & (e.error > 0) & (e.uncertainty <= DECIDED * e.error)
    ratio = e.bar[has_ratio] / e.error[has_ratio]
    return Summary(tuple(regimes), float(np.median(ratio)) if ratio.size else math.nan,
                   float(np.mean(ratio > 1000)) if ratio.size else math.nan, int(ratio.size),
                   int(zero.sum()), int((zero & (e.bar != 0)).sum()))


def format_summary(s: Summary) -> str:
    """The table the bench prints and the test shows with ``-s``."""
    lines = [f"{'regime':<15} {'decided':>8} {'setups':>7} {'undecided':>10} {'covered':>9}"]
    for r in s.regimes:
        lines.append(f"{r.name:<15} {r.decided:>8} {r.setups:>7} {r.undecided:>10} "
                     f"{100 * r.covered:>8.1f}%")
    lines.append(f"median bar/error {s.median_ratio:.3g} over {s.ratios} entries; "
                 f"{100 * s.above_1000:.1f} % above 1000x")
    lines.append(f"exact zeros {s.zeros}, of which with a bar that is not zero: {s.zeros_with_a_bar}")
    return "\n".join(lines)
