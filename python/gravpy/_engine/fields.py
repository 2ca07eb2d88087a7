"""The gravitational field of the transmitters at arbitrary points (paper Fig. 1)."""

from __future__ import annotations

from typing import Optional, Sequence

import numpy as np
import numpy.typing as npt

from .. import _gravpy
from .arguments import checked, real_array
from .limits import MAX_FIELD_POINTS, check_count, check_threads, sized_count
from .resolution import Resolution
from .setups import Setup, paper_setup
from ..errors import InvalidValueError

__all__ = ["field"]


@checked
def field(
    points: npt.ArrayLike,
    setup: Optional[Setup] = None,
    d0: float = 0.3,
    angles_deg: Optional[Sequence[float]] = None,
    *,
    resolution: Optional[Resolution] = None,
    threads: Optional[int] = None,
) -> npt.NDArray[np.float64]:
    """Gravitational acceleration of all transmitters at ``points``.

    Parameters
    ----------
    points : array_like, shape (N, 3)
        Field points in the detector frame (docs/design.md#conventions), m.
    setup : Setup, optional
        The paper's setup when omitted.
    d0 : float
        Distance of the rotation centres from the detector axis, m.
    angles_deg : sequence of float, optional
        Each rotor's angle, counter-clockwise from +x (90 deg: pointing at the detector);
        90 deg for every rotor when omitted. Phase offsets are not added.
    resolution : Resolution, optional
        How the bodies are discretised (``bar_model="prism"`` for the exact bar field).
    threads : int, optional
        Worker threads.

    Returns
    -------
    ndarray, shape (N, 3)
        Acceleration, m/s^2; multiply by the detector's density for the force density.
    """
    s = setup if setup is not None else paper_setup()
    res = resolution if resolution is not None else Resolution.default()
    check_count("points (field points)", sized_count(points), MAX_FIELD_POINTS)
    pts = np.ascontiguousarray(np.atleast_2d(real_array("points", points)))
    check_threads(threads)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise InvalidValueError(f"points must have shape (N, 3) (x, y, z in m), got shape {pts.shape}")
    if angles_deg is not None and len(angles_deg) != s.rotor_count:
        raise InvalidValueError(f"angles_deg has {len(angles_deg)} angles: it needs one per rotor "
                         f"({s.rotor_count})")
    angles = [90.0] * s.rotor_count if angles_deg is None else [float(a) for a in angles_deg]
    return _gravpy.field(s.to_dict(), float(d0), [float(np.radians(a)) for a in angles], pts,
                         res.to_dict(), threads)
