"""Paper Fig. 1: the force density on the detector, with arrows."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Iterator, Optional, Sequence

import numpy as np

from .._engine.arrays import FloatArray
from .._engine.arguments import checked
from .._engine.fields import field as gravity_field
from .._engine.resolution import Resolution
from .._engine.setups import Cylinder, PointBody, Setup, paper_setup
from .style import GREY, OKABE_ITO, Style, new_figure
from ..errors import InvalidValueError, OutOfRangeError

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = ["FieldData", "field_data", "field_figure"]


@dataclass(frozen=True)
class FieldData:
    """The force density along the detector axis (paper Fig. 1).

    Attributes
    ----------
    setup : Setup
    d0 : float
        Distance, m.
    angles_deg : tuple of float
        Each rotor's angle, counter-clockwise from +x (90 deg: pointing at the detector).
    dynamic : bool
        Whether the turn average (the static pull) is removed, as in the paper's figure.
    x : ndarray (N,)
        Points along the detector axis (y = z = 0), m.
    force_density : ndarray (N, 3)
        Force per unit length f = mu a (x, y, z components), N/m, with mu = M_d / L_d and a
        from :func:`gravpy.field` (minus its average over a turn when ``dynamic``).
    linear_density : float
        mu, kg/m.
    turn_samples : int
        Angles of the turn average.
    """

    setup: Setup
    d0: float
    angles_deg: tuple[float, ...]
    dynamic: bool
    x: FloatArray
    force_density: FloatArray
    linear_density: float
    turn_samples: int

    def records(self) -> list[dict[str, Any]]:
        """One row per point: ``x``, ``fx``, ``fy``, ``fz`` (N/m) and the mode shape ``U``."""
        u = _mode_shape(self.x / self.setup.detector.length)
        return [
            {"x": float(x), "fx": float(f[0]), "fy": float(f[1]), "fz": float(f[2]), "U": float(ui)}
            for x, f, ui in zip(self.x, self.force_density, u)
        ]


def _mode_shape(xi: FloatArray) -> FloatArray:
    """First free-free bending mode U(x/L), U(0) = 1 (docs/design.md#detector-and-modes)."""
    beta = 4.730040744862704
    s = (math.cosh(beta) - math.cos(beta)) / (math.sinh(beta) - math.sin(beta))
    b = beta * np.asarray(xi, dtype=np.float64)
    return np.asarray(0.5 * (np.cosh(b) + np.cos(b) - s * (np.sinh(b) + np.sin(b))))


@checked
def field_data(
    setup: Optional[Setup] = None,
    d0: float = 0.3,
    angles_deg: Optional[Sequence[float]] = None,
    *,
    points: int = 41,
    dynamic: bool = True,
    turn_samples: int = 64,
    resolution: Optional[Resolution] = None,
    threads: Optional[int] = None,
) -> FieldData:
    """The force density on the detector axis for given bar angles (paper Fig. 1).

    Parameters
    ----------
    setup : Setup, optional
        The paper's setup when omitted.
    d0 : float
        Distance between the detector axis and the rotation centres, m.
    angles_deg : sequence of float, optional
        Each rotor's angle, degrees counter-clockwise from +x; default 98 deg for every
        rotor, the paper's Fig. 1.
    points : int
        Points along the detector, from x = 0 to its length.
    dynamic : bool
        Remove the average over a full turn of all rotors (the static pull), leaving the
        dynamic force field the paper's Fig. 1 shows.
    turn_samples : int
        Angles of that average.
    resolution : Resolution, optional
        How the bodies are discretised (:func:`gravpy.field`).
    threads : int, optional
        Worker threads.

    Returns
    -------
    FieldData
    """
    s = setup if setup is not None else paper_setup()
    s.check_distance(float(d0))
    if isinstance(points, bool) or not isinstance(points, int) or not 2 <= points <= 100_000:
        raise OutOfRangeError(f"points = {points!r} is not allowed: it must be an integer from 2 to 100000")
    if isinstance(turn_samples, bool) or not isinstance(turn_samples, int) or turn_samples < 2:
        raise OutOfRangeError(f"turn_samples = {turn_samples!r} is not allowed: it must be an integer >= 2")
    angles = [98.0] * s.rotor_count if angles_deg is None else [float(a) for a in angles_deg]
    if len(angles) != s.rotor_count:
        raise InvalidValueError(
            f"angles_deg has {len(angles)} values: the setup has {s.rotor_count} rotors"
        )
    length = s.detector.length
    x = np.linspace(0.0, length, points)
    pts = np.column_stack([x, np.zeros_like(x), np.zeros_like(x)])
    acc = gravity_field(pts, s, d0, angles, resolution=resolution, threads=threads)
    if dynamic:
        mean = np.zeros_like(acc)
        for j in range(turn_samples):
            theta = 360.0 * j / turn_samples
            mean += gravity_field(pts, s, d0, [a + theta for a in angles],
                                  resolution=resolution, threads=threads)
        acc = acc - mean / turn_samples
    mu = s.detector.mass / length
    return FieldData(s, float(d0), tuple(angles), bool(dynamic), x, np.asarray(mu * acc), mu,
                     turn_samples)


def _rotor_outlines(setup: Setup, d0: float, angles_deg: Sequence[float]) -> Iterator[tuple[str, Any]]:
    """(kind, geometry) of each rotor in the xy plane, m: bar corners, disc (centre, r) or
    points."""
    half = 0.5 * setup.detector.length
    mis = math.radians(setup.misalignment_deg)
    cm, sm = math.cos(mis), math.sin(mis)

    def centre(x: float, y: float) -> tuple[float, float]:
        return half + (x - half) * cm - y * sm, d0 + (x - half) * sm + y * cm

    for k, bar in enumerate(setup.bars):
        cx, cy = centre(bar.x, 0.0)
        phi = math.radians(angles_deg[k])
        u = np.array([math.cos(phi), math.sin(phi)])
        v = np.array([-u[1], u[0]])
        c = np.array([cx, cy]) + bar.eccentricity_x * u + bar.eccentricity_y * v
        hl, hw = 0.5 * bar.length, 0.5 * bar.width
        corners = [c + a * hl * u + b * hw * v for a, b in ((1, 1), (-1, 1), (-1, -1), (1, -1))]
        yield "bar", np.array(corners)
    for k, body in enumerate(setup.bodies):
        cx, cy = centre(body.x, body.y)
        if isinstance(body, Cylinder):
            yield "disc", ((cx, cy), body.radius)
        elif isinstance(body, PointBody):
            phi = math.radians(angles_deg[len(setup.bars) + k])
            px, py = np.asarray(body.x_points), np.asarray(body.y_points)
            yield "points", np.column_stack([cx + px * math.cos(phi) - py * math.sin(phi),
                                             cy + px * math.sin(phi) + py * math.cos(phi)])


def field_figure(
    setup: Optional[Setup] = None,
    d0: float = 0.3,
    angles_deg: Optional[Sequence[float]] = None,
    *,
    data: Optional[FieldData] = None,
    **kwargs: Any,
) -> "Figure":
    """Paper Fig. 1: the (dynamic) force density on the detector, with arrows.

    Top: plan view (xy plane) of the detector (blue) and the rotors (orange) at their angles,
    with arrows of the force density along the detector, coloured by its magnitude. Bottom:
    its x and y components along the detector and the mode shape U, whose product with f_y
    integrates to the modal force (paper Eq. 1).

    Parameters
    ----------
    setup, d0, angles_deg
        As :func:`field_data`.
    data : FieldData, optional
        Precomputed data (then the other arguments are ignored).
    **kwargs
        Passed to :func:`field_data`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.patches import Circle, Polygon, Rectangle

    d = data if data is not None else field_data(setup, d0, angles_deg, **kwargs)
    s = d.setup
    nano = 1e9
    f = d.force_density * nano
    mag = np.hypot(f[:, 0], f[:, 1])
    fig = new_figure(7.0, 5.6)
    with Style():
        gs = fig.add_gridspec(2, 1, height_ratios=[2.2, 1.0])
        top = fig.add_subplot(gs[0])
        bottom = fig.add_subplot(gs[1])
        length_mm = s.detector.length * 1e3
        top.add_patch(Rectangle((0.0, -0.5 * s.detector.width * 1e3), length_mm,
                                s.detector.width * 1e3, color=OKABE_ITO["sky_blue"], zorder=2,
                                label="detector"))
        extent = [[0.0, -0.5 * s.detector.width * 1e3], [length_mm, 0.5 * s.detector.width * 1e3]]
        first = True
        for kind, geometry in _rotor_outlines(s, d.d0, d.angles_deg):
            label = "rotors" if first else None
            first = False
            if kind == "bar":
                poly = np.asarray(geometry) * 1e3
                top.add_patch(Polygon(poly, closed=True, color=OKABE_ITO["orange"], zorder=2,
                                      label=label))
                extent += poly.tolist()
            elif kind == "disc":
                (cx, cy), r = geometry
                top.add_patch(Circle((cx * 1e3, cy * 1e3), r * 1e3, color=OKABE_ITO["orange"],
                                     alpha=0.8, zorder=2, label=label))
                extent += [[(cx - r) * 1e3, (cy - r) * 1e3], [(cx + r) * 1e3, (cy + r) * 1e3]]
            else:
                pts = np.asarray(geometry) * 1e3
                top.scatter(pts[:, 0], pts[:, 1], s=12, color=OKABE_ITO["orange"], zorder=2,
                            label=label)
                extent += pts.tolist()
        # Arrows: the longest is 12 % of the detector length.
        peak = float(np.max(mag)) if np.max(mag) > 0 else 1.0
        scale = peak / (0.12 * length_mm)
        q = top.quiver(d.x * 1e3, np.zeros_like(d.x), f[:, 0], f[:, 1], mag, cmap="viridis",
                       angles="xy", scale_units="xy", scale=scale, width=0.004, zorder=3,
                       pivot="tail")
        cb = fig.colorbar(q, ax=top, shrink=0.9, pad=0.01)
        cb.set_label("force density |f| (nN/m)")
        tips = np.column_stack([d.x * 1e3 + f[:, 0] / scale, f[:, 1] / scale])
        ext = np.vstack([np.asarray(extent), tips])
        top.set_xlim(ext[:, 0].min() - 40.0, ext[:, 0].max() + 40.0)
        top.set_ylim(ext[:, 1].min() - 30.0, ext[:, 1].max() + 30.0)
        top.set_aspect("equal")
        top.set_xlabel("x (mm)")
        top.set_ylabel("y (mm)")
        angles = ", ".join(f"{a:g}°" for a in d.angles_deg)
        part = "dynamic force density (turn average removed)" if d.dynamic else "force density"
        top.set_title(f"{part[0].upper()}{part[1:]}, d0 = {d.d0 * 1e3:g} mm, rotor angles {angles}")
        top.legend(loc="upper right", frameon=False)
        xm = d.x * 1e3
        bottom.plot(xm, f[:, 1], color=OKABE_ITO["blue"], label="f_y (bending direction)")
        bottom.plot(xm, f[:, 0], color=OKABE_ITO["vermillion"], linestyle="--", label="f_x")
        bottom.axhline(0.0, color="black", linewidth=0.6)
        bottom.set_xlabel("x along the detector (mm)")
        bottom.set_ylabel("force density (nN/m)")
        bottom.set_xlim(0.0, length_mm)
        twin = bottom.twinx()
        twin.plot(xm, _mode_shape(d.x / s.detector.length), color=GREY, linestyle=":",
                  label="mode shape U (right axis)")
        twin.set_ylabel("U (-)")
        twin.grid(False)
        twin.spines["right"].set_visible(True)
        lines = bottom.get_legend_handles_labels()
        lines2 = twin.get_legend_handles_labels()
        bottom.legend(lines[0] + lines2[0], lines[1] + lines2[1], loc="upper center", ncols=3,
                      frameon=False)
        lo, hi = bottom.get_ylim()
        bottom.set_ylim(lo, hi + 0.25 * (hi - lo))
    return fig
