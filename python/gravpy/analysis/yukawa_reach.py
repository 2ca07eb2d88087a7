"""What a dynamic-gravity experiment can exclude of a Yukawa term (docs/design.md#yukawa-reach).

A Yukawa term V = -G m1 m2 / r (1 + alpha e^(-r/lambda)) changes each measured |Gamma| by the
factor 1 + alpha f(lambda, d0) to first order, f = Re(Gamma_1 / Gamma_N) - 1 with Gamma_1 the
coefficient at alpha = 1 (the sum is linear in alpha). G is fitted from the same data, so
the part of alpha f that is the same at every measurement is absorbed by G: only the
variation of f across the campaign (configurations and distances) is seen. With independent
relative uncertainties s_i per measurement (the campaign's, divided by the repeats, and the
model's, in quadrature), the least-squares estimate of alpha with G free has the standard
uncertainty 1 / sqrt(S), S = sum_i (f_i - f_w)^2 / s_i^2, f_w the weighted mean, and the
reach at coverage k is |alpha| = k / sqrt(S): larger values are excluded.

Gamma_1 and Gamma_N are computed at the same resolution, fine enough for the range (its
point spacing at most twice lambda), so that their quadrature errors cancel in the ratio. A
range far below the smallest gap between a rotor and the detector (lambda < gap / 40, where
e^(-gap/lambda) < 5e-18 is below the sum's rounding), or one whose variation of f is within
three times the ratio's numerical error bar, has no reach: |alpha| is infinite (null in
records).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from .. import _gravpy
from .._engine.arguments import checked
from .._engine.arrays import FloatArray
from .._engine.resolution import AxisRule, BodyRule, Resolution
from .._engine.setups import Cylinder, Setup, Yukawa, paper_setup
from .._engine.sweep import sweep
from ..errors import InvalidValueError, OutOfRangeError
from .uncertainty import two_bar_configurations

if TYPE_CHECKING:
    from .estimate import Measurement

__all__ = ["YukawaReach", "yukawa_reach", "DEFAULT_RANGES", "NO_REACH_GAPS"]

#: Ranges of the reach by default, m: 1 mm to 100 m, four per decade.
DEFAULT_RANGES: FloatArray = np.round(np.logspace(-3, 2, 21), 15)

#: Below gap / NO_REACH_GAPS the Yukawa part is under e^-40 of Newton's: no reach.
NO_REACH_GAPS = 40.0


@dataclass(frozen=True)
class YukawaReach:
    """The |alpha| a campaign excludes at each range, with G fitted.

    Attributes
    ----------
    ranges : ndarray
        lambda, m.
    alpha : ndarray
        The smallest |alpha| excluded at coverage ``k`` at each range (inf: no reach).
    sensitivity : ndarray, shape (range, measurement)
        f = Re(Gamma_1 / Gamma_N) - 1 of each measurement (0 where there is no reach).
    numerics_limited : ndarray of bool
        True where the variation of f is within three times its numerical error bar: the
        reach there is hidden by the resolution, not by the physics (a finer ``resolution``
        may show it).
    points : tuple of (config, harmonic, d0)
        The campaign's measurements.
    model_su, repeats, k
        The model's relative uncertainty, the repeats per point and the coverage factor.
    """

    ranges: FloatArray
    alpha: FloatArray
    sensitivity: FloatArray
    numerics_limited: npt.NDArray[np.bool_]
    points: tuple[tuple[str, int, float], ...]
    model_su: float
    repeats: int
    k: float

    def best(self) -> tuple[float, float]:
        """(lambda, |alpha|) where the campaign reaches furthest."""
        i = int(np.argmin(self.alpha))
        return float(self.ranges[i]), float(self.alpha[i])

    def records(self) -> list[dict[str, Any]]:
        """One row per range: ``range_m``, ``alpha`` (null where there is no reach) and
        ``limited_by`` (``"numerics"`` where the resolution hides the reach, else null)."""
        return [{"range_m": float(r), "alpha": float(a) if math.isfinite(a) else None,
                 "limited_by": "numerics" if hidden else None}
                for r, a, hidden in zip(self.ranges, self.alpha, self.numerics_limited)]


def _cells_for(size: float, rule: AxisRule, spacing: float) -> AxisRule:
    """``rule`` with enough cells that ``size`` is sampled at most ``spacing`` apart."""
    cells = max(rule.cells, math.ceil(size / (spacing * rule.order)))
    return AxisRule(cells, rule.order)


def _resolution_for(setup: Setup, lam: float, base: Resolution) -> Resolution:
    """``base`` refined where its point spacing exceeds twice ``lam`` (the engine's
    RANGE_PER_SPACING = 0.5), with a 1 % margin."""
    h = 1.98 * lam
    d = setup.detector
    changes: dict[str, Any] = {"detector_length": _cells_for(d.length, base.detector_length, h)}
    if base.model == "3d":
        changes["detector_width"] = _cells_for(d.width, base.detector_width, h)
        changes["detector_height"] = _cells_for(d.height, base.detector_height, h)
    if setup.bars:
        changes["bar_length"] = _cells_for(max(b.length for b in setup.bars), base.bar_length, h)
        changes["bar_width"] = _cells_for(max(b.width for b in setup.bars), base.bar_width, h)
        changes["bar_height"] = _cells_for(max(b.height for b in setup.bars), base.bar_height, h)
    cylinders = [b for b in setup.bodies if isinstance(b, Cylinder)]
    if cylinders:
        body = base.body
        radius = max(c.radius - c.inner_radius for c in cylinders)
        rim = max(c.radius for c in cylinders)
        changes["body"] = BodyRule(
            _cells_for(radius, body.radial, h),
            max(body.azimuthal, math.ceil(2 * math.pi * rim / h)),
            _cells_for(max(c.height for c in cylinders), body.height, h),
        )
    return base.replace(**changes)


@checked
def yukawa_reach(
    setup: Optional[Setup] = None,
    d0: Union[float, Sequence[float], FloatArray, None] = None,
    *,
    measurements: Optional[Sequence["Measurement"]] = None,
    configs: Optional[Sequence[str]] = None,
    harmonic: int = 2,
    ranges: Union[Sequence[float], FloatArray, None] = None,
    measurement_su: float = 0.0146,
    model_su: float = 0.0014,
    repeats: int = 1,
    k: float = 1.96,
    resolution: Optional[Resolution] = None,
    threads: Optional[int] = None,
) -> YukawaReach:
    """The |alpha| of a Yukawa term that a campaign of |Gamma| measurements excludes, G free.

    Parameters
    ----------
    setup : Setup, optional
        The experiment (default: the paper's); its own Yukawa term, if any, is replaced.
    d0 : float or sequence of float, optional
        A planned campaign: the distances to measure, m, each in every configuration of
        ``configs`` at ``harmonic``, each with ``measurement_su``.
    measurements : sequence of Measurement, optional
        A campaign (``gravpy.read_measurements_csv``, ``gravpy.synthetic_campaign``): each
        measurement's configuration, harmonic and d0, and its own statistical uncertainty of G
        from :func:`gravpy.estimate_g`, which carries the measurement chain's budget. Without
        it and without ``d0``: the synthetic campaign ``gravpy.synthetic_campaign(28)``. The
        systematic part of the budget is common to all measurements and rescales G, which is
        free; it is not counted.
    configs : sequence of str, optional
        A planned campaign's configurations (default: the four in which both bars turn).
    harmonic : int
        A planned campaign's harmonic (default 2).
    ranges : sequence of float, optional
        lambda, m (default: :data:`DEFAULT_RANGES`, 1 mm to 100 m).
    measurement_su : float
        Relative standard uncertainty of one measurement of |Gamma| (default 1.46 %, the
        paper's combined uncertainty of one G measurement, Table 1).
    model_su : float
        Relative standard uncertainty of the model (default 0.14 %, Sec. MU), taken as
        independent between measurements.
    repeats : int
        Measurements per configuration and distance (they divide the measurement's variance).
    k : float
        Coverage factor (1.96: 95 % for one parameter).
    resolution : Resolution, optional
        Base resolution (default: :meth:`Resolution.default`), refined per range as needed.
    threads : int, optional

    Returns
    -------
    YukawaReach
    """
    s = setup if setup is not None else paper_setup()
    lams = DEFAULT_RANGES if ranges is None else np.atleast_1d(np.asarray(ranges, dtype=np.float64))
    for name, value, low in (("measurement_su", measurement_su, 0.0), ("model_su", model_su, 0.0), ("k", k, 0.0)):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not (math.isfinite(value) and value >= low):
            raise OutOfRangeError(f"{name} = {value!r} is not allowed: it must be finite and >= {low:g}")
    if isinstance(repeats, bool) or not isinstance(repeats, int) or not 1 <= repeats <= 10**6:
        raise OutOfRangeError(f"repeats = {repeats!r} is not allowed: it must be an integer from 1 to 1e6")
    if lams.ndim != 1 or lams.size == 0 or lams.size > 200 or not np.all(np.isfinite(lams) & (lams > 0)):
        raise OutOfRangeError("ranges must be 1 to 200 finite ranges > 0 m")
    newton_setup = dataclasses.replace(s, yukawa=None)
    if d0 is not None and measurements is not None:
        raise InvalidValueError("give d0 (a planned campaign) or measurements (a campaign), not both")
    if d0 is not None:
        distances = np.atleast_1d(np.asarray(d0, dtype=np.float64))
        names = list(configs) if configs is not None else two_bar_configurations(s)
        if distances.ndim != 1 or distances.size < 2:
            raise InvalidValueError("d0 must name at least two distances: with one, G absorbs any Yukawa term")
        if measurement_su == 0 and model_su == 0:
            raise OutOfRangeError("measurement_su and model_su are both 0: a campaign without uncertainty excludes everything")
        points = [(c, int(harmonic), float(x)) for c in names for x in distances]
        variances = np.full(len(points), measurement_su**2 / repeats + model_su**2)
    else:
        from .estimate import estimate_g, synthetic_campaign

        campaign = list(measurements) if measurements is not None else \
            list(synthetic_campaign(28, setup=newton_setup).measurements)
        if len({(m.config, m.harmonic, m.d0) for m in campaign}) < 2:
            raise InvalidValueError("measurements must hold at least two different points: with one, "
                                    "G absorbs any Yukawa term")
        estimate = estimate_g(campaign, newton_setup, gamma_rel_su=model_su, resolution=resolution,
                              threads=threads)
        points = [(m.config, int(m.harmonic), float(m.d0)) for m in campaign]
        # The statistical part is each measurement's own; the model's is added as independent.
        variances = np.array([v.statistical**2 / repeats + model_su**2 for v in estimate.values])
        distances = np.unique([p[2] for p in points])
        names = sorted({p[0] for p in points})
    weights = 1.0 / variances
    for x in distances:
        newton_setup.check_distance(float(x))  # a rotor that would hit the detector, first
    base = resolution if resolution is not None else Resolution.default()
    gap = min(min(row) for row in _gravpy.clearances(newton_setup.to_dict(), [float(x) for x in distances]))
    harmonics = sorted({p[1] for p in points})
    where = [(names.index(c), harmonics.index(h), int(np.searchsorted(distances, x))) for c, h, x in points]
    f = np.zeros((lams.size, len(points)))
    alpha = np.full(lams.size, math.inf)
    hidden = np.zeros(lams.size, dtype=bool)
    for i, lam in enumerate(lams):
        if lam < gap / NO_REACH_GAPS:
            continue
        res = _resolution_for(newton_setup, float(lam), base)
        kwargs: dict[str, Any] = dict(configs=names, harmonics=harmonics, resolution=res, threads=threads)
        newton = sweep(newton_setup, distances, **kwargs)
        yukawa = sweep(dataclasses.replace(newton_setup, yukawa=Yukawa(1.0, float(lam))), distances, **kwargs)
        pick = tuple(np.array(where).T)
        g_n, g_y = newton.gamma[pick], yukawa.gamma[pick]
        f[i] = np.real(g_y / g_n) - 1.0
        centred = f[i] - np.sum(weights * f[i]) / np.sum(weights)
        # The ratio's own numerical error: a variation of f no larger than three times it is
        # the quadrature's, not the Yukawa term's, and reaches nothing.
        assert newton.gamma_error is not None and yukawa.gamma_error is not None
        numerical = np.abs(newton.gamma_error[pick] / g_n) + np.abs(yukawa.gamma_error[pick] / g_y)
        if float(np.sqrt(np.mean(centred**2))) <= 3.0 * float(numerical.max()):
            f[i] = 0.0
            hidden[i] = True
            continue
        alpha[i] = k / math.sqrt(float(np.sum(weights * centred**2)))
    return YukawaReach(lams, alpha, f, hidden, tuple(points), float(model_su), int(repeats), float(k))
