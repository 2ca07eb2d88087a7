"""The estimate of G from measured detector amplitudes (paper Eq. 2, Sec. 3, Fig. 5).

Each measurement (a fitted SDOF sweep at one configuration, harmonic and distance) gives

    G_i = v_b0 omega0 / (Q_d Gamma(d0))        (Eq. 2, solved for G),

complex: its modulus is the estimate, its argument the phase difference between measurement
and theory (Fig. S2). Each measurement uses its own Q_d and omega0 = 2 pi f0 from its fit, and
the model Gamma interpolated at its d0: a power law for the amplitude and linear for the phase
(App. B). The estimates are combined by inverse-variance weighting with their statistical
uncertainties (Sec. 3); the systematic part, common to all measurements, is carried as fully
correlated; the 95 % band is k = 1.96 times the combined standard uncertainty (Fig. 5).

Per measurement, the relative uncertainties enter G with sensitivity 1 (v_b0, Q_d, omega0,
Gamma) and with the local power-law exponent a (the distance), as in Table 1
(:mod:`gravpy.analysis.budget`). The fitted amplitude and Q are correlated (both come from the same
resonance peak); a correlation coefficient, when given, enters the statistical uncertainty of
v_b0 / Q_d.

Measurements are read from and written to CSV files by :mod:`gravpy.io.measurements`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from .._engine.arrays import FloatArray
from .._engine.arguments import check_fields, checked, real_array
from .._engine.limits import MAX_D0_COUNT, MAX_GAMMA_GRID, check_count, sized_count
from .budget import PAPER_SYSTEMATICS, Systematics
from .criteria import COVERAGE_K
from .fits import fit_power_law, interpolate_phase
from .measurement_checks import check_finite, check_ranges, label_of
from .._engine.resolution import Resolution
from .sdof import SdofFit, SweepData, fit_sdof, synthetic_sweep
from .._engine.setups import Setup, paper_setup
from .._engine.sweep import sweep
from .uncertainty import UncertaintyResult, two_bar_configurations
from ..errors import (
    ConfigurationError,
    InvalidValueError,
    MissingValueError,
    NumericalError,
    OutOfRangeError,
    TooLargeError,
)

if TYPE_CHECKING:
    import pandas
    import xarray

__all__ = [
    "Measurement",
    "GammaModel",
    "GValue",
    "GEstimate",
    "Campaign",
    "estimate_g",
    "synthetic_campaign",
    "COVERAGE_K",
]

Interpolation = Literal["local", "global", "exact"]




@dataclass(frozen=True)
class Measurement:
    """One measurement: the SDOF fit of a sweep at a configuration, harmonic and distance.

    Parameters
    ----------
    config : str
        Rotation configuration, e.g. ``"CW-CCW"``.
    harmonic : int
        n = omega0 / Omega.
    d0 : float
        Distance, m.
    amplitude, phase_deg : float
        Fitted |v_b0| (m/s) and its phase (degrees).
    q, f0_hz : float
        Fitted Q factor and resonance frequency (Hz).
    amplitude_su, q_su, f0_hz_su : float
        Their standard uncertainties (statistical).
    phase_deg_su : float
        Standard uncertainty of the phase, degrees (NaN when unknown).
    d0_su : float
        Statistical uncertainty of d0, m (the positioning system's 1 um).
    amplitude_q_corr : float
        Correlation coefficient of the fitted amplitude and Q (0 when unknown).
    label : str
        A free-form name.

    Raises
    ------
    ValueError
        :class:`~gravpy.errors.OutOfRangeError` for a value that is not finite, not > 0
        (``d0``, ``amplitude``, ``q``, ``f0_hz``) or < 0 (their uncertainties, ``d0_su``),
        or above its bound (``MEASUREMENT_MAXIMA`` of
        :mod:`gravpy.analysis.measurement_checks`: e.g. ``amplitude`` at most 1 m/s).
    """

    config: str
    harmonic: int
    d0: float
    amplitude: float
    phase_deg: float
    q: float
    f0_hz: float
    amplitude_su: float
    q_su: float
    f0_hz_su: float
    phase_deg_su: float = float("nan")
    d0_su: float = 1e-6
    amplitude_q_corr: float = 0.0
    label: str = ""

    def __post_init__(self) -> None:
        check_fields(self)
        if isinstance(self.harmonic, bool) or int(self.harmonic) != self.harmonic or self.harmonic < 1:
            raise OutOfRangeError(f"harmonic = {self.harmonic!r} is not allowed: it must be an integer >= 1")
        object.__setattr__(self, "harmonic", int(self.harmonic))
        check_ranges(self)
        if not -1.0 <= self.amplitude_q_corr <= 1.0:
            raise OutOfRangeError(f"amplitude_q_corr = {self.amplitude_q_corr!r} is not allowed: it must be in [-1, 1]")

    @classmethod
    def from_fit(
        cls, config: str, harmonic: int, d0: float, fit: SdofFit, *, d0_su: float = 1e-6, label: str = ""
    ) -> "Measurement":
        """A measurement from an SDOF fit (uses its amplitude-Q correlation)."""
        return cls(
            config=config, harmonic=harmonic, d0=d0, amplitude=fit.amplitude,
            phase_deg=fit.phase_deg, q=fit.q, f0_hz=fit.f0_hz, amplitude_su=fit.amplitude_su,
            q_su=fit.q_su, f0_hz_su=fit.f0_hz_su, phase_deg_su=fit.phase_deg_su, d0_su=d0_su,
            amplitude_q_corr=fit.correlation("amplitude", "q"), label=label,
        )

    @property
    def velocity(self) -> complex:
        """Complex v_b0, m/s."""
        return complex(self.amplitude * np.exp(1j * math.radians(self.phase_deg)))


@dataclass(frozen=True)
class GammaModel:
    """Model Gamma on a distance grid, interpolated to any d0 (App. B).

    ``interpolation``: ``"local"`` (default) interpolates ln|Gamma| linearly in ln d0 between
    neighbouring grid distances, a power law on each interval, exact at the grid points;
    ``"global"`` is the paper's single power-law fit over the grid (App. B, Table 2), whose
    residuals (R^2 = 99.97 %) bias |Gamma| by up to a few 0.1 %; ``"exact"`` computes Gamma
    at each requested d0. The phase is interpolated linearly in every case except
    ``"exact"``; the exponent a is the local slope -d ln|Gamma| / d ln d0.
    """

    setup: Setup
    resolution: Resolution
    configs: tuple[str, ...]
    harmonics: tuple[int, ...]
    grid: FloatArray
    gamma: npt.NDArray[np.complex128]
    interpolation: Interpolation = "local"
    threads: Optional[int] = None

    @classmethod
    def build(
        cls,
        setup: Optional[Setup] = None,
        *,
        configs: Sequence[str],
        harmonics: Sequence[int],
        grid: npt.ArrayLike,
        resolution: Optional[Resolution] = None,
        interpolation: Interpolation = "local",
        threads: Optional[int] = None,
        progress: bool = False,
    ) -> "GammaModel":
        """Compute Gamma on ``grid`` (m) for the configurations and harmonics."""
        if interpolation not in ("local", "global", "exact"):
            raise InvalidValueError(f"interpolation = {interpolation!r} is not allowed: use 'local', 'global' or 'exact'")
        s = setup if setup is not None else paper_setup()
        r = resolution if resolution is not None else Resolution.default()
        check_count("grid (Gamma grid distances)", sized_count(grid), MAX_D0_COUNT)
        g = np.unique(real_array("grid", grid))
        if g.size < 3:
            raise InvalidValueError("the Gamma grid needs at least 3 distances")
        result = sweep(s, g, configs=configs, harmonics=harmonics, resolution=r, threads=threads, progress=progress)
        return cls(s, r, tuple(configs), tuple(int(n) for n in harmonics), g, result.gamma, interpolation, threads)

    def _row(self, config: str, harmonic: int) -> npt.NDArray[np.complex128]:
        try:
            i = self.configs.index(config)
        except ValueError:
            raise InvalidValueError(f"config = {config!r} is not in the model: it has {list(self.configs)}") from None
        if harmonic not in self.harmonics:
            raise InvalidValueError(f"harmonic = {harmonic} is not in the model: it has {list(self.harmonics)}")
        return np.asarray(self.gamma[i, self.harmonics.index(harmonic)])

    def at(self, config: str, harmonic: int, d0: float) -> tuple[complex, float]:
        """Gamma (kg/m^2) and the local power-law exponent a at ``d0`` (m)."""
        row = self._row(config, harmonic)
        x = self.grid
        if not x[0] <= d0 <= x[-1]:
            raise OutOfRangeError(
                f"d0 = {d0} m is outside the model grid {x[0]}..{x[-1]} m: extend the grid"
            )
        # |Gamma| = 0 (an undriven harmonic) gives -inf here and is refused by the caller.
        with np.errstate(divide="ignore", invalid="ignore"):
            lx, ly = np.log(x), np.log(np.abs(row))
            k = int(np.clip(np.searchsorted(x, d0) - 1, 0, x.size - 2))
            exponent = float(-(ly[k + 1] - ly[k]) / (lx[k + 1] - lx[k]))
        if self.interpolation == "exact":
            r = sweep(self.setup, [d0], configs=[config], harmonics=[harmonic],
                      resolution=self.resolution, threads=self.threads)
            return complex(r.gamma[0, 0, 0]), exponent
        if self.interpolation == "global":
            fit = fit_power_law(x, np.abs(row))
            modulus = float(fit(d0))
            exponent = fit.exponent
        else:
            modulus = float(np.exp(np.interp(math.log(d0), lx, ly)))
        phase = float(interpolate_phase(x, np.angle(row), d0))
        return complex(modulus * np.exp(1j * phase)), exponent


@dataclass(frozen=True)
class GValue:
    """G from one measurement.

    Attributes
    ----------
    measurement : Measurement
    gamma : complex
        Model Gamma at its d0, kg/m^2.
    exponent : float
        Local power-law exponent a.
    g_complex : complex
        v_b0 omega0 / (Q Gamma).
    g : float
        |g_complex|, the estimate, m^3 kg^-1 s^-2.
    phase_difference_deg : float
        arg(g_complex): measurement minus theory phase, degrees.
    statistical, systematic : float
        Relative standard uncertainties of g.
    """

    measurement: Measurement
    gamma: complex
    exponent: float
    g_complex: complex
    g: float
    phase_difference_deg: float
    statistical: float
    systematic: float

    @property
    def combined(self) -> float:
        """Relative combined standard uncertainty of this measurement's G."""
        return math.hypot(self.statistical, self.systematic)

    def to_dict(self) -> dict[str, Any]:
        """JSON form."""
        m = self.measurement
        return {
            "label": m.label, "config": m.config, "harmonic": m.harmonic, "d0": m.d0,
            "g": self.g, "phase_difference_deg": self.phase_difference_deg,
            "gamma_abs": abs(self.gamma), "gamma_phase_deg": math.degrees(np.angle(self.gamma)),
            "exponent": self.exponent, "statistical_rel_su": self.statistical,
            "systematic_rel_su": self.systematic, "combined_rel_su": self.combined,
        }


@dataclass(frozen=True)
class GEstimate:
    """The inverse-variance weighted G of several measurements.

    Attributes
    ----------
    g : float
        Weighted mean, m^3 kg^-1 s^-2.
    statistical, systematic, combined : float
        Its standard uncertainties (absolute, m^3 kg^-1 s^-2): from the statistical weights,
        the (fully correlated) systematic part, and both.
    k : float
        Coverage factor of the band.
    chi2_reduced : float
        Scatter of the single values about the mean against their statistical uncertainties
        (about 1 when only statistical errors differ between measurements).
    relative_spread : float
        Standard deviation of the single values relative to the mean.
    values : tuple of GValue
    reference : float
        The G the deviation is reported against (CODATA 2018), m^3 kg^-1 s^-2.
    setup, resolution : Setup and Resolution, or None
        What the model Gamma was computed with (``None`` in estimates built by hand).
    """

    g: float
    statistical: float
    systematic: float
    combined: float
    k: float
    chi2_reduced: float
    relative_spread: float
    values: tuple[GValue, ...]
    reference: float = 6.67430e-11
    setup: Optional[Setup] = None
    resolution: Optional[Resolution] = None

    @property
    def band(self) -> tuple[float, float]:
        """The k-sigma band (the 95 % band for k = 1.96)."""
        return self.g - self.k * self.combined, self.g + self.k * self.combined

    def to_dict(self) -> dict[str, Any]:
        """JSON form (absolute values, plus relative ones in percent)."""
        low, high = self.band
        return {
            "g": self.g,
            "g_su_statistical": self.statistical,
            "g_su_systematic": self.systematic,
            "g_su": self.combined,
            "g_rel_su_percent": 100 * self.combined / self.g,
            "k": self.k,
            "band_low": low,
            "band_high": high,
            "expanded_rel_percent": 100 * self.k * self.combined / self.g,
            "chi2_reduced": self.chi2_reduced,
            "relative_spread_percent": 100 * self.relative_spread,
            "deviation_from_codata_percent": 100 * (self.g / self.reference - 1),
            "n": len(self.values),
            "measurements": [v.to_dict() for v in self.values],
        }

    def to_xarray(self) -> "xarray.Dataset":
        """The estimate as a labelled ``xarray.Dataset`` (needs the ``xarray`` extra).

        Returns
        -------
        xarray.Dataset
            Dimension ``measurement`` with coordinates ``label``, ``config``, ``harmonic``
            and ``d0`` (m); per measurement ``g_single`` (m3 kg-1 s-2), the phase difference,
            the model Gamma as amplitude and phase, the exponent, the relative uncertainties
            and the fitted ``amplitude``, ``q`` and ``f0_hz``; scalars ``g``, ``g_su_*``,
            ``k``, ``band_low``, ``band_high``, ... (the keys of :meth:`to_dict`). Each with
            ``units`` and ``long_name``; attributes ``gravpy_version``, ``setup`` and
            ``resolution`` (JSON) and ``reference_g``.

        Raises
        ------
        gravpy._optional.MissingDependencyError
            An ImportError with the hint ``pip install xarray`` (``pip install ".[xarray]"`` in a checkout) when xarray is missing.
        """
        from . import labelled

        return labelled.estimate_dataset(self)

    def to_dataframe(self) -> "pandas.DataFrame":
        """The single values as a tidy ``pandas.DataFrame`` (needs the ``pandas`` extra).

        Returns
        -------
        pandas.DataFrame
            One row per measurement, the columns of ``gravpy estimate-g --out FILE.csv``
            (``g`` there is the measurement's own G); ``DataFrame.attrs`` holds the provenance
            and the combined values (``g``, ``g_su``, ``band_low``, ...).

        Raises
        ------
        gravpy._optional.MissingDependencyError
            An ImportError with the hint ``pip install pandas`` (``pip install ".[pandas]"`` in a checkout) when pandas is missing.
        """
        from . import labelled

        return labelled.estimate_dataframe(self)


def _gamma_su_lookup(
    source: Union[float, UncertaintyResult], config: str, harmonic: int, d0: float
) -> float:
    if isinstance(source, UncertaintyResult):
        i, j = source.index(config, harmonic)
        return float(np.interp(d0, source.d0, source.gamma_rel_su[i, j]))
    value = float(source)
    if not (math.isfinite(value) and value >= 0):
        raise OutOfRangeError(f"gamma_rel_su = {source!r} is not allowed: it must be finite and >= 0")
    return value


def default_grid(d0: Sequence[float], interpolation: Interpolation = "local") -> FloatArray:
    """The Gamma grid: 5 mm steps covering the distances (``"global"``: the paper's
    290..600 mm in 10 mm steps, App. B, widened to cover them)."""
    lo, hi = min(d0), max(d0)
    if interpolation == "global":
        lo, hi, step = min(lo, 0.290), max(hi, 0.600), 0.010
    else:
        step = 0.005
    # The 1e-9 keeps round distances (0.290 / 0.010 = 28.999...) on their own grid point.
    start = math.floor(lo / step + 1e-9) * step
    stop = math.ceil(hi / step - 1e-9) * step
    count = max(int(round((stop - start) / step)) + 1, 3)
    if count > MAX_GAMMA_GRID:
        raise TooLargeError(
            f"d0 = {lo:g}..{hi:g} m: the Gamma grid in {1e3 * step:g} mm steps over the measured "
            f"distances would have {count} distances, over the cap of {MAX_GAMMA_GRID}; check "
            "the d0 column (m), pass grid= or use interpolation='exact'"
        )
    # float64 throughout (numpy 2.4's stubs type a Python float times an integer arange as
    # float16).
    steps: FloatArray = np.arange(count, dtype=np.float64)
    grid: FloatArray = np.round(start + step * steps, 12)
    return grid


@checked
def estimate_g(
    measurements: Sequence[Measurement],
    setup: Optional[Setup] = None,
    *,
    interpolation: Interpolation = "local",
    grid: Optional[npt.ArrayLike] = None,
    resolution: Optional[Resolution] = None,
    gamma_rel_su: Union[float, UncertaintyResult] = 0.0014,
    systematics: Systematics = PAPER_SYSTEMATICS,
    k: float = COVERAGE_K,
    threads: Optional[int] = None,
    progress: bool = False,
) -> GEstimate:
    """Estimate G from measurements (Eq. 2 per measurement, inverse-variance weighted mean).

    Parameters
    ----------
    measurements : sequence of Measurement
    setup : Setup, optional
        The setup (default: the paper's).
    interpolation : {"local", "global", "exact"}
        How Gamma reaches each d0 (:class:`GammaModel`).
    grid : array_like, optional
        Model distances, m (default: :func:`default_grid`).
    resolution : Resolution, optional
        Model resolution (default: :meth:`Resolution.default`).
    gamma_rel_su : float or UncertaintyResult
        Relative SU of |Gamma|: a number (the paper's 0.14 %), or a QMC result from
        :func:`gravpy.model_uncertainty`, interpolated per measurement.
    systematics : Systematics
        The measurement chain's systematic uncertainties (Table 1).
    k : float
        Coverage factor of the band (1.96: 95 %).
    """
    if not measurements:
        raise MissingValueError("measurements must not be empty")
    if not (math.isfinite(k) and k > 0):
        raise OutOfRangeError(f"k = {k!r} is not allowed: it must be finite and > 0")
    s = setup if setup is not None else paper_setup()
    allowed = s.configuration_names()
    for i, m in enumerate(measurements):
        if m.config not in allowed:
            raise ConfigurationError(f"measurement {i + 1}: config = {m.config!r} is not allowed: this setup has {allowed}")
        s.check_distance(m.d0)
    configs = sorted({m.config for m in measurements}, key=allowed.index)
    harmonics = sorted({m.harmonic for m in measurements})
    d0s = [m.d0 for m in measurements]
    model = GammaModel.build(
        s, configs=configs, harmonics=harmonics,
        grid=grid if grid is not None else default_grid(d0s, interpolation),
        resolution=resolution, interpolation=interpolation, threads=threads, progress=progress,
    )
    sy = systematics
    values: list[GValue] = []
    for m in measurements:
        gamma, a = model.at(m.config, m.harmonic, m.d0)
        if not (abs(gamma) > 0 and math.isfinite(abs(gamma))):
            raise NumericalError(
                f"measurement {m.config} n = {m.harmonic} at d0 = {m.d0} m: the model's Gamma is "
                f"{abs(gamma)} there (symmetric bars drive even harmonics only), so G cannot be "
                "estimated from it"
            )
        omega0 = 2 * math.pi * m.f0_hz
        # Eq. 2 solved for G; the modulus is the estimate, the argument the phase difference.
        g_c = m.velocity * omega0 / (m.q * gamma)
        ra, rq, rf = m.amplitude_su / m.amplitude, m.q_su / m.q, m.f0_hz_su / m.f0_hz
        ratio_var = ra * ra + rq * rq - 2.0 * m.amplitude_q_corr * ra * rq  # G ~ v / Q
        statistical = math.sqrt(max(ratio_var, 0.0) + rf * rf + (a * m.d0_su / m.d0) ** 2)
        systematic = math.sqrt(
            (sy.vibrometer * sy.vibrometer_factor) ** 2 + sy.laser_misalignment**2
            + (sy.lockin * sy.vibrometer_factor) ** 2 + (a * sy.distance / m.d0) ** 2
            + sy.crosstalk**2 + _gamma_su_lookup(gamma_rel_su, m.config, m.harmonic, m.d0) ** 2
        )
        # Each measurement's numbers stay finite (the field ranges keep them so, but a tiny
        # amplitude or Q can still overflow a ratio): a non-finite one would make the whole
        # campaign's G NaN.
        check_finite(f"measurement {len(values) + 1}{label_of(m)}", {
            "G": abs(g_c), "its relative statistical uncertainty": statistical,
            "its relative systematic uncertainty": systematic,
        }, "check its amplitude, q, f0_hz and their uncertainties")
        values.append(GValue(
            measurement=m, gamma=gamma, exponent=a, g_complex=complex(g_c), g=abs(g_c),
            phase_difference_deg=math.degrees(np.angle(g_c)),
            statistical=statistical, systematic=systematic,
        ))
    g = np.array([v.g for v in values])
    sigma = np.array([v.statistical for v in values]) * g
    if np.any(sigma <= 0):
        raise OutOfRangeError("every measurement needs a statistical uncertainty > 0 (amplitude_su, q_su)")
    w = 1.0 / sigma**2
    mean = float(np.sum(w * g) / np.sum(w))
    stat = float(1.0 / math.sqrt(np.sum(w)))
    # Systematic errors are common to the measurements: fully correlated, so the weighted
    # mean carries the weighted mean of their systematic uncertainties.
    sys_rel = float(np.sum(w * np.array([v.systematic for v in values])) / np.sum(w))
    systematic = sys_rel * mean
    dof = g.size - 1
    chi2 = float(np.sum(w * (g - mean) ** 2)) / dof if dof > 0 else float("nan")
    spread = float(np.std(g, ddof=1) / mean) if g.size > 1 else float("nan")
    # The result itself, whatever the cause: never "G = nan" with success.
    check_finite(f"the estimate from {g.size} measurements", {
        "G": mean, "its statistical uncertainty": stat, "its systematic uncertainty": systematic,
    }, "check the measurements' amplitude, q, f0_hz and their uncertainties")
    return GEstimate(
        g=mean, statistical=stat, systematic=systematic, combined=math.hypot(stat, systematic),
        k=k, chi2_reduced=chi2, relative_spread=spread, values=tuple(values),
        setup=s, resolution=model.resolution,
    )


@dataclass(frozen=True)
class Campaign:
    """A synthetic measurement campaign (:func:`synthetic_campaign`)."""

    gravitational_constant: float
    measurements: tuple[Measurement, ...]
    sweeps: tuple[SweepData, ...]
    fits: tuple[SdofFit, ...]
    true_velocity: tuple[complex, ...] = field(default=())


@checked
def synthetic_campaign(
    n: int = 28,
    *,
    setup: Optional[Setup] = None,
    gravitational_constant: float = 6.67430e-11,
    seed: int = 0,
    configs: Optional[Sequence[str]] = None,
    harmonics: Sequence[int] = (2, 4),
    d0_range: tuple[float, float] = (0.300, 0.420),
    q: float = 44819.0,
    q_spread: float = 535.0,
    f0: Optional[float] = None,
    f0_spread: float = 2e-4,
    noise: float = 0.1e-9,
    offset: float = 0.5e-9,
    points: int = 24,
    resolution: Optional[Resolution] = None,
) -> Campaign:
    """Measurements generated from the model with a known G (Eq. 2), fitted like real data.

    Each measurement draws a configuration and harmonic (cycling through them), a d0
    uniformly in ``d0_range`` (rounded to 0.1 mm), a Q and f0 around the paper's
    (Q = 44819(535), Sec. 3), a random complex offset of size ``offset``; its 24-point sweep
    (:func:`gravpy.synthetic_sweep`, noise ``noise`` m/s per component: an SNR from
    about 40 at 420 mm, n = 4, to 800 at 300 mm, n = 2; the paper reaches 500) is fitted with :func:`gravpy.fit_sdof`. Gamma is computed exactly
    at each d0.
    """
    if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= 100_000:
        raise OutOfRangeError(f"n = {n!r} is not allowed: it must be an integer from 1 to 100000")
    s = setup if setup is not None else paper_setup()
    names = list(configs) if configs is not None else two_bar_configurations(s)
    hs = [int(h) for h in harmonics]
    rng = np.random.default_rng(seed)
    combos = [(c, h) for h in hs for c in names]
    d0 = np.round(rng.uniform(d0_range[0], d0_range[1], n), 4)
    model = sweep(s, np.unique(d0), configs=names, harmonics=hs, resolution=resolution)
    f_nominal = s.angular_frequency / (2 * math.pi) if f0 is None else f0
    out_m, out_s, out_f, out_v = [], [], [], []
    for k in range(n):
        config, h = combos[k % len(combos)]
        i, j = names.index(config), hs.index(h)
        gamma = complex(model.gamma[i, j, int(np.searchsorted(model.d0, d0[k]))])
        qk = float(q + q_spread * rng.standard_normal())
        fk = float(f_nominal + f0_spread * rng.standard_normal())
        v0 = gravitational_constant * qk * gamma / (2 * math.pi * fk)  # Eq. 2
        c = offset * complex(*rng.standard_normal(2)) / math.sqrt(2)
        data = synthetic_sweep(fk, qk, v0, offset=c, points=points, noise=noise,
                               seed=int(rng.integers(2**32)))
        fit = fit_sdof(data)
        out_m.append(Measurement.from_fit(config, h, float(d0[k]), fit, label=f"synthetic-{k + 1:02d}"))
        out_s.append(data)
        out_f.append(fit)
        out_v.append(v0)
    return Campaign(gravitational_constant, tuple(out_m), tuple(out_s), tuple(out_f), tuple(out_v))
