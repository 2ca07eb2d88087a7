"""The modal force of each rotor at arbitrary angles, for simulators that step in time: the
direct evaluation (:func:`modal_forces`) and each rotor's Fourier series as a value
(:func:`rotor_series`, :class:`RotorSeries`).

Angles are absolute, in degrees, counter-clockwise from +x: 90 deg points a rotor at the
detector, as at t = 0 of the harmonic path (docs/design.md#conventions). The rotor's phase
offset (its own plus the setup's misalignment, which turns the angle reference with it) is
added inside, as in the harmonic path.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Optional

import numpy as np
import numpy.typing as npt

from .. import _gravpy
from .arguments import check_fields, checked, real_array
from .caller_warnings import NumericalAccuracyWarning, warn_at_caller
from .limits import MAX_FORCE_EVALUATIONS, MAX_SERIES_TERMS, check_count, check_threads
from .resolution import Resolution
from .setups import Setup, paper_setup
from ..errors import ArgumentTypeError, InvalidValueError, OutOfRangeError, TooLargeError

__all__ = ["DEFAULT_SERIES_TOLERANCE", "RotorSeries", "modal_forces", "rotor_series"]

#: The interpolation tolerance :func:`rotor_series` meets when none is named: 1e-6 of the
#: peak, for values and slopes alike (gravkernel's ``DEFAULT_SERIES_TOLERANCE``).
DEFAULT_SERIES_TOLERANCE = 1e-6

#: Angle x harmonic terms evaluated at once by :meth:`RotorSeries.eval`: 16 MiB of complex
#: numbers, so that memory stays bounded however many angles are asked for.
_EVAL_CHUNK_TERMS = 2**20


@checked
def modal_forces(
    d0: float,
    angles_deg: npt.ArrayLike,
    *,
    setup: Optional[Setup] = None,
    resolution: Optional[Resolution] = None,
    threads: Optional[int] = None,
    force: bool = False,
) -> npt.NDArray[np.float64]:
    """Generalised (modal) force of each rotor at the given rotor angles.

    Evaluated directly (one kernel sum per rotor and row), with no series truncation: the
    Fourier transform of these forces over a uniform turn is each rotor's
    ``SweepResult.bar_coefficients`` (with its phase offset).

    Parameters
    ----------
    d0 : float
        Distance of the rotation centres from the detector axis, m.
    angles_deg : array_like, shape (..., rotors)
        Absolute rotor angles, degrees, counter-clockwise from +x (90: pointing at the
        detector); the last axis runs over the rotors (bars, then bodies).
    setup : Setup, optional
        The paper's setup when omitted.
    resolution : Resolution, optional
        :meth:`Resolution.default` when omitted.
    threads : int, optional
        Worker threads (rows are evaluated in parallel). Results do not depend on it.
    force : bool
        Compute even when the cost estimate is over the budget.

    Returns
    -------
    ndarray, shape (..., rotors)
        Each rotor's modal force, N.

    Examples
    --------
    >>> import numpy as np, gravpy
    >>> f = gravpy.modal_forces(0.3, np.array([[90.0, 90.0], [0.0, 180.0]]))
    >>> f.shape
    (2, 2)
    """
    s = setup if setup is not None else paper_setup()
    res = resolution if resolution is not None else Resolution.default()
    angles = real_array("angles_deg", angles_deg)
    check_threads(threads)
    rotors = s.rotor_count
    if angles.ndim == 0 or angles.shape[-1] != rotors:
        raise InvalidValueError(
            f"angles_deg has shape {angles.shape}: its last axis must hold one angle per "
            f"rotor ({rotors})"
        )
    check_count("angles_deg (evaluations)", angles.size // rotors, MAX_FORCE_EVALUATIONS)
    if not np.all(np.isfinite(angles)):
        raise OutOfRangeError("angles_deg is not allowed: every angle must be finite (degrees)")
    rows = np.ascontiguousarray(np.radians(angles).reshape(-1, rotors))
    forces = _gravpy.modal_forces(s.to_dict(), float(d0), rows, res.to_dict(), threads, force)
    return forces.reshape(angles.shape)


@dataclass(frozen=True, eq=False)
class RotorSeries:
    """One rotor's modal force F(phi) as the trigonometric interpolant of its N angle samples.

    F(phi) = c_0 + sum_{0 < n < N/2} 2 Re(c_n e^{i n phi}) + w Re(c_{N/2} e^{i N/2 phi}),
    w = 1 for even N (the Nyquist term is shared between +N/2 and -N/2) and 2 for odd N, over
    the absolute angle phi of :func:`modal_forces` (the phase offset is inside the c_n).
    Mirrors gravkernel's ``RotorSeries``.

    Between its samples the series misses the harmonics above N/2. It carries a bound on
    that error, estimated from the decay of its own top harmonics
    (docs/design.md#the-rotorseries-interpolation-bound): :attr:`value_error` and
    :attr:`derivative_error`. :func:`rotor_series` chooses N so that both stay under its
    ``tolerance``.

    Parameters
    ----------
    coefficients : ndarray of complex, shape (N // 2 + 1,)
        c_0 .. c_{N/2} over the absolute angle, N.
    samples : int
        The number N of angle samples the series interpolates.
    phase_offset_deg : float
        The rotor's phase offset (its own plus the setup's misalignment), degrees; already
        inside ``coefficients``.

    Raises
    ------
    ValueError
        :class:`~gravpy.errors.ArgumentTypeError` for a field of the wrong type,
        :class:`~gravpy.errors.InvalidValueError` for coefficients that are not 1-D of
        length ``samples // 2 + 1``, :class:`~gravpy.errors.OutOfRangeError` for fewer than
        2 samples or a coefficient or offset that is not finite.

    Notes
    -----
    ``coefficients`` is stored as a read-only complex copy, so the value cannot change
    under a frozen instance. Two series are equal (``==``) when their samples, offsets and
    coefficients are all equal (:func:`numpy.array_equal`); a series is not hashable, as
    its array is not. The bounds are computed from the coefficients, so they take no part
    in equality.
    """

    coefficients: npt.NDArray[np.complex128]
    samples: int
    phase_offset_deg: float

    #: Not hashable: equality compares arrays, and numpy arrays are not hashable.
    __hash__ = None  # type: ignore[assignment]

    def __post_init__(self) -> None:
        check_fields(self)
        raw = np.asarray(self.coefficients)
        if raw.dtype.kind not in "iufc":
            raise ArgumentTypeError(f"coefficients of dtype {raw.dtype} are not allowed: they must be numbers (N)")
        if self.samples < 2:
            raise OutOfRangeError(f"samples = {self.samples} is not allowed: it must be an integer of at least 2")
        if raw.shape != (self.samples // 2 + 1,):
            raise InvalidValueError(
                f"coefficients has shape {raw.shape}: a series of {self.samples} samples needs "
                f"the 1-D c_0 .. c_N/2, shape ({self.samples // 2 + 1},)"
            )
        if not np.all(np.isfinite(raw)):
            raise OutOfRangeError("coefficients is not allowed: every coefficient must be finite (N)")
        if not np.isfinite(self.phase_offset_deg):
            raise OutOfRangeError(
                f"phase_offset_deg = {self.phase_offset_deg!r} is not allowed: it must be finite (degrees)"
            )
        frozen = np.array(raw, dtype=np.complex128)  # a copy: the caller's array stays theirs
        frozen.flags.writeable = False
        object.__setattr__(self, "coefficients", frozen)

    @cached_property
    def _bound(self) -> tuple[float, float]:
        """(value_error, derivative_error), gravkernel's ``InterpolationError`` of the
        coefficients (computed once, on first use)."""
        return _gravpy.series_interpolation_error(self.coefficients, int(self.samples))

    @property
    def value_error(self) -> float:
        """Bound on ``|F - eval|`` between the samples, as a fraction of the peak.

        The peak is ``sum_n w_n |c_n|``, the most the series can reach (and its value where
        the harmonics come into phase, as a bar's do facing the detector). Estimated from the
        decay of the top harmonics, extrapolated past N/2: 4 times the tail's sum (the most
        the missing harmonics and their aliases can add), times a safety factor of 4
        (docs/design.md#the-rotorseries-interpolation-bound); ``inf`` when they do not decay.
        """
        return float(self._bound[0])

    @property
    def derivative_error(self) -> float:
        """Bound on the error of the slope dF/dphi of :meth:`eval_with_derivative`, as a
        fraction of ``sum_n w_n n |c_n|`` (the most the slope can reach); as
        :attr:`value_error` otherwise."""
        return float(self._bound[1])

    def meets_tolerance(self, tolerance: float) -> bool:
        """Whether :attr:`value_error` and :attr:`derivative_error` are both at most
        ``tolerance`` (a fraction of their peaks)."""
        return max(self._bound) <= tolerance

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, RotorSeries):
            return NotImplemented
        return (self.samples == other.samples and self.phase_offset_deg == other.phase_offset_deg
                and bool(np.array_equal(self.coefficients, other.coefficients)))

    @property
    def max_harmonic(self) -> int:
        """Highest harmonic held, N // 2."""
        return len(self.coefficients) - 1

    def harmonic(self, n: int) -> complex:
        """Coefficient c_n (N) over the absolute angle; the amplitude of 0 < n < N/2 is 2|c_n|.

        Raises
        ------
        ValueError
            When ``n`` is not an integer from 0 to N // 2.
        """
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 0 <= n <= self.max_harmonic:
            raise OutOfRangeError(f"n = {n!r} is not allowed: it must be an integer from 0 to {self.max_harmonic}")
        return complex(self.coefficients[int(n)])

    def _weighted(self) -> npt.NDArray[np.complex128]:
        # Typed explicitly: numpy's stubs give np.full (a fill value, no dtype) and the
        # product of two arrays of different kinds as Any, or narrower than they are.
        weights: npt.NDArray[np.float64] = np.full(len(self.coefficients), 2.0, dtype=np.float64)
        weights[0] = 1.0
        if self.samples % 2 == 0:
            weights[-1] = 1.0
        weighted: npt.NDArray[np.complex128] = np.multiply(weights, self.coefficients, dtype=np.complex128)
        return weighted

    def eval(self, angle_deg: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """F at absolute angles ``angle_deg`` (degrees, any shape), N.

        Raises
        ------
        ValueError
            :class:`~gravpy.errors.ArgumentTypeError` when ``angle_deg`` is not real
            numbers, :class:`~gravpy.errors.OutOfRangeError` when an angle is not finite.
        """
        return self.eval_with_derivative(angle_deg)[0]

    def eval_with_derivative(
        self, angle_deg: npt.ArrayLike
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """(F, dF/dphi) at absolute angles ``angle_deg`` (degrees, any shape): N and N/rad.

        dF/dt of a rotor turning at Omega (rad/s) is Omega dF/dphi. Raises as :meth:`eval`.
        """
        angles = real_array("angle_deg", angle_deg)
        check_count("angle_deg (evaluations)", angles.size, MAX_FORCE_EVALUATIONS)
        harmonics = len(self.coefficients)
        if angles.size * harmonics > MAX_SERIES_TERMS:
            raise TooLargeError(
                f"angle_deg: {angles.size} angles x {harmonics} harmonics = "
                f"{angles.size * harmonics:.3g} terms is over the cap of {MAX_SERIES_TERMS:.0e} "
                "(MAX_SERIES_TERMS); evaluate fewer angles per call"
            )
        if not np.all(np.isfinite(angles)):
            raise OutOfRangeError("angle_deg is not allowed: every angle must be finite (degrees)")
        # fmod is exact and leaves an angle within a turn unchanged; a huge one would make
        # n phi overflow to inf (and the exponential NaN).
        phi = np.radians(np.fmod(angles, 360.0)).ravel()
        n = np.arange(harmonics)
        weighted = self._weighted()
        value = np.empty(phi.size)
        slope = np.empty(phi.size)
        # In chunks of angles: each row's sums are the same as in one piece, and memory stays
        # at _EVAL_CHUNK_TERMS terms whatever the count.
        step = max(1, _EVAL_CHUNK_TERMS // harmonics)
        for start in range(0, phi.size, step):
            z = weighted * np.exp(1j * np.multiply.outer(phi[start:start + step], n))
            value[start:start + step] = z.real.sum(axis=-1)
            slope[start:start + step] = -(n * z.imag).sum(axis=-1)
        return value.reshape(angles.shape), slope.reshape(angles.shape)


@checked
def rotor_series(
    d0: float,
    *,
    setup: Optional[Setup] = None,
    resolution: Optional[Resolution] = None,
    threads: Optional[int] = None,
    force: bool = False,
    tolerance: Optional[float] = DEFAULT_SERIES_TOLERANCE,
) -> list[RotorSeries]:
    """Each rotor's modal force over its absolute angle as a Fourier series.

    From N angle samples at ``d0``: every harmonic up to N/2, so the series passes through the
    samples of :func:`modal_forces` exactly. N starts at ``resolution.angles`` and doubles
    until every rotor's interpolation bound (:attr:`RotorSeries.value_error` and
    :attr:`RotorSeries.derivative_error`) is at most ``tolerance``: near contact the harmonics
    decay slowly and N grows (docs/design.md#the-rotorseries-interpolation-bound).

    Parameters
    ----------
    d0 : float
        Distance of the rotation centres from the detector axis, m.
    setup : Setup, optional
        The paper's setup when omitted.
    resolution : Resolution, optional
        :meth:`Resolution.default` when omitted; ``resolution.angles`` is the first N.
    threads : int, optional
        Worker threads. Results do not depend on it.
    force : bool
        Compute even when the cost estimate is over the budget.
    tolerance : float or None
        Largest interpolation bound accepted, a fraction of the peak, for values and slopes
        alike; 1e-6 by default. ``None`` keeps N = ``resolution.angles`` exactly (the series
        of earlier versions, bit for bit). When the resolution's N already meets the
        tolerance and the series of N/2 angles confirms its bounds (its own bounds covered
        its error), the series are those of ``tolerance=None``; an odd N is confirmed by
        doubling.

    Returns
    -------
    list of RotorSeries
        One per rotor, bars first, all with the same N.

    Raises
    ------
    ValueError
        :class:`~gravpy.errors.OutOfRangeError` for a ``tolerance`` that is not a finite
        number above 0.

    Warns
    -----
    NumericalAccuracyWarning
        When the tolerance cannot be met: a further doubling would pass the cap on angle
        samples (65 536), the cost budget or the hard cap on interactions. The series are
        then the finest computed, and their bounds say how good they are.

    Examples
    --------
    >>> import gravpy
    >>> bar1, bar2 = gravpy.rotor_series(0.3)
    >>> bar1.samples, bar1.value_error < 1e-6  # 64 angles are about 1e-5 off here
    (256, True)
    >>> gravpy.rotor_series(0.3, tolerance=None)[0].samples
    64
    """
    s = setup if setup is not None else paper_setup()
    res = resolution if resolution is not None else Resolution.default()
    check_threads(threads)
    if tolerance is not None and (isinstance(tolerance, bool) or not isinstance(tolerance, (int, float, np.floating, np.integer))
                                  or not (np.isfinite(tolerance) and tolerance > 0)):
        raise OutOfRangeError(
            f"tolerance = {tolerance!r} is not allowed: it must be a finite number > 0 (a fraction "
            "of the peak) or None"
        )
    limit = None if tolerance is None else float(tolerance)
    raw = _gravpy.rotor_series(s.to_dict(), float(d0), res.to_dict(), threads, force, limit)
    series = [
        RotorSeries(
            coefficients=np.asarray(r["coefficients"], dtype=np.complex128),
            samples=int(r["samples"]),
            phase_offset_deg=float(np.degrees(r["phase_offset"])),
        )
        for r in raw
    ]
    if limit is not None:
        _warn_unmet(series, limit, float(d0), raw[0]["stopped_by"] if raw else None)
    return series


def _warn_unmet(series: list[RotorSeries], tolerance: float, d0: float, stopped_by: Optional[str]) -> None:
    """One :class:`NumericalAccuracyWarning` when the doubling stopped short of ``tolerance``
    (``stopped_by`` from the extension says why)."""
    if stopped_by is None or not series:
        return
    worst = max(range(len(series)), key=lambda k: max(series[k]._bound))
    s = series[worst]
    warn_at_caller(
        f"rotor_series at d0 = {d0:.6g} m does not meet tolerance = {tolerance:.2g}: rotor {worst} "
        f"(bars first) has an interpolation bound of {s.value_error:.2g} (values) and "
        f"{s.derivative_error:.2g} (slopes) of the peak with {s.samples} angle samples, "
        f"{stopped_by}; modal_forces evaluates the force directly",
        NumericalAccuracyWarning,
    )
