"""Model uncertainty of Gamma by linear propagation (GUM), beside the Sobol QMC.

The same model and inputs as :mod:`gravpy.analysis.uncertainty` (paper Sec. "Measurement
uncertainty"), propagated to first order as the GUM does (JCGM 100:2008, Eq. 10): for each
input x_i with standard uncertainty u_i, the sensitivity coefficient c_i = d|Gamma|/dx_i (and
d arg Gamma/dx_i) by a central difference of the model at x_i +- h u_i, the contribution
|c_i| u_i, and the combined standard uncertainty sqrt(sum_i (c_i u_i)^2) of the uncorrelated
inputs. It costs 2 sweeps per input (45 for the paper's 22 inputs) against the QMC's 2049,
and agrees with it where the response is linear over a few u_i, which is where the
uncertainty is large (``python_tests/test_uncertainty.py`` compares them).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Optional, Sequence, Union

import numpy as np

from .._engine.arrays import ComplexArray, FloatArray, IntArray
from .._engine.resolution import Resolution
from .._engine.setups import Setup
from .._engine.sweep import sweep
from .uncertainty import UncertainInput, checked_request, perturbed_setup
from ..errors import InvalidValueError, OutOfRangeError

if TYPE_CHECKING:
    import pandas
    import xarray

__all__ = ["LinearUncertaintyResult", "linear_uncertainty"]


@dataclass(frozen=True)
class LinearUncertaintyResult:
    """First-order (GUM) uncertainty of Gamma on the grid (configuration, harmonic, distance).

    Attributes
    ----------
    configs, harmonics, d0
        The grid (d0 in m).
    inputs : tuple of UncertainInput
        The inputs, in the order of the first axis of the arrays below.
    step : float
        The central-difference half step, in standard uncertainties of each input.
    resolution : Resolution
        What each model evaluation was computed with.
    nominal : complex ndarray
        Gamma of the unperturbed setup, kg/m^2.
    abs_sensitivity, phase_sensitivity : ndarray (input, config, harmonic, distance)
        d|Gamma|/dx_i (kg/m^2 per unit of x_i) and d arg(Gamma)/dx_i (rad per unit of x_i).
    abs_contribution, phase_contribution : ndarray (input, ...)
        |c_i| u_i: relative to |Gamma| for the amplitude, degrees for the phase.
    gamma_rel_su, phase_su_deg : ndarray
        Combined SU of |Gamma| relative to it, and of the phase in degrees.
    evaluations : int
        Model evaluations (sweeps) used.
    setup : Setup or None
        The nominal setup (``None`` in results built by hand).
    """

    configs: tuple[str, ...]
    harmonics: IntArray
    d0: FloatArray
    inputs: tuple[UncertainInput, ...]
    step: float
    resolution: Resolution
    nominal: ComplexArray
    abs_sensitivity: FloatArray
    phase_sensitivity: FloatArray
    abs_contribution: FloatArray
    phase_contribution: FloatArray
    gamma_rel_su: FloatArray
    phase_su_deg: FloatArray
    evaluations: int
    setup: Optional[Setup] = None

    def group_contributions(self, quantity: str = "abs") -> dict[str, FloatArray]:
        """Contributions combined in quadrature per Table 1 group (``"abs"`` or ``"phase"``)."""
        c = self._contribution(quantity)
        squares: dict[str, FloatArray] = {}
        for k, inp in enumerate(self.inputs):
            key = inp.group or inp.name
            squares[key] = squares.get(key, np.zeros(c.shape[1:])) + c[k] ** 2
        return {k: np.sqrt(v) for k, v in squares.items()}

    def _contribution(self, quantity: str) -> FloatArray:
        if quantity == "abs":
            return self.abs_contribution
        if quantity == "phase":
            return self.phase_contribution
        raise InvalidValueError(f"quantity = {quantity!r} is not allowed: use 'abs' or 'phase'")

    def maximum(self, quantity: str = "abs") -> dict[str, Any]:
        """The largest combined SU over the grid and where it is: keys ``value`` (relative, or
        degrees), ``config``, ``harmonic``, ``d0``, ``dominant`` and ``dominant_share`` (the
        dominant input's share of the variance)."""
        su = self.gamma_rel_su if quantity == "abs" else self.phase_su_deg
        c = self._contribution(quantity)
        i, j, k = np.unravel_index(int(np.argmax(su)), su.shape)
        top = int(np.argmax(c[:, i, j, k]))
        total = float(su[i, j, k])
        return {
            "value": total,
            "config": self.configs[i],
            "harmonic": int(self.harmonics[j]),
            "d0": float(self.d0[k]),
            "dominant": self.inputs[top].name,
            "dominant_share": float(c[top, i, j, k] ** 2 / total**2) if total > 0 else 0.0,
        }

    def contribution_table(self, config: str, harmonic: int, d0: float) -> list[dict[str, Any]]:
        """The per-input budget at one grid point, as Table 1 lists it: for each input its
        name, group, standard uncertainty, both sensitivity coefficients and contributions."""
        i = self.configs.index(config)
        j = int(np.flatnonzero(self.harmonics == harmonic)[0])
        k = int(np.argmin(np.abs(self.d0 - d0)))
        return [
            {
                "input": inp.name,
                "group": inp.group,
                "standard_uncertainty": inp.standard_uncertainty,
                "abs_sensitivity": float(self.abs_sensitivity[n, i, j, k]),
                "phase_sensitivity": float(self.phase_sensitivity[n, i, j, k]),
                "gamma_rel_contribution": float(self.abs_contribution[n, i, j, k]),
                "phase_contribution_deg": float(self.phase_contribution[n, i, j, k]),
            }
            for n, inp in enumerate(self.inputs)
        ]

    def records(self) -> list[dict[str, Any]]:
        """One dict per (configuration, harmonic, distance): ``config``, ``harmonic``,
        ``d0``, ``gamma_abs``, ``gamma_phase_deg``, ``gamma_rel_su``, ``phase_su_deg`` and the
        dominant inputs with their shares of the variance."""
        rows = []
        for i, config in enumerate(self.configs):
            for j, n in enumerate(self.harmonics.tolist()):
                for k, d in enumerate(self.d0.tolist()):
                    a = int(np.argmax(self.abs_contribution[:, i, j, k]))
                    p = int(np.argmax(self.phase_contribution[:, i, j, k]))
                    su_a, su_p = float(self.gamma_rel_su[i, j, k]), float(self.phase_su_deg[i, j, k])
                    rows.append({
                        "config": config,
                        "harmonic": n,
                        "d0": d,
                        "gamma_abs": float(np.abs(self.nominal[i, j, k])),
                        "gamma_phase_deg": float(np.degrees(np.angle(self.nominal[i, j, k]))),
                        "gamma_rel_su": su_a,
                        "phase_su_deg": su_p,
                        "dominant_abs": self.inputs[a].name,
                        "dominant_abs_share": float(self.abs_contribution[a, i, j, k] ** 2 / su_a**2) if su_a > 0 else 0.0,
                        "dominant_phase": self.inputs[p].name,
                        "dominant_phase_share": float(self.phase_contribution[p, i, j, k] ** 2 / su_p**2) if su_p > 0 else 0.0,
                    })
        return rows

    def to_xarray(self, *, split_complex: bool = False) -> "xarray.Dataset":
        """The linear (GUM) result as a labelled ``xarray.Dataset`` (needs the ``xarray``
        extra).

        ``nominal`` Gamma stays complex (kg m-2); sensitivities, contributions and the
        combined uncertainties are real, in amplitude and phase as the paper states them.

        Parameters
        ----------
        split_complex : bool
            Each complex variable ``x`` as float ``x_real`` and ``x_imag`` instead (NetCDF has
            no complex type): ``to_xarray(split_complex=True).to_netcdf(path, engine="scipy")``.

        Returns
        -------
        xarray.Dataset
            Dimensions ``config``, ``harmonic``, ``d0`` (m) and ``input`` (with coordinates
            ``input_group``, ``input_units``, ``input_standard_uncertainty``: in the unit of
            ``input_units``, so without a ``units`` attribute); every field of
            the result, each with ``units`` and ``long_name`` (a sensitivity is per unit of
            its input, ``input_units``); attributes ``gravpy_version``, ``setup`` and
            ``resolution`` (JSON), ``method``, ``step`` and ``evaluations``.

        Raises
        ------
        gravpy._optional.MissingDependencyError
            An ImportError with the hint ``pip install xarray`` (``pip install ".[xarray]"`` in a checkout) when xarray is missing.
        """
        from . import labelled

        ds = labelled.linear_uncertainty_dataset(self)
        return labelled.split_complex(ds) if split_complex else ds

    def to_dataframe(self) -> "pandas.DataFrame":
        """The result as a tidy ``pandas.DataFrame`` (needs the ``pandas`` extra): one row
        per (configuration, harmonic, distance) with the columns of :meth:`records`, the
        provenance in ``DataFrame.attrs``.

        Returns
        -------
        pandas.DataFrame

        Raises
        ------
        gravpy._optional.MissingDependencyError
            An ImportError with the hint ``pip install pandas`` (``pip install ".[pandas]"`` in a checkout) when pandas is missing.
        """
        from . import labelled

        return labelled.dataframe(self.records(), labelled.linear_uncertainty_attrs(self))


def linear_uncertainty(
    setup: Optional[Setup] = None,
    d0: Union[float, Sequence[float], FloatArray, None] = None,
    *,
    configs: Optional[Sequence[str]] = None,
    harmonics: Sequence[int] = (2, 4),
    inputs: Optional[Sequence[UncertainInput]] = None,
    step: float = 1.0,
    resolution: Optional[Resolution] = None,
    threads: Optional[int] = None,
) -> LinearUncertaintyResult:
    """Standard uncertainty of Gamma by first-order propagation (GUM), sensitivity
    coefficients by central differences of the model.

    Parameters
    ----------
    setup, d0, configs, harmonics, inputs, resolution, threads
        As :func:`gravpy.model_uncertainty` (same defaults: the paper's setup, inputs and
        measured distances, the QMC resolution).
    step : float
        Half step of the central differences, in standard uncertainties (default 1): the
        secant over +-1 u_i, which is what the QMC samples most.

    Returns
    -------
    LinearUncertaintyResult
    """
    if not (isinstance(step, (int, float)) and np.isfinite(step) and step > 0):
        raise OutOfRangeError(f"step = {step!r} is not allowed: it must be finite and > 0 (in standard uncertainties)")
    s, r, distances, names, inp = checked_request(setup, d0, configs, inputs, resolution, threads)
    orders = [int(n) for n in harmonics]
    base = s.to_dict()
    field_names = [i.name for i in inp]

    def gamma(deltas: Sequence[float]) -> ComplexArray:
        perturbed = Setup.from_dict(perturbed_setup(base, field_names, deltas))
        # Sensitivities of the model, not its numerics: no error bar per perturbed run.
        return sweep(perturbed, distances, configs=names, harmonics=orders,
                     resolution=r, threads=threads, error_bar=False).gamma

    nominal = gamma([0.0] * len(inp))
    shape = (len(inp),) + nominal.shape
    abs_c, phase_c = np.zeros(shape), np.zeros(shape)
    evaluations = 1
    for n, item in enumerate(inp):
        h = step * item.standard_uncertainty
        if h == 0:
            continue  # no uncertainty, no contribution
        plus, minus = (gamma([sign * h if m == n else 0.0 for m in range(len(inp))]) for sign in (1.0, -1.0))
        evaluations += 2
        abs_c[n] = (np.abs(plus) - np.abs(minus)) / (2 * h)
        # The phase difference of the two, which never wraps for a small step.
        phase_c[n] = np.angle(plus / minus) / (2 * h)
    su = np.array([i.standard_uncertainty for i in inp])[:, None, None, None]
    abs_contribution = np.abs(abs_c) * su / np.abs(nominal)
    phase_contribution = np.degrees(np.abs(phase_c) * su)
    return LinearUncertaintyResult(
        configs=tuple(names),
        harmonics=np.asarray(orders, dtype=np.int64),
        d0=np.asarray(distances, dtype=np.float64),
        inputs=inp,
        step=float(step),
        resolution=r,
        nominal=nominal,
        abs_sensitivity=abs_c,
        phase_sensitivity=phase_c,
        abs_contribution=abs_contribution,
        phase_contribution=phase_contribution,
        gamma_rel_su=np.sqrt(np.sum(abs_contribution**2, axis=0)),
        phase_su_deg=np.sqrt(np.sum(phase_contribution**2, axis=0)),
        evaluations=evaluations,
        setup=s,
    )
