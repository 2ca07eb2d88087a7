"""Sweeps over the distance d0: per-bar harmonics once per distance, every configuration from
them by superposition (docs/design.md#configurations), and the detector response (§2.6)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Iterable, Optional, Sequence, Union, overload

import numpy as np
import numpy.typing as npt

from .arrays import ComplexArray, FloatArray, IntArray
from .arguments import checked
from .limits import (
    MAX_D0_COUNT,
    check_cost,
    check_count,
    checked_harmonics,
    forced,
    max_harmonic,
    sized_count,
)
from .. import _gravpy
from .caller_warnings import NumericalAccuracyWarning
from ..errors import ArgumentTypeError, InvalidValueError, OutOfRangeError
from .precision_guard import check_precision
from .progress_bar import distance_progress
from .resolution import RESOLUTION_AXES, Resolution
from .setups import Setup, paper_setup
from .test_masses import TestMassResult, TestMassSetup, test_mass_sweep

if TYPE_CHECKING:
    import pandas
    import xarray

__all__ = ["SweepResult", "sweep", "chunked_sweep", "NumericalAccuracyWarning"]


@dataclass(frozen=True)
class SweepResult:
    """Results on the grid (configuration, harmonic, distance).

    Attributes
    ----------
    setup, resolution
        What produced the result.
    configs : tuple of str
        Configuration names (axis 0).
    harmonics : ndarray of int
        Harmonics n (axis 1); the bars turn at Omega = omega0 / n.
    d0 : ndarray
        Distances, m (axis 2).
    coefficient : complex ndarray
        c_n of the total modal force, N (F(t) = ... + 2|c_n| cos(n Omega t + arg c_n)).
    gamma : complex ndarray
        Gamma = 2 c_n / (G m*), kg/m^2 (paper Eq. 2).
    mode : str
        The detector mode projected on (``"bending1"`` unless asked otherwise).
    velocity : complex ndarray or None
        Bending velocity at resonance v_b0 = G Q Gamma / omega0, m/s (``None`` for modes
        other than ``bending1``, whose resonance needs their own Q and frequency).
    force_amplitude, force_phase : ndarray
        |F_n| (N) and arg c_n (rad).
    displacement_amplitude, power : ndarray or None
        |v_b0| / omega0 (m) and Q |F_n|^2 / (2 m* omega0) (W); ``None`` as ``velocity``.
    static_force : ndarray
        (configuration, distance): the n = 0 modal force of the turning bars, N.
    bar_coefficients : complex ndarray
        (distance, bar, n = 0..angles/2): each bar's coefficients over its own angle.
    gamma_error : ndarray or None
        The numerical error bar of ``gamma``, kg/m^2 (``None`` with ``error_bar=False``): by
        default the round-off bound, the angular aliasing tail and the embedded-rule
        quadrature indicator added (docs/design.md, "Error model"); with
        ``error_estimate=True`` the quadrature and aliasing parts are replaced by the full
        estimate, the sum over resolution axes of |Gamma(axis refined twofold) - Gamma|.
        ``inf`` where there is no bound: a point body nearer the detector than half its node
        spacing, which no rule of the quadrature resolves (the sweep warns).
    gamma_roundoff : ndarray or None
        The round-off part of ``gamma_error`` alone, kg/m^2.
    """

    setup: Setup
    resolution: Resolution
    configs: tuple[str, ...]
    harmonics: IntArray
    d0: FloatArray
    coefficient: ComplexArray
    gamma: ComplexArray
    velocity: Optional[ComplexArray]
    force_amplitude: FloatArray
    force_phase: FloatArray
    displacement_amplitude: Optional[FloatArray]
    power: Optional[FloatArray]
    static_force: FloatArray
    bar_coefficients: ComplexArray
    mode: str = "bending1"
    gamma_error: Optional[FloatArray] = None
    gamma_roundoff: Optional[FloatArray] = None

    def index(self, config: str, harmonic: int) -> tuple[int, int]:
        """Axis-0 and axis-1 indices of ``config`` and ``harmonic``."""
        try:
            i = self.configs.index(config)
        except ValueError:
            raise InvalidValueError(
                f"config = {config!r} is not in this result: it has {list(self.configs)}"
            ) from None
        matches = np.flatnonzero(self.harmonics == harmonic)
        if matches.size == 0:
            raise InvalidValueError(
                f"harmonic = {harmonic} is not in this result: it has {self.harmonics.tolist()}"
            )
        return i, int(matches[0])

    def select(self, name: str, config: str, harmonic: int) -> npt.NDArray[Any]:
        """One field (e.g. ``"gamma"``) as a function of d0 for one configuration and harmonic."""
        i, j = self.index(config, harmonic)
        arrays = [f.name for f in dataclasses.fields(self) if f.name not in ("configs", "mode")]
        if name not in arrays:
            raise InvalidValueError(f"{name!r} is not a field of the result: use one of {', '.join(arrays)}")
        values = getattr(self, name)
        if values is None:
            raise InvalidValueError(f"{name} is not available for mode {self.mode!r}")
        return np.asarray(np.asarray(values)[i, j])

    def records(self) -> list[dict[str, Any]]:
        """One dict per (configuration, harmonic, distance), with the CLI's ``force`` keys."""
        rows = []
        for i, config in enumerate(self.configs):
            for j, n in enumerate(self.harmonics.tolist()):
                for k, d in enumerate(self.d0.tolist()):
                    g = complex(self.gamma[i, j, k])
                    row: dict[str, Any] = {
                        "config": config,
                        "harmonic": n,
                        "d0": d,
                        "force_amplitude": float(self.force_amplitude[i, j, k]),
                        "force_phase_deg": float(np.degrees(self.force_phase[i, j, k])),
                        "gamma_abs": abs(g),
                        "gamma_phase_deg": float(np.degrees(np.angle(g))),
                    }
                    if self.velocity is not None:
                        row["velocity_amplitude"] = float(abs(self.velocity[i, j, k]))
                    if self.displacement_amplitude is not None:
                        row["displacement_amplitude"] = float(self.displacement_amplitude[i, j, k])
                    if self.power is not None:
                        row["power"] = float(self.power[i, j, k])
                    if self.gamma_error is not None:
                        row["gamma_error"] = float(self.gamma_error[i, j, k])
                    rows.append(row)
        return rows

    def to_xarray(self, *, split_complex: bool = False) -> "xarray.Dataset":
        """The result as a labelled ``xarray.Dataset`` (needs the ``xarray`` extra).

        Complex phasors stay complex (``coefficient``, ``gamma``, ``velocity``,
        ``bar_coefficients``): they are what Eq. 2 and superposition compute with, and
        ``abs()`` / ``numpy.angle`` give amplitude and phase; ``force_amplitude`` and
        ``force_phase_deg`` are there as real variables too. NetCDF has no complex type:
        ``split_complex=True`` gives each complex variable ``x`` as ``x_real`` and ``x_imag``
        instead, and ``to_xarray(split_complex=True).to_netcdf(path, engine="scipy")`` writes
        it (what ``gravpy force --out result.nc`` does).

        Parameters
        ----------
        split_complex : bool
            Real and imaginary parts as separate float variables (for NetCDF).

        Returns
        -------
        xarray.Dataset
            Dimensions ``config`` (names), ``harmonic`` (n), ``d0`` (m), and for
            ``bar_coefficients`` also ``rotor`` and ``rotor_harmonic`` (0 to angles/2).
            Variables: ``coefficient`` (N), ``gamma`` (kg m-2), ``force_amplitude`` (N),
            ``force_phase_deg`` (degree, as in JSON and :meth:`to_dataframe`), ``static_force`` (N, over config and d0),
            ``bar_coefficients`` (N, over d0, rotor and rotor_harmonic), and where the result
            has them ``velocity`` (m s-1), ``displacement_amplitude`` (m), ``power`` (W),
            ``gamma_error`` and ``gamma_roundoff`` (kg m-2); each with ``units`` and
            ``long_name`` attributes. Dataset attributes: ``gravpy_version``, ``setup`` and
            ``resolution`` (JSON strings, as the ``meta`` of ``--json``) and ``detector_mode``.

        Raises
        ------
        gravpy._optional.MissingDependencyError
            An ImportError with the hint ``pip install xarray`` (``pip install ".[xarray]"`` in a checkout) when xarray is missing.
        """
        from . import labelled

        ds = labelled.sweep_dataset(self)
        return labelled.split_complex(ds) if split_complex else ds

    def to_dataframe(self) -> "pandas.DataFrame":
        """The result as a tidy ``pandas.DataFrame`` (needs the ``pandas`` extra).

        Returns
        -------
        pandas.DataFrame
            One row per (configuration, harmonic, distance), the columns of :meth:`records`
            (those of ``gravpy force --out FILE.csv``: ``config``, ``harmonic``, ``d0`` in m,
            ``force_amplitude`` in N, ``force_phase_deg``, ``gamma_abs`` in kg/m^2,
            ``gamma_phase_deg``, ...); ``DataFrame.attrs`` holds the provenance of
            :meth:`to_xarray`.

        Raises
        ------
        gravpy._optional.MissingDependencyError
            An ImportError with the hint ``pip install pandas`` (``pip install ".[pandas]"`` in a checkout) when pandas is missing.
        """
        from . import labelled

        return labelled.dataframe(self.records(), labelled.provenance_attrs(
            self.setup, self.resolution, detector_mode=self.mode))


def _as_distances(d0: Union[float, Iterable[float], FloatArray]) -> FloatArray:
    check_count("d0 (distances)", sized_count(d0), MAX_D0_COUNT)
    try:
        raw = np.asarray(d0)
        if np.iscomplexobj(raw):
            raise TypeError
        arr = np.atleast_1d(np.asarray(raw, dtype=np.float64))
    except (TypeError, ValueError):
        raise InvalidValueError(f"d0 = {d0!r} is not allowed: it must be real distances in m") from None
    if arr.ndim != 1 or arr.size == 0:
        raise InvalidValueError(f"d0 must be a number or a non-empty 1-D sequence of m, got shape {arr.shape}")
    check_count("d0 (distances)", arr.size, MAX_D0_COUNT)
    return np.ascontiguousarray(arr)


@overload
def sweep(
    setup: TestMassSetup,
    d0: Union[float, Sequence[float], FloatArray] = ...,
    *,
    configs: Union[str, Sequence[str], None] = ...,
    harmonics: Union[int, Sequence[int]] = ...,
    resolution: Optional[Resolution] = ...,
    threads: Optional[int] = ...,
    progress: bool = ...,
    mode: Union[str, tuple[npt.ArrayLike, npt.ArrayLike]] = ...,
    error_estimate: bool = ...,
    tolerance: float = ...,
    executor: Any = ...,
    force: bool = ...,
    error_bar: bool = ...,
) -> TestMassResult: ...


@overload
def sweep(
    setup: Optional[Setup] = ...,
    d0: Union[float, Sequence[float], FloatArray] = ...,
    *,
    configs: Union[str, Sequence[str], None] = ...,
    harmonics: Union[int, Sequence[int]] = ...,
    resolution: Optional[Resolution] = ...,
    threads: Optional[int] = ...,
    progress: bool = ...,
    mode: Union[str, tuple[npt.ArrayLike, npt.ArrayLike]] = ...,
    error_estimate: bool = ...,
    tolerance: float = ...,
    executor: Any = ...,
    force: bool = ...,
    error_bar: bool = ...,
) -> SweepResult: ...


@checked
def sweep(
    setup: Union[Setup, TestMassSetup, None] = None,
    d0: Union[float, Sequence[float], FloatArray] = 0.3,
    *,
    configs: Union[str, Sequence[str], None] = None,
    harmonics: Union[int, Sequence[int]] = (2, 4),
    resolution: Optional[Resolution] = None,
    threads: Optional[int] = None,
    progress: bool = False,
    mode: Union[str, tuple[npt.ArrayLike, npt.ArrayLike]] = "bending1",
    error_estimate: bool = False,
    tolerance: float = 1e-4,
    executor: Any = None,
    force: bool = False,
    error_bar: bool = True,
) -> Union[SweepResult, TestMassResult]:
    """Compute the modal force harmonics and detector response over distances d0.

    On a :class:`~gravpy.TestMassSetup` it returns a :class:`~gravpy.TestMassResult`
    instead: the force and torque on the rigid test mass (``.force``, ``.torque``, complex
    (config, harmonic, distance, 3), |F_n| = 2 |c_n|) with their error bars
    (``.force_error``, ``.torque_error``, unless ``error_bar=False``); ``mode``,
    ``error_estimate``, ``tolerance`` and ``executor`` apply to a beam only.

    Parameters
    ----------
    setup : Setup, optional
        The experiment; the paper's setup when omitted.
    d0 : float or sequence of float
        Distances between the detector axis and the rotation centres, m.
    configs : str or sequence of str, optional
        Configuration names such as ``"CCW-CW"``; all of the setup's when omitted.
    harmonics : sequence of int
        Harmonics n >= 1 to report.
    resolution : Resolution, optional
        Numerical resolution; :meth:`Resolution.default` when omitted.
    threads : int, optional
        Worker threads (default: all cores). Results do not depend on it.
    progress : bool
        Show a tqdm progress bar over the distances.
    mode : str or (x, U)
        Detector mode to project on: ``"bending1"`` (default, the paper's), ``"bending2"``,
        ``"bending3"``, ``"translation"``, ``"rotation"``, or samples ``(x, U)`` of your own
        shape (x from 0 to the detector length, m), interpolated by a cubic spline.
    error_estimate : bool
        Also evaluate with each resolution axis refined twofold (about 15 times the cost) and
        report ``gamma_error``; warns (``NumericalAccuracyWarning``) where it exceeds
        ``tolerance`` relative to |Gamma|.
    tolerance : float
        Relative error above which ``error_estimate`` warns.
    executor : concurrent.futures.Executor or dask.distributed.Client, optional
        Run chunks of distances there (:func:`chunked_sweep`); the result is bit-identical
        to the local one. Default: this process, parallel through rayon.
    force : bool
        Compute even when the cost estimate is over the budget
        (:data:`gravpy._engine.limits.MAX_INTERACTIONS`, the "Limits" section of docs/guide.md),
        and return results the precision guard would refuse as noise.
    error_bar : bool
        Report ``gamma_error``, the numerical error bar (a few per cent of the cost), and
        guard on it: a ``NumericalAccuracyWarning`` where it exceeds
        :data:`~gravpy._engine.accuracy.RELATIVE_WARNING` (1e-3) of |Gamma|, and a
        :class:`~gravpy.errors.GravpyError` naming d0 where it reaches |Gamma| itself (the
        result is round-off or discretisation noise) unless ``force``.

    Returns
    -------
    SweepResult

    Raises
    ------
    GravpyError
        A ValueError: invalid arguments, work over the budget, or (with ``error_bar``) a
        result no larger than its error bar, unless ``force``.
    """
    if isinstance(setup, TestMassSetup):
        return test_mass_sweep(
            setup, d0 if isinstance(d0, (int, float)) else [float(x) for x in d0], configs,
            harmonics, resolution, threads, progress, force, error_bar,
        )
    if isinstance(configs, str):  # one name, not its characters
        configs = [configs]
    if not force:
        check_cost(
            setup if isinstance(setup, Setup) else None,
            resolution if isinstance(resolution, Resolution) else Resolution.default(),
            sized_count(d0) or 1,
        )
    if executor is not None:
        return chunked_sweep(
            setup, d0, configs=configs, harmonics=[harmonics] if isinstance(harmonics, int) else harmonics, resolution=resolution,
            executor=executor, threads=threads, progress=progress, mode=mode,
            error_estimate=error_estimate, tolerance=tolerance, force=force, error_bar=error_bar,
        )
    result = _local_sweep(setup, d0, configs, harmonics, resolution, threads, progress, mode,
                          error_estimate, error_bar)
    check_precision(result, error_estimate, tolerance, force or forced())
    return result


def _local_sweep(
    setup: Optional[Setup],
    d0: Union[float, Sequence[float], FloatArray],
    configs: Optional[Sequence[str]],
    harmonics: Union[int, Sequence[int]],
    resolution: Optional[Resolution],
    threads: Optional[int],
    progress: bool,
    mode: Union[str, tuple[npt.ArrayLike, npt.ArrayLike]],
    error_estimate: bool,
    error_bar: bool,
) -> SweepResult:
    """:func:`sweep` in this process, with its error bar but without the warnings and
    refusals it drives (:func:`~gravpy._engine.precision_guard.check_precision`, which the caller runs once over the whole
    sweep, also when chunks of it ran on an executor)."""
    setup = setup if setup is not None else paper_setup()
    resolution = resolution if resolution is not None else Resolution.default()
    if not isinstance(setup, Setup):
        raise ArgumentTypeError(f"setup must be a gravpy.Setup, got {type(setup).__name__}")
    if not isinstance(resolution, Resolution):
        raise ArgumentTypeError(f"resolution must be a gravpy.Resolution, got {type(resolution).__name__}")
    distances = _as_distances(d0)
    names = list(configs) if configs is not None else setup.configuration_names()
    if isinstance(harmonics, int):  # numpy integers are ints by now (@checked)
        harmonics = [harmonics]
    harmonic_list = checked_harmonics(harmonics, resolution.angles, threads)
    mode_name: Optional[str] = None
    samples: Optional[tuple[FloatArray, FloatArray]] = None
    if isinstance(mode, str):
        mode_name = mode
    else:
        x, u = mode
        samples = (
            np.ascontiguousarray(x, dtype=np.float64),
            np.ascontiguousarray(u, dtype=np.float64),
        )
    # The error bar is the extension's (gravkernel::ErrorBar, docs/design.md "Error model");
    # the opt-in full estimate refines every axis itself, so it needs no embedded rules.
    bar_parts = "roundoff" if error_estimate else "full" if error_bar else None
    with distance_progress(progress, int(distances.size)) as callback:
        raw = _gravpy.sweep(
            setup.to_dict(),
            distances,
            resolution.to_dict(),
            names,
            harmonic_list,
            threads,
            callback,
            mode_name,
            samples,
            False,
            bar_parts,
        )
    gamma_error: Optional[FloatArray] = raw.get("gamma_error")
    gamma_roundoff: Optional[FloatArray] = raw.get("gamma_roundoff")
    if error_estimate:
        assert gamma_error is not None
        for axis in RESOLUTION_AXES:
            fine = sweep(setup, distances, configs=names, harmonics=harmonic_list, force=True,
                         resolution=resolution.refined(axis), threads=threads, mode=mode,
                         error_bar=False)
            gamma_error = gamma_error + np.abs(fine.gamma - raw["gamma"])
    return SweepResult(
        setup=setup,
        resolution=resolution,
        configs=tuple(names),
        harmonics=np.asarray(harmonic_list, dtype=np.int64),
        d0=distances,
        coefficient=raw["coefficient"],
        gamma=raw["gamma"],
        velocity=raw.get("velocity"),
        force_amplitude=raw["force_amplitude"],
        force_phase=raw["force_phase"],
        displacement_amplitude=raw.get("displacement_amplitude"),
        power=raw.get("power"),
        static_force=raw["static_force"],
        bar_coefficients=raw["bar_coefficients"],
        mode=mode_name if mode_name is not None else "sampled",
        gamma_error=gamma_error,
        gamma_roundoff=gamma_roundoff,
    )


# --- sweeps on an executor ---------------------------------------------------------------


@dataclass(frozen=True)
class _SweepTask:
    """One chunk of distances of a sweep, in plain (picklable) form."""

    setup: dict[str, Any]
    resolution: dict[str, Any]
    d0: tuple[float, ...]
    configs: Optional[tuple[str, ...]]
    harmonics: tuple[int, ...]
    threads: Optional[int]
    options: dict[str, Any] = dataclasses.field(default_factory=dict)


def _sweep_worker(task: _SweepTask) -> SweepResult:
    """Run one chunk (top level, so every executor can pickle it), without the warnings and
    refusals of the error bar: the caller runs them once over all chunks (a worker's
    warnings would not reach it from another process)."""
    o = task.options
    return _local_sweep(
        Setup.from_dict(task.setup), list(task.d0), task.configs, task.harmonics,
        Resolution.from_dict(task.resolution), task.threads, False, o["mode"],
        o["error_estimate"], o["error_bar"],
    )


#: SweepResult fields whose distance axis is the first (all other arrays: the last).
_DISTANCE_FIRST = ("d0", "bar_coefficients")


def _concatenate(parts: list[SweepResult]) -> SweepResult:
    first = parts[0]
    changes: dict[str, Any] = {}
    for f in dataclasses.fields(SweepResult):
        value = getattr(first, f.name)
        if f.name == "harmonics" or not isinstance(value, np.ndarray):
            continue
        axis = 0 if f.name in _DISTANCE_FIRST else -1
        changes[f.name] = np.concatenate([getattr(p, f.name) for p in parts], axis=axis)
    return dataclasses.replace(first, **changes)


@checked
def chunked_sweep(
    setup: Optional[Setup] = None,
    d0: Union[float, Sequence[float], npt.NDArray[np.float64]] = 0.3,
    *,
    configs: Optional[Sequence[str]] = None,
    harmonics: Sequence[int] = (2, 4),
    resolution: Optional[Resolution] = None,
    executor: Any = None,
    chunk_size: int = 4,
    threads: Optional[int] = None,
    progress: bool = False,
    mode: Union[str, tuple[npt.ArrayLike, npt.ArrayLike]] = "bending1",
    error_estimate: bool = False,
    tolerance: float = 1e-4,
    force: bool = False,
    error_bar: bool = True,
) -> SweepResult:
    """:func:`gravpy.sweep` with the distances split into chunks run on ``executor``.

    Every distance is computed independently, so the result is bit-identical to the local
    sweep. With ``executor=None`` this is exactly :func:`gravpy.sweep`.

    Parameters
    ----------
    setup, d0, configs, harmonics, resolution, progress
        As :func:`gravpy.sweep`.
    executor : None, concurrent.futures.Executor or dask.distributed.Client
        Where the chunks run (:func:`~gravpy._engine.executors.map_chunks`).
    chunk_size : int
        Distances per chunk.
    threads : int, optional
        Threads per chunk (default: 1 on an executor, where the workers already use the
        cores; all cores locally).
    mode, error_estimate, tolerance, force, error_bar
        As :func:`gravpy.sweep` (checked here, before any chunk is sent, and so is the cost
        budget unless ``force``).

    Returns
    -------
    SweepResult
        The chunks' results joined along d0, with the caller's setup and resolution.
    """
    s = setup if setup is not None else paper_setup()
    r = resolution if resolution is not None else Resolution.default()
    distances = np.atleast_1d(np.asarray(d0, dtype=np.float64))
    options: dict[str, Any] = dict(mode=mode, error_estimate=error_estimate, error_bar=error_bar)
    if executor is None:
        return sweep(
            s, distances, configs=configs, harmonics=harmonics, resolution=r,
            threads=threads, progress=progress, tolerance=tolerance, force=force, **options,
        )
    from .executors import check_executor, chunked, map_chunks  # only with an executor

    check_executor(executor)
    if not (force or forced()):
        check_cost(s, r, sized_count(distances) or 1)
    if distances.ndim != 1 or distances.size == 0:
        raise InvalidValueError(
            f"d0 must be a number or a non-empty 1-D sequence of m, got shape {distances.shape}"
        )
    ranges = chunked(int(distances.size), chunk_size)
    tasks = [
        _SweepTask(
            setup=s.to_dict(),
            resolution=r.to_dict(),
            d0=tuple(float(x) for x in distances[rg.start : rg.stop]),
            configs=tuple(configs) if configs is not None else None,
            harmonics=tuple(int(n) for n in harmonics),
            threads=threads if threads is not None else 1,
            options=dict(options),
        )
        for rg in ranges
    ]
    parts = map_chunks(
        _sweep_worker, tasks, executor=executor, progress=progress,
        desc="gravpy sweep", sizes=[len(rg) for rg in ranges], unit="d0",
    )
    # The parts rebuilt setup and resolution from dicts: hand back the caller's objects.
    result = dataclasses.replace(_concatenate(parts), setup=s, resolution=r)
    check_precision(result, error_estimate, tolerance, force or forced())
    return result
