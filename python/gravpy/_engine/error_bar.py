"""The numerical error bar every sweep reports by default (docs/design.md, "Error model").

Three parts, each a bound on the error of the coefficient c_n of one configuration, added in
absolute value (their sources are independent, and so are the rotors' contributions):

- round-off: the kernel's bound on one angular sample (``sample_roundoff``, from the
  magnitudes of the summed terms), carried through the angle DFT, plus the DFT's own
  rounding; this is what grows without bound in the far field, where the n = 2 force falls
  as d0^-6 while the terms of the sum fall as d0^-2;
- angular aliasing: harmonic n of N samples also holds harmonics N - n and N + n, estimated
  by extrapolating the last resolved harmonics geometrically (the "last-harmonic tail");
- bar, body and detector quadrature: two embedded lower-order rules (one and two Gauss
  points less per cell on every spatial axis) estimate the error of the full rule by
  Richardson's argument. Where a turning point body passes the detector nearer than half
  the detector's node spacing, no rule resolves it and there is no bound: the bar is
  infinite (:func:`unresolved`).

The whole costs a few per cent of the sweep: two kernel passes of magnitudes per rotor and
distance, and two runs at 1/20 and 1/400 of the quadrature points.
"""

from __future__ import annotations

from typing import Any, Optional

import numpy as np

from .. import _gravpy
from .arrays import FloatArray
from .caller_warnings import NumericalAccuracyWarning, warn_at_caller
from .resolution import AxisRule, BodyRule, Resolution

__all__ = ["NOISE_CONTENT", "RELATIVE_WARNING", "spatially_coarsened", "gamma_error_bar", "unresolved"]

#: Relative error bar of |Gamma| above which a sweep warns (NumericalAccuracyWarning; on the
#: CLI a "gravpy: warning:" line); at or above 1 the result is refused as noise unless forced.
RELATIVE_WARNING = 1e-3

#: A result at or below its error bar is refused as noise only where the round-off is also at
#: least this fraction of the rotors' harmonic content (the far field, where every harmonic
#: drowns): a harmonic that symmetry makes zero is then reported as zero within its bar.
NOISE_CONTENT = 1e-3

#: Coverage factor of the statistical round-off bound: the sample errors are sums of many
#: independent roundings, so their DFT is close to Gaussian and 3 sigma covers 99.7 %.
ROUNDOFF_COVERAGE = 3.0

#: Safety factor of the Richardson estimate of the quadrature error: the embedded rules halve
#: cells on some axes and drop an order on others, so their convergence rate is estimated,
#: not known.
QUADRATURE_SAFETY = 3.0

#: Relative change between the full and the first embedded rule above which the rules are
#: taken as far from their asymptotic convergence (no Richardson reduction).
ASYMPTOTIC = 1e-1

#: Largest convergence factor per halving the Richardson estimate believes: 2^(2p) of a
#: composite Gauss rule of order 3. The embedded rules cannot always halve every axis exactly
#: (3 cells become 1, one cell drops an order), so a larger measured factor is not trusted.
MAX_RATE = 64.0

#: Smallest convergence factor per halving of a far-off rule taken as converging: a midpoint
#: rule's 4 and a margin.
MIN_RATE = 10.0

#: A one-point (midpoint) axis has no coarser rule: its error is estimated at the first
#: embedded level from the same axis with two points, whose error is a quarter of one
#: point's, so E(1 point) = 4/3 |Gamma(2 points) - Gamma(1 point)|.
MIDPOINT_FACTOR = 4.0 / 3.0

#: Safety factor of the geometric extrapolation of the harmonic tail.
ALIASING_SAFETY = 2.0

#: A point mass passing the detector closer than this fraction of the detector's node spacing
#: (a cell's width over its Gauss order) is not resolved: the quadrature samples its 1/r^2
#: peak too sparsely for any of its rules to see it, so their differences bound nothing and
#: Gamma has no error bar (inf). A bar or a cylinder, whose own quadrature spreads its mass,
#: is left to the embedded rules, which follow it (a bar 46 mm from nodes 125 mm apart is
#: 22 % off and converging). See :func:`unresolved` for the measured effect.
UNRESOLVED_CLEARANCE = 0.5


def _lower(rule: AxisRule) -> AxisRule:
    """The embedded rule one step down: half the cells (the error of a composite Gauss rule of
    order p then grows by a steady 2^(2p)), or one Gauss point less in a single cell."""
    if rule.cells >= 2:
        return AxisRule(rule.cells // 2, rule.order)
    return AxisRule(1, max(1, rule.order - 1))


def spatially_coarsened(res: Resolution) -> Resolution:
    """``res`` one step coarser on every spatial axis (bars, bodies, detector), with the same
    angles: the embedded rule of the quadrature error indicator."""
    changes = {a: _lower(getattr(res, a)) for a in _SPATIAL_AXES}
    body = BodyRule(radial=_lower(res.body.radial), azimuthal=max(1, res.body.azimuthal // 2),
                    height=_lower(res.body.height))
    return res.replace(body=body, **changes)


_SPATIAL_AXES = ("bar_length", "bar_width", "bar_height", "detector_length", "detector_width",
                 "detector_height")


def _turning(name: str) -> list[bool]:
    """Which rotors of configuration ``name`` turn (an "off" rotor adds nothing for n >= 1)."""
    return [part.upper() != "OFF" for part in name.split("-")]


def _aliasing(bar_coefficients: Any, harmonics: list[int], angles: int) -> FloatArray:
    """(distance, rotor, harmonic): |c_{N-n}| + |c_{N+n}| extrapolated from the tail.

    The last resolved harmonics h - 1, h - 2 (h = N/2) and the two below them give the decay
    per harmonic q (taken over two steps, as a half-turn-symmetric rotor has even harmonics
    only); |c_{N-n}| ~ |c_{h-1}| q^(N-n-(h-1)) and |c_{N+n}| is smaller still.
    """
    mags = np.abs(np.asarray(bar_coefficients))
    h = angles // 2
    d, r = mags.shape[0], mags.shape[1]
    if h < 5:  # too few harmonics for a tail: the largest one bounds it
        tail = mags[:, :, 1:].max(axis=2, initial=0.0)
        return np.repeat((2.0 * ALIASING_SAFETY * tail)[:, :, None], len(harmonics), axis=2)
    top = np.maximum(mags[:, :, h - 1], mags[:, :, h - 2])
    below = np.maximum(mags[:, :, h - 3], mags[:, :, h - 4])
    with np.errstate(divide="ignore", invalid="ignore"):
        q = np.sqrt(np.where(below > 0, top / below, 1.0))
    q = np.clip(np.nan_to_num(q, nan=1.0), 0.0, 1.0)
    out = np.empty((d, r, len(harmonics)))
    for j, n in enumerate(harmonics):
        steps = max(angles - n - (h - 1.5), 0.0)
        out[:, :, j] = 2.0 * ALIASING_SAFETY * top * q**steps
    return out


def _roundoff(raw: dict[str, Any], angles: int) -> FloatArray:
    """(distance, rotor): round-off bound of any coefficient c_n of one rotor, N.

    A coefficient is the mean of the m computed samples times a unit phasor, so independent
    sample errors of r.m.s. delta give delta / sqrt(m); the real FFT adds eps log2(N) times
    the samples' size, which sum |c_n| bounds.
    """
    delta = np.asarray(raw["sample_roundoff"], dtype=np.float64)
    m = np.asarray(raw["computed_angles"], dtype=np.float64)
    size = np.abs(np.asarray(raw["bar_coefficients"])).sum(axis=2)
    fft = np.finfo(np.float64).eps * max(np.log2(angles), 1.0) * 2.0 * size
    return np.asarray(ROUNDOFF_COVERAGE * delta / np.sqrt(m)[None, :] + fft)


def _quadrature(gamma: Any, coarse: Any, coarser: Any) -> FloatArray:
    """|Gamma - Gamma*| from the full rule and two embedded ones, by Richardson's argument.

    With an error shrinking by rho per refinement, d1 = |Gamma_c - Gamma| = (rho - 1) E and
    d2 = |Gamma_cc - Gamma_c| = rho d1, so E = d1 / (rho - 1) with rho = d2 / d1, rho kept
    within 2 .. :data:`MAX_RATE`. Where the first embedded rule is far off (d1 above
    :data:`ASYMPTOTIC` of |Gamma|, near contact or an under-resolved setup) and rho is below
    :data:`MIN_RATE` (not converging yet) the larger difference is the indicator, and where
    rho is above what a steady rate explains, d1 itself.
    """
    g = np.asarray(gamma)
    d1 = np.abs(np.asarray(coarse) - g)
    d2 = np.abs(np.asarray(coarser) - np.asarray(coarse))
    with np.errstate(divide="ignore", invalid="ignore"):
        rho = np.where(d1 > 0, d2 / d1, np.inf)
    richardson = d1 / np.clip(rho - 1.0, 1.0, MAX_RATE - 1.0)
    # A first embedded rule far off with a second one farther still than any steady rate
    # explains is not converging (a source near a node): no Richardson reduction there.
    far_off = d1 > ASYMPTOTIC * np.abs(g)
    slow = far_off & (rho < MIN_RATE)  # not yet converging: the larger change
    erratic = far_off & (rho > MAX_RATE)  # converging faster than any rate: the change itself
    estimate = np.where(slow, np.maximum(d1, d2), np.where(erratic, d1, richardson))
    return np.asarray(QUADRATURE_SAFETY * estimate)


def _detector_spacing(detector: dict[str, Any], res: Resolution) -> float:
    """The detector's largest node spacing, m: each axis's cell width over its Gauss order
    (its length, and in the 3D model its cross section)."""
    axes = ("length", "width", "height") if res.model == "3d" else ("length",)
    rules: list[AxisRule] = [getattr(res, f"detector_{a}") for a in axes]
    return max(float(detector[a]) / rule.cells / rule.order for a, rule in zip(axes, rules))


def unresolved(setup: dict[str, Any], distances: FloatArray, resolution: Resolution,
               names: list[str], harmonics: list[int]) -> tuple[Any, FloatArray, float]:
    """Where a turning point body passes the detector closer than
    :data:`UNRESOLVED_CLEARANCE` of its node spacing: a (configuration, harmonic, distance)
    mask, the clearance behind each entry (m; of the closest turning point body, inf where
    none turns), and the spacing (m).

    The clearance is the kernel's: the gap between the body's swept volume and the
    detector's box over a full turn (below, beside, above or beyond an end). Over 576 random
    coarse cases of ``python_tests/test_error_bar.py`` (six seeds) the mask takes 17 %, every
    one at least 26 % off a twofold finer run (the median 140 %), and the finite bars of the
    others cover their error in 98.7 % (97.3 % in the worst seed). Before it, 4.5 % of all
    cases had a finite bar below the error, by up to 100x, most of them such bodies.
    """
    spacing = _detector_spacing(setup["detector"], resolution)
    d = np.asarray(distances, dtype=np.float64).tolist()
    clearance = np.asarray(_gravpy.clearances(setup, d), dtype=np.float64).reshape(-1, len(d))
    points = np.array([False] * len(setup.get("bars", []))
                      + [b.get("kind") == "points" for b in setup.get("bodies", [])], dtype=bool)
    shape = (len(names), len(harmonics), len(d))
    mask = np.zeros(shape, dtype=bool)
    nearest = np.full(shape, np.inf)
    for i, name in enumerate(names):
        bodies = np.asarray(_turning(name)) & points
        if bodies.any():
            gap = clearance[bodies].min(axis=0)  # (distance,)
            mask[i] = (gap < UNRESOLVED_CLEARANCE * spacing)[None, :]
            nearest[i] = gap[None, :]
    return mask, nearest, spacing


def warn_unresolved(setup: dict[str, Any], distances: FloatArray, resolution: Resolution,
                    names: list[str], harmonics: list[int]) -> None:
    """The warning of :func:`unresolved`'s entries (no error bound), once for all of them."""
    mask, clearance, spacing = unresolved(setup, distances, resolution, names, harmonics)
    if not np.any(mask):
        return
    i, j, k = (int(x) for x in np.unravel_index(int(np.argmax(mask)), mask.shape))
    warn_at_caller(
        f"Gamma has no numerical error bound (its accuracy is unknown) at {names[i]}, "
        f"n = {harmonics[j]}, d0 = {float(distances[k]):g} m ({int(np.sum(mask))} of "
        f"{mask.size} values): a point body passes {1e3 * clearance[i, j, k]:.3g} mm from "
        f"the detector, nearer than half its node spacing ({1e3 * spacing:.3g} mm), which "
        "cannot resolve it; use more detector_length cells or a higher order "
        "(--detector-cells, --detector-order), or a larger d0",
        NumericalAccuracyWarning,
    )


def _single_point_axes(res: Resolution) -> list[str]:
    """Spatial axes of one point (one cell of order 1): no embedded rule is coarser."""
    names = ["bar_length", "bar_width", "bar_height", "detector_length"]
    if res.model == "3d":
        names += ["detector_width", "detector_height"]
    return [a for a in names if getattr(res, a).points == 1]


def gamma_error_bar(
    setup: dict[str, Any],
    distances: FloatArray,
    resolution: Resolution,
    names: list[str],
    harmonics: list[int],
    raw: dict[str, Any],
    threads: Optional[int],
    mode_name: Optional[str],
    samples: Optional[tuple[FloatArray, FloatArray]],
    quadrature: bool = True,
) -> tuple[FloatArray, FloatArray]:
    """The error bar of ``raw["gamma"]`` (configuration, harmonic, distance), kg/m^2.

    Parameters
    ----------
    setup, distances, resolution, names, harmonics, threads, mode_name, samples
        What produced ``raw`` (the arguments of the extension's ``sweep``).
    raw : dict
        The extension's result, with ``sample_roundoff`` and ``computed_angles``.
    quadrature : bool
        Include the embedded-rule quadrature indicator (off when the caller refines every
        axis itself, the opt-in full estimate).

    Returns
    -------
    error, roundoff : ndarray
        The whole error bar (``inf`` where :func:`unresolved`: no bound), and its round-off
        part alone.
    """
    gamma = np.asarray(raw["gamma"])
    # The extension's factor 2 / (G m*), one number for the setup and mode: a scale recovered
    # from the ratios |Gamma| / |c| would differ in its last bit between chunks of one sweep
    # run on an executor.
    scale = float(raw["gamma_per_coefficient"])
    per_rotor_round = _roundoff(raw, resolution.angles)
    per_rotor_alias = _aliasing(raw["bar_coefficients"], harmonics, resolution.angles)
    roundoff = np.zeros(gamma.shape)
    aliasing = np.zeros(gamma.shape)
    for i, name in enumerate(names):
        turning = np.asarray(_turning(name), dtype=np.float64)
        roundoff[i] = scale * (per_rotor_round @ turning)[None, :]
        aliasing[i] = scale * np.einsum("drh,r->hd", per_rotor_alias, turning)
    error = roundoff + aliasing
    if quadrature:
        def run(res: Resolution) -> Any:
            return _gravpy.sweep(setup, distances, res.to_dict(), names, harmonics, threads,
                                 None, mode_name, samples, True)["gamma"]

        coarse = spatially_coarsened(resolution)
        level1 = run(coarse)
        error = error + _quadrature(gamma, level1, run(spatially_coarsened(coarse)))
        for axis in _single_point_axes(resolution):
            two = coarse.replace(**{axis: AxisRule(2, 1)})
            error = error + QUADRATURE_SAFETY * MIDPOINT_FACTOR * np.abs(run(two) - level1)
    # A point body the quadrature cannot resolve: no bound (with the full estimate too, whose
    # twofold refinement cannot resolve it either); the sweep warns once (warn_unresolved).
    mask, _, _ = unresolved(setup, distances, resolution, names, harmonics)
    error = np.where(mask, np.inf, error)
    return np.asarray(error), np.asarray(roundoff)


def _gamma_scale(gamma: Any, coefficient: Any) -> float:
    """2 / (G m*): Gamma = 2 c_n / (G m*) is one constant times c_n (paper Eq. 2)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        ratios = np.abs(gamma) / np.abs(coefficient)
    finite = ratios[np.isfinite(ratios)]
    return float(finite.max()) if finite.size else 0.0


def harmonic_content(gamma: Any, coefficient: Any, bar_coefficients: Any,
                     names: list[str]) -> FloatArray:
    """The harmonic content the error bar is judged against, per (configuration, harmonic,
    distance): 2 / (G m*) times the sum over the turning rotors of their largest harmonic
    n >= 1 (a harmonic zero by symmetry is known to be zero within the bar; a far-field one
    whose content is itself below the round-off is noise)."""
    gamma = np.asarray(gamma)
    scale = _gamma_scale(gamma, np.asarray(coefficient))
    largest = np.abs(np.asarray(bar_coefficients))[:, :, 1:].max(axis=2, initial=0.0)
    content = np.zeros(gamma.shape)
    for i, name in enumerate(names):
        content[i] = 2.0 * scale * (largest @ np.asarray(_turning(name), dtype=np.float64))[None, :]
    return content
