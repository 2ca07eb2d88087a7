"""The caps on every count a user controls, checked before anything is allocated.

Each cap is far above what the paper's analysis needs and far below what would exhaust a
workstation; the "Limits" section of ``docs/guide.md`` lists them. A request over a cap raises ``ValueError``
naming the argument and the cap, at once.
"""

from __future__ import annotations

import contextlib
import contextvars
import numbers
from typing import TYPE_CHECKING, Any, Iterable, Iterator, Optional, Sized

from .. import _gravpy
from ..errors import OutOfRangeError, TooLargeError

if TYPE_CHECKING:
    from .resolution import Resolution
    from .setups import Setup

__all__ = [
    "MAX_D0_COUNT",
    "MAX_GAMMA_GRID",
    "MAX_QMC_SAMPLES",
    "MAX_SWEEP_POINTS",
    "MAX_FIELD_POINTS",
    "MAX_FORCE_EVALUATIONS",
    "MAX_SERIES_TERMS",
    "MAX_TIME_STEPS",
    "MAX_THREADS",
    "max_harmonic",
    "MAX_INTERACTIONS_PER_DISTANCE",
    "MAX_INTERACTIONS",
    "check_cost",
    "forcing",
    "check_count",
    "check_harmonic",
    "check_threads",
    "checked_harmonics",
    "sized_count",
]

#: Most distances of one call (``d0`` arrays, ``--d0-count``, repeated ``--d0``, Gamma grids).
MAX_D0_COUNT = 10_000
#: Most distances of the default Gamma grid of a G estimate (5 mm steps over the measured
#: distances: 5 m of span), so that one mistyped d0 (50 instead of 0.5) does not silently
#: turn a second's work into minutes.
MAX_GAMMA_GRID = 1_000
#: Most Sobol QMC samples (``model_uncertainty``, ``prediction_data``): 2^20.
MAX_QMC_SAMPLES = 2**20
#: Most frequencies of a synthetic sweep.
MAX_SWEEP_POINTS = 1_000_000
#: Most field points of one ``field`` call.
MAX_FIELD_POINTS = 1_000_000
#: Most rows of rotor angles of one ``modal_forces`` call, and angles of one
#: ``RotorSeries.eval``.
MAX_FORCE_EVALUATIONS = 1_000_000
#: Most angle x harmonic terms of one ``RotorSeries.eval`` (each a complex exponential, about
#: 20 ns): half a minute of work. The evaluation runs in chunks, so memory stays bounded
#: whatever the count; this caps the time.
MAX_SERIES_TERMS = 10**9
#: Most integration steps of a jitter simulation (duration / step).
MAX_TIME_STEPS = 100_000_000


#: Point-pair interactions (bar points x detector nodes x angle samples, per rotor) of one
#: distance computed without ``force``: about a minute of one core. Above it the cost
#: estimate refuses the work.
MAX_INTERACTIONS_PER_DISTANCE = 10**10
#: The same summed over the distances of one call (about ten core-minutes).
MAX_INTERACTIONS = 10**11

_FORCE = contextvars.ContextVar("gravpy_force", default=False)


@contextlib.contextmanager
def forcing(force: bool = True) -> Iterator[None]:
    """Within the block, the cost estimate does not refuse work (``--force``)."""
    token = _FORCE.set(bool(force) or _FORCE.get())
    try:
        yield
    finally:
        _FORCE.reset(token)


def forced() -> bool:
    """True inside a :func:`forcing` block (``--force``)."""
    return bool(_FORCE.get())


def check_cost(setup: Optional["Setup"], resolution: "Resolution", distances: int) -> None:
    """Refuse a computation whose estimated cost is over the budget, unless forced.

    The estimate is the number of point-pair interactions: per distance, each rotor's points
    (a body's as the engine builds it, its holes included) times the detector's nodes times
    the angle samples (the kernel's work, paper Eq. 1 summed over the quadrature). Without a
    setup (one that is not a ``Setup`` is refused later), two bars are assumed.
    """
    if _FORCE.get():
        return
    if setup is None:
        points = 2 * resolution.bar_points
    else:
        points = sum(_gravpy.rotor_point_counts(setup.to_dict(), resolution.to_dict()))
    per_distance = points * resolution.detector_nodes * resolution.angles
    if per_distance > MAX_INTERACTIONS_PER_DISTANCE:
        raise TooLargeError(
            f"the resolution asks for {per_distance:.2g} interactions per distance, over the "
            f"budget of {MAX_INTERACTIONS_PER_DISTANCE:.0e}: lower the resolution, or pass "
            "--force (force=True) to compute it anyway"
        )
    total = per_distance * distances
    if total > MAX_INTERACTIONS:
        raise TooLargeError(
            f"{distances} distances at this resolution are {total:.2g} interactions, over the "
            f"budget of {MAX_INTERACTIONS:.0e}: ask for fewer d0 (distances), or pass --force "
            "(force=True) to compute them anyway"
        )


def max_harmonic(angles: int) -> int:
    """Highest harmonic at ``angles`` samples per turn.

    The Nyquist harmonic ``angles / 2`` is a real DFT bin: its sine part is not sampled, so
    it cannot carry a phase and its amplitude is wrong (aliasing); harmonics stop below it.
    """
    return angles // 2 - 1


def check_count(name: str, count: int, cap: int, hint: str = "") -> None:
    """Raise ``ValueError`` naming ``name`` when ``count`` is over ``cap``."""
    if count > cap:
        raise TooLargeError(f"{name}: {count} is over the cap of {cap}{'; ' + hint if hint else ''}")


def check_harmonic(name: str, n: int, angles: int) -> None:
    """Raise ``ValueError`` naming ``name`` unless ``1 <= n <= max_harmonic(angles)``."""
    top = max_harmonic(angles)
    if not 1 <= n <= top:
        raise OutOfRangeError(
            f"{name} = {n} is not allowed: it must be from 1 to {top}, below the Nyquist "
            f"harmonic angles/2 = {angles // 2} (more --angles / Resolution.angles allow more)"
        )


#: Most worker threads one call may ask for.
MAX_THREADS = 1024


def check_threads(threads: Optional[int]) -> None:
    """Raise ``ValueError`` unless ``threads`` is ``None`` or an integer from 1 to
    :data:`MAX_THREADS`.

    The extension takes unsigned integers: a negative or huge count is caught here, where it
    still gives an error naming the argument instead of pyo3's ``OverflowError``.
    """
    if threads is not None and (isinstance(threads, bool) or not isinstance(threads, numbers.Integral)
                                or not 0 < threads <= MAX_THREADS):
        raise OutOfRangeError(
            f"threads = {threads!r} is not allowed: it must be an integer from 1 to {MAX_THREADS}"
        )


def sized_count(values: object) -> int:
    """``len(values)`` when it has one (without iterating), else 0."""
    try:
        return len(values) if isinstance(values, Sized) else 0
    except TypeError:  # a 0-d numpy array
        return 0


def checked_harmonics(harmonics: Iterable[Any], angles: int, threads: Optional[int]) -> list[int]:
    """``harmonics`` as a list of ints, each from 1 below the Nyquist harmonic of ``angles``,
    and ``threads`` checked: what a sweep checks before it computes, with an error naming the
    value."""
    # Counted before the loop: a range(1, 10**7) is refused without iterating it.
    check_count("harmonics", sized_count(harmonics), max_harmonic(angles),
                f"harmonics stop below the Nyquist harmonic angles/2 = {angles // 2}")
    out: list[int] = []
    for n in harmonics:
        if isinstance(n, bool) or not isinstance(n, numbers.Integral) or not 0 < int(n) < 2**31:
            raise OutOfRangeError(
                f"harmonic = {n!r} is not allowed: it must be an integer from 1 to "
                f"{max_harmonic(angles)}, below the Nyquist harmonic angles/2 = {angles // 2}"
            )
        out.append(int(n))
    check_threads(threads)
    # The extension takes unsigned integers: catch negative values here, where they still
    # give a ValueError naming the argument instead of an OverflowError.
    for n in out:
        check_harmonic("harmonic", n, angles)
    return out
