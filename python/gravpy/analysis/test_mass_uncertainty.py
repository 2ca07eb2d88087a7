"""Model uncertainty of the force and torque on a rigid test mass from its geometry inputs
(a Newtonian calibrator's error budget): Sobol quasi-Monte Carlo or first-order propagation.

The inputs name the setup's geometry (docs/design.md#rigid-test-masses, "uncertainty"):

- ``d0``, the distance that sweeps vary;
- per rotor ``bodies[k]``: ``distance`` (of its axis from the test mass's centre, moving it
  radially in the horizontal plane), ``azimuth_deg`` (turning its axis about the vertical
  through the test mass's centre), ``x``, ``y``, ``z`` and ``phase_offset_deg``;
- per part ``bodies[k].parts[j]``: ``mass`` (its density or point masses scaled), ``distance``
  (of its axis from the rotor's, the radius it sits at), ``x``, ``y``, ``z``, ``radius``,
  ``height``, ``density``;
- the test mass: ``detector.mass``, ``detector.radius``, ``detector.length``,
  ``detector.width``, ``detector.height``, ``detector.flat_width``.

Every sample is a sweep of the perturbed setup without its error bar (the numerical error is
orders of magnitude below the inputs' effect; the nominal sweep's bar is reported). The
statistics follow :mod:`gravpy.analysis.uncertainty`: the relative SU of each amplitude, the
SU of each phase about the nominal, and first-order shares by linear regression on the
deviates (QMC) or by the squared sensitivity contributions (linear).
"""

from __future__ import annotations

import copy
import math
import re
from dataclasses import dataclass
from typing import Any, Optional, Sequence, Union

import numpy as np

from .._engine.arguments import checked
from .._engine.arrays import ComplexArray, FloatArray
from .._engine.resolution import AxisRule, Resolution
from .._engine.test_masses import TestMassResult, TestMassSetup, test_mass_sweep
from ..errors import InvalidValueError, MissingValueError, OutOfRangeError
from .sobol import linear_shares, sobol_deviates
from .uncertainty import UncertainInput

__all__ = ["TestMassUncertaintyResult", "test_mass_inputs", "test_mass_uncertainty", "test_mass_qmc_resolution"]

_ROTOR_FIELDS = ("distance", "azimuth_deg", "x", "y", "z", "phase_offset_deg")
_PART_FIELDS = ("mass", "distance", "x", "y", "z", "radius", "height", "density")
_DETECTOR_FIELDS = ("mass", "radius", "length", "width", "height", "flat_width")
_NAME = re.compile(r"^(?:d0|detector\.(\w+)|bodies\[(\d+)\]\.(?:parts\[(\d+)\]\.)?(\w+))$")


def test_mass_qmc_resolution() -> Resolution:
    """The resolution of every QMC sample: the test mass's default with 8 points per axis,
    converged to about 1e-8 on the calibrators' setups, far below any input's effect."""
    return Resolution.test_mass().replace(detector_length=AxisRule(1, 8), detector_width=AxisRule(1, 8),
                                          detector_height=AxisRule(1, 8))


@checked
def test_mass_inputs(setup: TestMassSetup) -> tuple[UncertainInput, ...]:
    """Illustrative geometry inputs of a calibrator, to adapt to your survey: each rotor's
    distance (1 mm), azimuth (0.1 deg) and height (1 mm); each part's mass (0.1 g) and the
    radius it sits at (0.01 mm); the test mass's mass (1 g)."""
    out: list[UncertainInput] = []
    for k, body in enumerate(setup.bodies):
        b = f"bodies[{k}]"
        out += [UncertainInput(f"{b}.distance", 1e-3, "rotor distance"),
                UncertainInput(f"{b}.azimuth_deg", 0.1, "rotor azimuth"),
                UncertainInput(f"{b}.z", 1e-3, "rotor height")]
        for j, part in enumerate(getattr(body, "parts", ())):
            out.append(UncertainInput(f"{b}.parts[{j}].mass", 1e-4, "part masses"))
            if math.hypot(part.x, part.y) > 0:  # a part on the rotor's axis has no radius to vary
                out.append(UncertainInput(f"{b}.parts[{j}].distance", 1e-5, "part radii"))
    out.append(UncertainInput("detector.mass", 1e-3, "test mass"))
    return tuple(out)


def _locate(name: str, setup: TestMassSetup) -> None:
    m = _NAME.match(name)
    if m is None:
        raise InvalidValueError(
            f"input name {name!r} is not allowed: use 'd0', 'detector.<field>', 'bodies[<k>].<field>' "
            "or 'bodies[<k>].parts[<j>].<field>'")
    det, k, j, field = m.groups()
    if name == "d0":
        return
    if det is not None:
        if det not in _DETECTOR_FIELDS or getattr(setup.test_mass, det) is None:
            raise InvalidValueError(f"input {name!r}: the test mass has no such field (it is a {setup.test_mass.shape})")
        return
    if int(k) >= len(setup.bodies):
        raise OutOfRangeError(f"input {name!r}: the rotor index must be from 0 to {len(setup.bodies) - 1}")
    body = setup.bodies[int(k)]
    if j is None:
        if field not in _ROTOR_FIELDS:
            raise InvalidValueError(f"input {name!r}: a rotor's field must be one of {list(_ROTOR_FIELDS)}")
        return
    parts = getattr(body, "parts", None)
    if parts is None or int(j) >= len(parts):
        raise OutOfRangeError(f"input {name!r}: bodies[{k}] has no part {j}")
    if field not in _PART_FIELDS or (field not in ("mass", "distance", "x", "y", "z")
                                     and not hasattr(parts[int(j)], field)):
        raise InvalidValueError(f"input {name!r}: a part's field must be one of {list(_PART_FIELDS)} (that it has)")
    if field == "distance" and math.hypot(parts[int(j)].x, parts[int(j)].y) == 0:
        raise InvalidValueError(f"input {name!r}: the part sits on the rotor's axis (x = y = 0), so it has no "
                                "distance to vary; use its x or y")


def _part_mass_scale(part: dict[str, Any], delta: float) -> None:
    """Scale a part's mass by (m + delta) / m: its density, or its point masses."""
    if part["kind"] == "points":
        total = sum(part["masses"])
        part["masses"] = [m * (total + delta) / total for m in part["masses"]]
        return
    if part["kind"] == "cylinder":
        volume = math.pi * (part["radius"] ** 2 - part.get("inner_radius", 0.0) ** 2) * part["height"]
    else:  # sector
        opening = math.radians(part["opening_angle_deg"])
        volume = 0.5 * opening * (part["radius"] ** 2 - part.get("inner_radius", 0.0) ** 2) * part["height"]
    mass = part["density"] * volume
    part["density"] *= (mass + delta) / mass


def _perturbed(setup: dict[str, Any], d0: float, names: Sequence[str],
               deltas: Union[Sequence[float], FloatArray]) -> tuple[dict[str, Any], float]:
    s = copy.deepcopy(setup)
    for name, delta in zip(names, deltas):
        if delta == 0.0:
            continue
        m = _NAME.match(name)
        assert m is not None
        det, k, j, field = m.groups()
        if name == "d0":
            d0 += delta
        elif det is not None:
            s["detector"][det] += delta
        elif j is None:
            body = s["bodies"][int(k)]
            if field in ("distance", "azimuth_deg"):
                x, y_abs = body["x"], d0 + body["y"]
                rho, phi = math.hypot(x, y_abs), math.atan2(y_abs, x)
                if field == "distance":
                    rho += delta
                else:
                    phi += math.radians(delta)
                body["x"], body["y"] = rho * math.cos(phi), rho * math.sin(phi) - d0
            else:
                body[field] += delta
        else:
            part = s["bodies"][int(k)]["parts"][int(j)]
            if field == "mass":
                _part_mass_scale(part, delta)
            elif field == "distance":
                r = math.hypot(part["x"], part["y"])
                part["x"], part["y"] = part["x"] * (r + delta) / r, part["y"] * (r + delta) / r
            else:
                part[field] += delta
    return s, d0


@dataclass(frozen=True)
class TestMassUncertaintyResult:
    """Standard uncertainties of the force and torque on a test mass.

    Arrays have shape (config, harmonic, distance, 3) (x, y, z), shares (input, ...) as well.
    """

    __test__ = False

    method: str
    inputs: tuple[UncertainInput, ...]
    samples: int
    nominal: TestMassResult
    force_rel_su: FloatArray
    force_phase_su_deg: FloatArray
    torque_rel_su: FloatArray
    force_shares: FloatArray
    force_linear_r2: FloatArray

    def records(self) -> list[dict[str, Any]]:
        """One row per (config, harmonic, distance): nominal amplitudes with their error bars,
        relative SUs of each force and torque amplitude, phase SUs, and the dominant input of
        |F_x|."""
        rows: list[dict[str, Any]] = []
        n = self.nominal
        for ci, config in enumerate(n.configs):
            for hi, h in enumerate(n.harmonics):
                for di, d0 in enumerate(n.d0):
                    top = int(np.argmax(self.force_shares[:, ci, hi, di, 0]))
                    rows.append({
                        "config": config, "harmonic": int(h), "d0": float(d0),
                        "force_amplitude": [float(2 * abs(v)) for v in n.force[ci, hi, di]],
                        "force_rel_su": [float(v) for v in self.force_rel_su[ci, hi, di]],
                        "force_phase_su_deg": [float(v) for v in self.force_phase_su_deg[ci, hi, di]],
                        "torque_rel_su": [float(v) for v in self.torque_rel_su[ci, hi, di]],
                        "dominant_x": self.inputs[top].name,
                        "dominant_x_share": float(self.force_shares[top, ci, hi, di, 0]),
                    })
        return rows


@checked
def test_mass_uncertainty(
    setup: TestMassSetup,
    d0: Union[float, Sequence[float]],
    *,
    configs: Optional[Sequence[str]] = None,
    harmonics: Sequence[int] = (2, 3),
    inputs: Optional[Sequence[UncertainInput]] = None,
    method: str = "qmc",
    samples: int = 1024,
    seed: int = 0,
    resolution: Optional[Resolution] = None,
    threads: Optional[int] = None,
) -> TestMassUncertaintyResult:
    """Standard uncertainty of the force and torque on a test mass from its geometry.

    Parameters
    ----------
    setup : TestMassSetup
    d0 : float or sequence of float
        Distances, m.
    configs : sequence of str, optional
        Default: every configuration of the setup.
    harmonics : sequence of int
        Default 2 and 3 (a calibrator's lines).
    inputs : sequence of UncertainInput, optional
        Default: :func:`test_mass_inputs`.
    method : {"qmc", "linear"}
        Sobol quasi-Monte Carlo over normal deviates, or first-order propagation with
        central differences (2 sweeps per input).
    samples : int
        Sobol points for ``"qmc"``, a power of two.
    seed : int
        Scrambling seed.
    resolution : Resolution, optional
        Default: :func:`test_mass_qmc_resolution`.
    threads : int, optional

    Returns
    -------
    TestMassUncertaintyResult
    """
    if method not in ("qmc", "linear"):
        raise InvalidValueError(f"method = {method!r} is not allowed: use 'qmc' or 'linear'")
    if method == "qmc" and (isinstance(samples, bool) or not isinstance(samples, (int, np.integer))
                            or not 2 <= samples <= 2**16 or int(samples) & (int(samples) - 1)):
        raise OutOfRangeError(f"samples = {samples!r} is not allowed: it must be a power of two from 2 to 65536")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise OutOfRangeError(f"seed = {seed!r} is not allowed: it must be an integer >= 0")
    inp = tuple(inputs) if inputs is not None else test_mass_inputs(setup)
    if not inp:
        raise MissingValueError("inputs must not be empty")
    for i in inp:
        _locate(i.name, setup)
        if not (math.isfinite(i.standard_uncertainty) and i.standard_uncertainty >= 0):
            raise OutOfRangeError(f"input {i.name!r}: standard_uncertainty = {i.standard_uncertainty!r} "
                                  "is not allowed: it must be finite and >= 0")
    if len({i.name for i in inp}) != len(inp):
        raise InvalidValueError("inputs must not name a field twice")
    distances = [float(d0)] if isinstance(d0, (int, float)) else [float(d) for d in d0]
    names = list(configs) if configs is not None else setup.configuration_names()
    res = resolution if resolution is not None else test_mass_qmc_resolution()
    nominal = test_mass_sweep(setup, distances, names, list(harmonics), res, threads)
    for what, values in (("force", nominal.force), ("torque", nominal.torque)):
        zero = np.argwhere(values == 0)
        if len(zero):
            ci, hi, di, _ = zero[0]
            n = nominal.harmonics[hi]
            raise OutOfRangeError(
                f"harmonics: the nominal {what} of {names[ci]} at harmonic {n}, d0 = {distances[di]:g} m is an "
                f"exact zero (a symmetry of the setup), so its relative SU is undefined; leave harmonic {n} out")
    base = setup.to_dict()
    su = np.array([i.standard_uncertainty for i in inp])
    labels = [i.name for i in inp]

    def run(deltas: Union[Sequence[float], FloatArray]) -> tuple[ComplexArray, ComplexArray]:
        forces, torques = [], []
        for d in distances:
            spec, moved = _perturbed(base, d, labels, deltas)
            try:
                r = test_mass_sweep(TestMassSetup.from_dict(spec), [moved], names, list(harmonics), res, threads,
                                    error_estimate=False)
            except ValueError as e:
                moves = ", ".join(f"{n} by {v:+.6g}" for n, v in zip(labels, deltas) if v != 0)
                raise OutOfRangeError(f"a perturbed sample ({moves}) is not a valid setup: {e}; "
                                      "the inputs' standard uncertainties are too large for this geometry") from None
            forces.append(r.force[:, :, 0])
            torques.append(r.torque[:, :, 0])
        return np.stack(forces, axis=2), np.stack(torques, axis=2)

    f0, t0 = nominal.force, nominal.torque
    if method == "linear":
        df = np.zeros((len(inp),) + f0.shape)
        dt = np.zeros_like(df)
        dphase = np.zeros_like(df)
        for k, size in enumerate(su):
            if size == 0:
                continue
            step = np.zeros(len(inp))
            step[k] = size
            fp, tp = run(step)
            fm, tm = run(-step)
            df[k] = (np.abs(fp) - np.abs(fm)) / 2
            dt[k] = (np.abs(tp) - np.abs(tm)) / 2
            dphase[k] = np.degrees(np.angle(fp / fm)) / 2
        var = (df**2).sum(axis=0)
        shares = np.where(var > 0, df**2 / np.where(var > 0, var, 1.0), 0.0)
        return TestMassUncertaintyResult(
            "linear", inp, 2 * int(np.count_nonzero(su)), nominal, np.sqrt(var) / np.abs(f0),
            np.sqrt((dphase**2).sum(axis=0)), np.sqrt((dt**2).sum(axis=0)) / np.abs(t0), shares,
            np.ones(f0.shape))
    z = sobol_deviates(len(inp), int(samples), int(seed))
    fs, ts = [], []
    for row in z * su:
        f, t = run(row)
        fs.append(f)
        ts.append(t)
    force, torque = np.array(fs), np.array(ts)
    amplitude = np.abs(force)
    active = su > 0
    shares = np.zeros((len(inp), amplitude[0].size))
    r2 = np.ones(amplitude[0].size)
    if np.any(active):
        shares[active], r2 = linear_shares(z[:, active], amplitude.reshape(len(z), -1))
    with np.errstate(invalid="ignore", divide="ignore"):
        return TestMassUncertaintyResult(
            "qmc", inp, int(samples), nominal,
            amplitude.std(axis=0, ddof=1) / amplitude.mean(axis=0),
            np.degrees(np.angle(force / f0).std(axis=0, ddof=1)),
            np.abs(torque).std(axis=0, ddof=1) / np.abs(torque).mean(axis=0),
            shares.reshape((len(inp),) + f0.shape), r2.reshape(f0.shape))
