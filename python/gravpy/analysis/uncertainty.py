"""Model uncertainty of Gamma by Sobol quasi-Monte Carlo (paper Sec. "Measurement uncertainty").

The paper estimates the standard uncertainty of the model coefficient Gamma (Eq. 2) with a
quasi-Monte Carlo over the model's inputs: 2000 Sobol points, normally distributed inputs with
the standard uncertainties of Sec. MU, one run per setup variation and distance used in the
experiment (Table 1, rows "Model parameter amplitude / phase": max. 0.14 % and 0.24 deg).

Here every sample is a full :func:`gravpy.sweep` of the perturbed setup over all distances,
configurations and harmonics. The inputs (:func:`paper_inputs`) are, each one Sobol dimension:

- detector length, width and height, 0.01 mm each; each bar's length, width and height,
  0.01 mm each ("detector and transmitter dimensions");
- detector and bar masses, 100 mg each;
- each bar's rotation-centre x and z offset, 0.20 mm each;
- each bar's eccentricity, both components (along and across the bar), 1 um each;
- the angle difference between the bars (``phase_offset_deg`` of bar 2 and any further bar),
  0.10 deg;
- the angular misalignment between the detector axis and the line of rotation centres,
  0.03 deg.

The detector's measured resonance frequency, its bending stiffness and Q are kept fixed: they
are measured (Table S1, SDOF fit) and Gamma does not depend on them. The uncertainty of d0 is
not a model input either; the error budget (:mod:`gravpy.analysis.budget`) carries it, scaled by the
power-law exponent. (The paper's Sec. MU also lists a y offset per rotation centre: a common y
offset is d0, and a differential one is, to first order, the misalignment.)

The Sobol points are scrambled with ``seed`` and mapped to normal deviates with
``scipy.stats.norm.ppf``, so a run is deterministic for a given seed; every sample is a pure
function of its deviates, so the result is bit-identical on any executor
(:mod:`gravpy._engine.executors`). The input shares are first-order indices of a linear variance
decomposition: the squared standardised regression coefficients of the output on the
deviates, over the QMC samples. The perturbations are tiny, so the response is linear to high
accuracy; :attr:`UncertaintyResult.abs_linear_r2` shows how much of the variance the linear
model explains.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Optional, Sequence, Union

import numpy as np

from .._engine.arrays import ComplexArray, FloatArray, IntArray
from .._engine.arguments import checked
from .._engine.executors import ExecutorLike, chunked, map_chunks
from .._engine.limits import forced
from .._engine.resolution import AxisRule, Resolution
from .._engine.setups import Setup, paper_setup
from .._engine.sweep import sweep
from .perturbation import locate_input, perturbed_setup
from .sobol import linear_shares, sobol_deviates
from ..errors import ConfigurationError, InvalidValueError, MissingValueError, OutOfRangeError

if TYPE_CHECKING:
    import pandas
    import xarray

__all__ = [
    "UncertainInput",
    "UncertaintyResult",
    "MEASURED_D0",
    "DIMENSION_SU",
    "MASS_SU",
    "CENTRE_SU",
    "ECCENTRICITY_SU",
    "ANGLE_DIFFERENCE_SU_DEG",
    "MISALIGNMENT_SU_DEG",
    "paper_inputs",
    "two_bar_configurations",
    "qmc_resolution",
    "perturbed_setup",
    "checked_request",
    "model_uncertainty",
]


#: Distances of the paper's measurements, m: 300 to 420 mm (Table "overview": 0.3...0.42 m),
#: here in 10 mm steps.
MEASURED_D0: FloatArray = np.round(np.linspace(0.300, 0.420, 13), 12)

#: Standard uncertainties of Sec. MU (SI units; angles in degrees).
DIMENSION_SU = 0.01e-3
MASS_SU = 100e-6
CENTRE_SU = 0.20e-3
ECCENTRICITY_SU = 1e-6
ANGLE_DIFFERENCE_SU_DEG = 0.10
MISALIGNMENT_SU_DEG = 0.03

@dataclass(frozen=True)
class UncertainInput:
    """One scalar model input with a normally distributed error.

    Parameters
    ----------
    name : str
        The setup field: ``"detector.length"``, ``"bars[1].x"``, ``"misalignment_deg"``.
    standard_uncertainty : float
        In the field's unit (m, kg, degrees).
    group : str
        The Table 1 row it belongs to (shares of a group add up).
    """

    name: str
    standard_uncertainty: float
    group: str = ""


@checked
def paper_inputs(setup: Optional[Setup] = None) -> tuple[UncertainInput, ...]:
    """The inputs and standard uncertainties of the paper's Sec. MU for ``setup``'s bars."""
    s = setup if setup is not None else paper_setup()
    dims = "transmitter/detector dimensions"
    masses = "transmitter/detector mass"
    out = [UncertainInput(f"detector.{f}", DIMENSION_SU, dims) for f in ("length", "width", "height")]
    out.append(UncertainInput("detector.mass", MASS_SU, masses))
    for i in range(len(s.bars)):
        b = f"bars[{i}]"
        out += [UncertainInput(f"{b}.{f}", DIMENSION_SU, dims) for f in ("length", "width", "height")]
        out.append(UncertainInput(f"{b}.mass", MASS_SU, masses))
        out += [UncertainInput(f"{b}.{f}", CENTRE_SU, "rotation centre x/z offset") for f in ("x", "z")]
        out += [
            UncertainInput(f"{b}.{f}", ECCENTRICITY_SU, "bar eccentricity")
            for f in ("eccentricity_x", "eccentricity_y")
        ]
        if i > 0:
            # The bar angle difference: bar 1's angle is the reference.
            out.append(
                UncertainInput(f"{b}.phase_offset_deg", ANGLE_DIFFERENCE_SU_DEG, "bar angle difference")
            )
    out.append(
        UncertainInput("misalignment_deg", MISALIGNMENT_SU_DEG, "transmitter/detector angular misalignment")
    )
    return tuple(out)


def two_bar_configurations(setup: Setup) -> list[str]:
    """The configurations in which every bar turns (the paper's measured ones)."""
    return [c for c in setup.configuration_names() if "off" not in c.split("-")]


def qmc_resolution() -> Resolution:
    """The resolution used by the QMC by default: Gauss-Legendre, 24 x 2 x 2 nodes per bar,
    48 x 2 x 2 detector nodes, 64 angles.

    About 15x cheaper than :meth:`Resolution.default` and within ~3e-5 of it in |Gamma| over
    d0 = 300..420 mm; the quadrature error is smooth in the inputs and nearly the same for
    every sample, so the standard uncertainties agree with those at the default resolution
    far better than that (``python_tests/test_uncertainty.py`` checks it).
    """
    return Resolution.default().replace(
        bar_length=AxisRule(4, 6),
        bar_width=AxisRule(1, 2),
        bar_height=AxisRule(1, 2),
        detector_length=AxisRule(8, 6),
        detector_width=AxisRule(1, 2),
        detector_height=AxisRule(1, 2),
        angles=64,
    )


@dataclass(frozen=True)
class _QmcTask:
    """One chunk of QMC samples, in plain (picklable) form."""

    setup: dict[str, Any]
    resolution: dict[str, Any]
    d0: tuple[float, ...]
    configs: tuple[str, ...]
    harmonics: tuple[int, ...]
    names: tuple[str, ...]
    deltas: FloatArray  # (samples in chunk, inputs), in the inputs' units
    threads: Optional[int]
    #: ``--force`` of the caller: a worker (another process, or an executor's thread) does not
    #: see the caller's :func:`~gravpy._engine.limits.forcing` block.
    force: bool = False


def _qmc_worker(task: _QmcTask) -> ComplexArray:
    """Gamma (sample, config, harmonic, distance) of one chunk (top level: picklable)."""
    resolution = Resolution.from_dict(task.resolution)
    out = np.empty(
        (task.deltas.shape[0], len(task.configs), len(task.harmonics), len(task.d0)),
        dtype=np.complex128,
    )
    for k, row in enumerate(task.deltas):
        s = Setup.from_dict(perturbed_setup(task.setup, task.names, row.tolist()))
        r = sweep(
            s, list(task.d0), configs=task.configs, harmonics=task.harmonics,
            resolution=resolution, threads=task.threads,
            # The spread over the inputs' tolerances, not the numerics: no per-sample error bar.
            error_bar=False, force=task.force,
        )
        out[k] = r.gamma
    return out


@dataclass(frozen=True)
class UncertaintyResult:
    """The QMC's statistics on the grid (configuration, harmonic, distance).

    Attributes
    ----------
    configs, harmonics, d0
        The grid (d0 in m).
    inputs : tuple of UncertainInput
        The perturbed inputs, in Sobol-dimension order.
    samples, seed : int
        Sobol points (a power of two) and the scrambling seed.
    resolution : Resolution
        What each sample was computed with.
    deviates : ndarray (sample, input)
        The standard normal deviates; the perturbation is ``deviates * su``.
    gamma_samples : complex ndarray (sample, config, harmonic, distance)
        Gamma of every sample, kg/m^2.
    nominal : complex ndarray
        Gamma of the unperturbed setup.
    mean : complex ndarray
        Mean Gamma over the samples.
    gamma_abs : ndarray
        Mean of |Gamma| over the samples.
    gamma_rel_su : ndarray
        Standard uncertainty of |Gamma|, relative to ``gamma_abs``.
    phase_su_deg : ndarray
        Standard uncertainty of the phase of Gamma, degrees.
    abs_shares, phase_shares : ndarray (input, config, harmonic, distance)
        First-order variance shares of |Gamma| and of the phase (squared standardised
        regression coefficients).
    abs_linear_r2, phase_linear_r2 : ndarray
        Fraction of the variance the linear model explains (the shares add up to it).
    setup : Setup or None
        The nominal setup (``None`` in results built by hand).
    """

    configs: tuple[str, ...]
    harmonics: IntArray
    d0: FloatArray
    inputs: tuple[UncertainInput, ...]
    samples: int
    seed: int
    resolution: Resolution
    deviates: FloatArray
    gamma_samples: ComplexArray
    nominal: ComplexArray
    mean: ComplexArray
    gamma_abs: FloatArray
    gamma_rel_su: FloatArray
    phase_su_deg: FloatArray
    abs_shares: FloatArray
    phase_shares: FloatArray
    abs_linear_r2: FloatArray
    phase_linear_r2: FloatArray
    setup: Optional[Setup] = None

    def index(self, config: str, harmonic: int) -> tuple[int, int]:
        """Axis-0 and axis-1 indices of ``config`` and ``harmonic`` in the grid.

        Parameters
        ----------
        config : str
        harmonic : int

        Returns
        -------
        tuple of int
            Their indices; ``ValueError`` when the QMC did not cover them.
        """
        try:
            return self.configs.index(config), int(np.flatnonzero(self.harmonics == harmonic)[0])
        except (ValueError, IndexError):
            raise InvalidValueError(
                f"the QMC result has no {config} n = {harmonic}: it has {list(self.configs)}, "
                f"n = {self.harmonics.tolist()}"
            ) from None

    @property
    def input_names(self) -> list[str]:
        """Names of the inputs, in share order."""
        return [i.name for i in self.inputs]

    def group_shares(self, quantity: str = "abs") -> dict[str, FloatArray]:
        """Shares added up per Table 1 group (``quantity``: ``"abs"`` or ``"phase"``)."""
        shares = self._shares(quantity)
        out: dict[str, FloatArray] = {}
        for k, inp in enumerate(self.inputs):
            key = inp.group or inp.name
            out[key] = out.get(key, np.zeros(shares.shape[1:])) + shares[k]
        return out

    def _shares(self, quantity: str) -> FloatArray:
        if quantity == "abs":
            return self.abs_shares
        if quantity == "phase":
            return self.phase_shares
        raise InvalidValueError(f"quantity = {quantity!r} is not allowed: use 'abs' or 'phase'")

    def ranking(self, quantity: str = "abs", by_group: bool = False) -> list[tuple[str, float]]:
        """Inputs (or groups) by their share of the variance, largest first, weighted by
        each grid point's variance (the share of the summed variance)."""
        su = self.gamma_rel_su if quantity == "abs" else self.phase_su_deg
        weight = su**2 / np.sum(su**2)
        if by_group:
            items = [(k, float(np.sum(v * weight))) for k, v in self.group_shares(quantity).items()]
        else:
            shares = self._shares(quantity)
            items = [(n, float(np.sum(shares[k] * weight))) for k, n in enumerate(self.input_names)]
        return sorted(items, key=lambda t: -t[1])

    def maximum(self, quantity: str = "abs") -> dict[str, Any]:
        """The largest standard uncertainty over the grid, where it is, and its dominant
        input: keys ``value`` (relative, or degrees), ``config``, ``harmonic``, ``d0``,
        ``dominant`` and ``dominant_share``."""
        su = self.gamma_rel_su if quantity == "abs" else self.phase_su_deg
        shares = self._shares(quantity)
        i, j, k = np.unravel_index(int(np.argmax(su)), su.shape)
        top = int(np.argmax(shares[:, i, j, k]))
        return {
            "value": float(su[i, j, k]),
            "config": self.configs[i],
            "harmonic": int(self.harmonics[j]),
            "d0": float(self.d0[k]),
            "dominant": self.input_names[top],
            "dominant_share": float(shares[top, i, j, k]),
        }

    def records(self) -> list[dict[str, Any]]:
        """One dict per (configuration, harmonic, distance): ``config``, ``harmonic``,
        ``d0``, ``gamma_abs``, ``gamma_phase_deg``, ``gamma_rel_su``, ``phase_su_deg``, the
        dominant inputs and their shares."""
        rows = []
        names = self.input_names
        for i, config in enumerate(self.configs):
            for j, n in enumerate(self.harmonics.tolist()):
                for k, d in enumerate(self.d0.tolist()):
                    a = int(np.argmax(self.abs_shares[:, i, j, k]))
                    p = int(np.argmax(self.phase_shares[:, i, j, k]))
                    rows.append(
                        {
                            "config": config,
                            "harmonic": n,
                            "d0": d,
                            "gamma_abs": float(self.gamma_abs[i, j, k]),
                            "gamma_phase_deg": float(np.degrees(np.angle(self.mean[i, j, k]))),
                            "gamma_rel_su": float(self.gamma_rel_su[i, j, k]),
                            "phase_su_deg": float(self.phase_su_deg[i, j, k]),
                            "dominant_abs": names[a],
                            "dominant_abs_share": float(self.abs_shares[a, i, j, k]),
                            "dominant_phase": names[p],
                            "dominant_phase_share": float(self.phase_shares[p, i, j, k]),
                        }
                    )
        return rows

    def to_xarray(self, *, split_complex: bool = False) -> "xarray.Dataset":
        """The QMC result as a labelled ``xarray.Dataset`` (needs the ``xarray`` extra):
        Gamma complex (kg m-2), its uncertainty in amplitude (relative) and phase (degrees).

        Parameters
        ----------
        split_complex : bool
            Each complex ``x`` as float ``x_real`` and ``x_imag`` instead, for NetCDF.

        Returns
        -------
        xarray.Dataset
            Dimensions ``config``, ``harmonic``, ``d0`` (m), ``input`` (coordinates
            ``input_group``, ``input_units``, ``input_standard_uncertainty``: in the unit of
            ``input_units``, so without a ``units`` attribute) and ``sample``;
            every field with ``units`` and ``long_name``; the provenance (``setup`` and
            ``resolution`` as JSON, ``samples``, ``seed``, ...) in the attributes.

        Raises
        ------
        gravpy._optional.MissingDependencyError
            With the hint ``pip install xarray`` (``pip install ".[xarray]"`` in a checkout) when xarray is missing.
        """
        from . import labelled

        ds = labelled.uncertainty_dataset(self)
        return labelled.split_complex(ds) if split_complex else ds

    def to_dataframe(self) -> "pandas.DataFrame":
        """The result as a tidy ``pandas.DataFrame`` (needs the ``pandas`` extra, else a
        ``MissingDependencyError`` with its install hint).

        Returns
        -------
        pandas.DataFrame
            The rows of :meth:`records` (``gravpy uncertainty --out FILE.csv``), the
            provenance of :meth:`to_xarray` in ``DataFrame.attrs``.
        """
        from . import labelled

        return labelled.dataframe(self.records(), labelled.uncertainty_attrs(self))


def checked_request(
    setup: Optional[Setup],
    d0: Union[float, Sequence[float], FloatArray, None],
    configs: Optional[Sequence[str]],
    inputs: Optional[Sequence[UncertainInput]],
    resolution: Optional[Resolution],
    threads: Optional[int],
) -> tuple[Setup, Resolution, FloatArray, list[str], tuple[UncertainInput, ...]]:
    """The defaults and checks shared by the QMC and the linear path: (setup, resolution,
    distances, configurations, inputs); ValueError naming the argument when one is wrong."""
    s = setup if setup is not None else paper_setup()
    r = resolution if resolution is not None else qmc_resolution()
    distances = MEASURED_D0 if d0 is None else np.atleast_1d(np.asarray(d0, dtype=np.float64))
    if distances.ndim != 1 or distances.size == 0:
        raise InvalidValueError(f"d0 must be a number or a non-empty 1-D sequence of m, got shape {distances.shape}")
    for d in distances:
        s.check_distance(float(d))
    names = list(configs) if configs is not None else two_bar_configurations(s)
    allowed = s.configuration_names()
    for c in names:
        if c not in allowed:
            raise ConfigurationError(f"config = {c!r} is not allowed: this setup has {allowed}")
    if threads is not None and int(threads) < 1:
        raise OutOfRangeError(f"threads = {threads} is not allowed: it must be an integer >= 1")
    inp = tuple(inputs) if inputs is not None else paper_inputs(s)
    if not inp:
        raise MissingValueError("inputs must not be empty")
    for i in inp:
        locate_input(i.name, len(s.bars))
        if not (np.isfinite(i.standard_uncertainty) and i.standard_uncertainty >= 0):
            raise OutOfRangeError(
                f"input {i.name!r}: standard_uncertainty = {i.standard_uncertainty!r} is not "
                "allowed: it must be finite and >= 0"
            )
    if len({i.name for i in inp}) != len(inp):
        raise InvalidValueError("inputs must not name a field twice")
    return s, r, distances, names, inp


@checked
def model_uncertainty(
    setup: Optional[Setup] = None,
    d0: Union[float, Sequence[float], FloatArray, None] = None,
    *,
    configs: Optional[Sequence[str]] = None,
    harmonics: Sequence[int] = (2, 4),
    inputs: Optional[Sequence[UncertainInput]] = None,
    samples: int = 2048,
    seed: int = 0,
    resolution: Optional[Resolution] = None,
    executor: ExecutorLike = None,
    chunk_size: int = 32,
    threads: Optional[int] = None,
    progress: bool = False,
) -> UncertaintyResult:
    """Standard uncertainty of Gamma by Sobol quasi-Monte Carlo (paper Sec. MU).

    Parameters
    ----------
    setup : Setup, optional
        The nominal setup (default: the paper's).
    d0 : float or sequence of float, optional
        Distances, m (default: :data:`MEASURED_D0`, the paper's measured 300..420 mm).
    configs : sequence of str, optional
        Configurations (default: those in which every bar turns, the paper's four).
    harmonics : sequence of int
        Harmonics n (default 2 and 4, the paper's).
    inputs : sequence of UncertainInput, optional
        The uncertain inputs (default: :func:`paper_inputs`).
    samples : int
        Sobol points, a power of two (default 2048, the paper's "2000").
    seed : int
        Scrambling seed; the result is a deterministic function of it.
    resolution : Resolution, optional
        Resolution of every sample (default: :func:`qmc_resolution`).
    executor : None, concurrent.futures.Executor or dask.distributed.Client
        Where the chunks of samples run (:func:`gravpy._engine.executors.map_chunks`); the result is
        bit-identical for any executor.
    chunk_size : int
        Samples per chunk.
    threads : int, optional
        Threads per sweep (default: all cores locally, 1 on an executor).
    progress : bool
        Show a tqdm progress bar over the samples.

    Returns
    -------
    UncertaintyResult
    """
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 2 \
            or int(samples) & (int(samples) - 1) or samples > 2**20:
        raise OutOfRangeError(
            f"samples = {samples!r} is not allowed: it must be a power of two from 2 to 2^20 "
            "(Sobol balance), e.g. 256, 1024 or 2048"
        )
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise OutOfRangeError(f"seed = {seed!r} is not allowed: it must be an integer >= 0")
    s, r, distances, names, inp = checked_request(setup, d0, configs, inputs, resolution, threads)
    samples = int(samples)
    z = sobol_deviates(len(inp), samples, int(seed))
    su = np.array([i.standard_uncertainty for i in inp], dtype=np.float64)
    deltas = z * su
    worker_threads = threads if (threads is not None or executor is None) else 1

    def task(chunk: FloatArray) -> _QmcTask:
        return _QmcTask(
            setup=s.to_dict(),
            resolution=r.to_dict(),
            d0=tuple(float(x) for x in distances),
            configs=tuple(names),
            harmonics=tuple(int(n) for n in harmonics),
            names=tuple(i.name for i in inp),
            deltas=np.ascontiguousarray(chunk),
            threads=worker_threads,
            force=forced(),
        )

    nominal = _qmc_worker(task(np.zeros((1, len(inp)))))[0]
    ranges = chunked(samples, chunk_size)
    tasks = [task(deltas[rg.start : rg.stop]) for rg in ranges]
    parts = map_chunks(
        _qmc_worker, tasks, executor=executor, progress=progress, desc="gravpy QMC",
        sizes=[len(rg) for rg in ranges], unit="sample",
    )
    g = np.concatenate(parts, axis=0)

    # Statistics (Sec. MU): relative SU of |Gamma| and SU of its phase, the phase measured
    # from the nominal value so that it never wraps.
    absolute = np.abs(g)
    gamma_abs = absolute.mean(axis=0)
    rel_su = absolute.std(axis=0, ddof=1) / gamma_abs
    dphi = np.angle(g / nominal)
    phase_su = np.degrees(dphi.std(axis=0, ddof=1))
    grid = g.shape[1:]
    # Inputs without uncertainty have no share; leave them out of the regression.
    active = su > 0
    abs_shares = np.zeros((len(inp), absolute[0].size))
    phase_shares = np.zeros_like(abs_shares)
    abs_r2 = phase_r2 = np.ones(absolute[0].size)
    if np.any(active):
        abs_shares[active], abs_r2 = linear_shares(z[:, active], absolute.reshape(samples, -1))
        phase_shares[active], phase_r2 = linear_shares(z[:, active], dphi.reshape(samples, -1))
    return UncertaintyResult(
        configs=tuple(names),
        harmonics=np.asarray([int(n) for n in harmonics], dtype=np.int64),
        d0=np.asarray(distances, dtype=np.float64),
        inputs=inp,
        samples=samples,
        seed=int(seed),
        resolution=r,
        deviates=z,
        gamma_samples=g,
        nominal=nominal,
        mean=g.mean(axis=0),
        gamma_abs=gamma_abs,
        gamma_rel_su=rel_su,
        phase_su_deg=phase_su,
        abs_shares=abs_shares.reshape((len(inp),) + grid),
        phase_shares=phase_shares.reshape((len(inp),) + grid),
        abs_linear_r2=abs_r2.reshape(grid),
        phase_linear_r2=phase_r2.reshape(grid),
        setup=s,
    )
