"""The gravitational field of a bare body (a bar, a cylinder with holes, point masses) at
arbitrary points: no detector and no clearance check, for users who need the field itself."""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Literal, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from .. import _gravpy
from .arguments import checked, real_array
from .limits import MAX_FIELD_POINTS, check_count, check_threads
from .resolution import Resolution
from .setups import Bar, Cylinder, PointBody, Yukawa
from ..errors import ArgumentTypeError, InvalidValueError, OutOfRangeError

__all__ = ["body_field"]


@checked
def body_field(
    body: Union[Bar, Cylinder, PointBody],
    coordinates: Sequence[npt.ArrayLike],
    *,
    angle_deg: float = 0.0,
    centre: Sequence[float] = (0.0, 0.0, 0.0),
    model: Optional[Literal["points", "prism", "rod"]] = None,
    resolution: Optional[Resolution] = None,
    gravitational_constant: float = _gravpy.G_CODATA_2018,
    threads: Optional[int] = None,
    force: bool = False,
    yukawa: Optional[Yukawa] = None,
) -> npt.NDArray[np.float64]:
    """Gravitational acceleration of a bare body at arbitrary points.

    The body is turned by ``angle_deg`` about its vertical rotation axis, which is placed at
    ``centre``; its own placement fields (``x``, ``y``, ``z``) are not used. A point inside a
    prism gets the exact interior field; a point on a point mass (up to the rounding of the
    coordinates) raises :class:`~gravpy.errors.SingularPointError`. The call stops on Ctrl-C
    within milliseconds, and refuses work over the budget of :func:`gravpy.sweep` before it
    starts (``force=True`` runs it anyway).

    Parameters
    ----------
    body : Bar, Cylinder or PointBody
        The body.
    coordinates : (x, y, z)
        Field-point coordinates, m: three arrays of any common broadcastable shape (as in
        harmonica).
    angle_deg : float
        Rotation about z, counter-clockwise, degrees (0: a bar's length along +x).
    centre : (float, float, float)
        Where the rotation axis passes (at the body's mid-height), m.
    model : {"prism", "rod", "points"}, optional
        How a bar is summed: the exact prism (the default for a bar), the thin rod, or the
        point masses of ``resolution``. Cylinders and point bodies are always point masses.
    resolution : Resolution, optional
        The point-mass rules (:meth:`Resolution.default` when omitted).
    gravitational_constant : float
        G, m^3 kg^-1 s^-2 (CODATA 2018 by default).
    threads : int, optional
        Worker threads (default: one per core); the result does not depend on it.
    force : bool
        Compute even when the cost estimate is over the budget.
    yukawa : Yukawa, optional
        A Yukawa term added to Newton's law (docs/design.md#yukawa-interaction); a bar's
        closed form gives Newton's part and its point rule the Yukawa part.

    Returns
    -------
    ndarray, shape (3, ...)
        (g_x, g_y, g_z), m/s^2, one block of the broadcast shape of the coordinates each.

    Examples
    --------
    >>> import gravpy
    >>> bar = gravpy.paper_setup().bars[0]
    >>> g = gravpy.body_field(bar, ([0.0, 1.0], 0.5, 0.0))
    >>> g.shape
    (3, 2)
    """
    check_threads(threads)
    if not isinstance(body, (Bar, Cylinder, PointBody)):
        raise ArgumentTypeError(f"body must be a gravpy.Bar, Cylinder or PointBody, got {type(body).__name__}")
    if len(coordinates) != 3:
        raise InvalidValueError(f"coordinates must be (x, y, z), got {len(coordinates)} arrays")
    if len(centre) != 3:
        raise InvalidValueError(f"centre must be (x, y, z) in m, got {len(centre)} values")
    arrays = [real_array(f"coordinates[{i}]", c) for i, c in enumerate(coordinates)]
    try:
        xyz = np.broadcast_arrays(*arrays)
    except ValueError:
        shapes = [np.shape(c) for c in coordinates]
        raise InvalidValueError(f"coordinates: shapes {shapes} do not broadcast together") from None
    shape = xyz[0].shape
    check_count("coordinates (field points)", xyz[0].size, MAX_FIELD_POINTS)
    res = resolution if resolution is not None else Resolution.default()
    if isinstance(body, Bar):
        table: dict[str, Any] = dataclasses.asdict(body)
        res = dataclasses.replace(res, bar_model=model if model is not None else "prism")
    else:
        if model not in (None, "points"):
            raise InvalidValueError(f"model = {model!r} is not allowed for a {type(body).__name__}: "
                             "only bars have a closed form; use 'points' or leave it out")
        table = body.to_dict()
    points = np.ascontiguousarray(np.stack([c.ravel() for c in xyz], axis=-1))
    # Checked here, under the caller's names and units: the extension would name its own
    # (an angle in rad, an axis).
    if not math.isfinite(angle_deg):
        raise OutOfRangeError(f"angle_deg = {angle_deg} is not allowed: it must be finite (deg)")
    axis = (float(centre[0]), float(centre[1]), float(centre[2]))
    for i, value in enumerate(axis):
        if not math.isfinite(value):
            raise OutOfRangeError(f"centre[{i}] = {value} is not allowed: it must be finite (m)")
    if yukawa is not None and not isinstance(yukawa, Yukawa):
        raise ArgumentTypeError(f"yukawa must be a gravpy.Yukawa or None, got {type(yukawa).__name__}")
    field = _gravpy.body_field(table, points, float(np.radians(angle_deg)), axis, res.to_dict(),
                               float(gravitational_constant), threads=threads, force=bool(force),
                               yukawa=None if yukawa is None else yukawa.to_dict())
    return np.ascontiguousarray(field.T).reshape((3, *shape))
