"""Rigid test masses: a calibrator's suspended mirror and the rotors beside it.

The physics is gravkernel's (``TestMassEngine``, docs/design.md#rigid-test-masses): this module
holds the setup dataclasses, which mirror the setup file's tables (``[detector] kind =
"test-mass"``), the sweep of force and torque with their error bars, and the response of the
suspended test mass.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, Optional, Sequence, Union

import numpy as np

from .. import _gravpy
from ..errors import ArgumentTypeError, OutOfRangeError
from .arguments import check_fields, checked
from .arrays import ComplexArray, FloatArray
from .resolution import Resolution
from .setups import Body, Cylinder, PointBody, Rotor, Sector, Yukawa, _body_from_dict, _check_body, _check_numbers

__all__ = ["TestMass", "TestMassSetup", "TestMassResult", "TestMassResponse", "test_mass_sweep"]

_SHAPES = ("cylinder", "cuboid", "sphere")


@dataclass(frozen=True)
class TestMass:
    """A homogeneous rigid test mass centred at the origin with its axis along x, the sensing axis.

    Parameters
    ----------
    shape : {"cylinder", "cuboid", "sphere"}
        The shape.
    mass : float
        Total mass, kg (kept when flats are cut).
    radius : float, optional
        Radius of a cylinder or sphere, m.
    length : float, optional
        Size along x of a cylinder or cuboid, m.
    width, height : float, optional
        Size along y and z of a cuboid, m.
    flat_width : float, optional
        Chord width of each of a cylinder's two flats, vertical planes parallel to its axis at
        y = +-sqrt(radius^2 - (flat_width/2)^2), m.
    """

    __test__ = False  # not a pytest class, whatever its name

    shape: str
    mass: float
    radius: Optional[float] = None
    length: Optional[float] = None
    width: Optional[float] = None
    height: Optional[float] = None
    flat_width: Optional[float] = None

    def __post_init__(self) -> None:
        check_fields(self)
        if self.shape not in _SHAPES:
            raise ArgumentTypeError(f"shape = {self.shape!r} is not allowed: use one of {', '.join(_SHAPES)}")
        _check_numbers("detector", self, skip=("shape",))

    def to_dict(self) -> dict[str, Any]:
        """The ``[detector]`` table of this test mass (``None`` fields left out)."""
        d: dict[str, Any] = {"kind": "test-mass"}
        d.update({k: v for k, v in dataclasses.asdict(self).items() if v is not None})
        return d


@dataclass(frozen=True)
class TestMassSetup:
    """A rigid test mass, its rotors (rotor k's axis at (x, d0 + y, z)) and G.

    Construction validates every field (``ValueError`` names it). ``yukawa`` adds a
    :class:`~gravpy.Yukawa` term to Newton's law.
    """

    __test__ = False

    test_mass: TestMass
    bodies: tuple[Body, ...]
    gravitational_constant: float = _gravpy.G_CODATA_2018
    yukawa: Optional[Yukawa] = None

    def __post_init__(self) -> None:
        check_fields(self)
        if not isinstance(self.test_mass, TestMass):
            raise ArgumentTypeError(f"test_mass must be a gravpy.TestMass, got {type(self.test_mass).__name__}")
        if not isinstance(self.bodies, (tuple, list)):
            raise ArgumentTypeError(f"bodies must be a tuple of bodies, got {type(self.bodies).__name__}")
        object.__setattr__(self, "bodies", tuple(self.bodies))
        for i, body in enumerate(self.bodies):
            if not isinstance(body, (Cylinder, PointBody, Sector, Rotor)):
                raise ArgumentTypeError(
                    f"bodies[{i}] must be a gravpy.Cylinder, Sector, PointBody or Rotor, got {type(body).__name__}"
                )
            _check_body(f"bodies[{i}]", body)
        if self.yukawa is not None and not isinstance(self.yukawa, Yukawa):
            raise ArgumentTypeError(f"yukawa must be a gravpy.Yukawa or None, got {type(self.yukawa).__name__}")
        g = self.gravitational_constant
        if isinstance(g, bool) or not isinstance(g, (int, float)):
            raise ArgumentTypeError(f"gravitational_constant = {g!r} is not allowed: it must be a real number")
        _gravpy.validate_setup(self.to_dict())

    def to_dict(self) -> dict[str, Any]:
        """The setup in the setup-file schema."""
        out: dict[str, Any] = {
            "gravitational_constant": self.gravitational_constant,
            "detector": self.test_mass.to_dict(),
            "bodies": [b.to_dict() for b in self.bodies],
        }
        if self.yukawa is not None:
            out["yukawa"] = self.yukawa.to_dict()
        return out

    @classmethod
    @checked
    def from_dict(cls, data: dict[str, Any]) -> "TestMassSetup":
        """A test-mass setup from its dict form; unknown keys raise ``ValueError``."""
        _gravpy.validate_setup(data)
        detector = {k: v for k, v in data["detector"].items() if k != "kind"}
        return cls(
            test_mass=TestMass(**detector),
            bodies=tuple(_body_from_dict(b) for b in data.get("bodies", [])),
            gravitational_constant=data.get("gravitational_constant", _gravpy.G_CODATA_2018),
            yukawa=Yukawa(**data["yukawa"]) if data.get("yukawa") is not None else None,
        )

    @classmethod
    @checked
    def from_toml(cls, text: str) -> "TestMassSetup":
        """A test-mass setup from the text of a TOML setup file."""
        return cls.from_dict(_gravpy.parse_setup(text))

    def to_toml(self) -> str:
        """The setup as a TOML setup file."""
        return _gravpy.setup_to_toml(self.to_dict())

    @property
    def rotor_count(self) -> int:
        """Number of rotors."""
        return len(self.bodies)

    def configuration_names(self) -> list[str]:
        """Every rotation configuration of this setup."""
        return _gravpy.configuration_names(self.rotor_count)

    def min_distances(self) -> list[float]:
        """Smallest d0 (m) at which each rotor clears the test mass over a full turn (0: any)."""
        return list(_gravpy.test_mass_properties(self.to_dict())["min_distances"])

    def check_distance(self, d0: float) -> None:
        """Raise ``ValueError`` if a rotor would touch the test mass at ``d0`` (m)."""
        _gravpy.test_mass_check_distance(self.to_dict(), float(d0))

    @property
    def moments_of_inertia(self) -> tuple[float, float, float]:
        """Principal moments of inertia (I_xx, I_yy, I_zz) about the centre of mass, kg m^2."""
        i = _gravpy.test_mass_properties(self.to_dict())["moments_of_inertia"]
        return (float(i[0]), float(i[1]), float(i[2]))


@dataclass(frozen=True)
class TestMassResponse:
    """The motion of the test mass: complex coefficients of shape (config, harmonic, distance, 3).

    Amplitudes are twice the moduli, as for the force (|x_n| = 2 |c_n|).
    """

    __test__ = False

    displacement: ComplexArray
    angle: ComplexArray
    strain: Optional[ComplexArray]


@dataclass(frozen=True)
class TestMassResult:
    """Force and torque on a test mass for every configuration, harmonic and distance.

    ``force`` and ``torque`` are complex coefficients c_n of shape (config, harmonic, distance,
    3), in N and N m (torque about the centre of mass), on the convention |F_n| = 2 |c_n|;
    ``force_error`` and ``torque_error`` bound their numerical error (``None`` with
    ``error_bar=False``); where one exceeds 1e-3 of its vector's size, the sweep warns
    (``NumericalAccuracyWarning``).
    """

    __test__ = False

    setup: TestMassSetup
    d0: FloatArray
    configs: tuple[str, ...]
    harmonics: tuple[int, ...]
    force: ComplexArray
    torque: ComplexArray
    force_error: Optional[FloatArray]
    torque_error: Optional[FloatArray]

    def index(self, config: str, harmonic: int) -> tuple[int, int]:
        """Positions of ``config`` and ``harmonic`` along the first two axes."""
        try:
            return self.configs.index(config), self.harmonics.index(harmonic)
        except ValueError:
            raise ArgumentTypeError(
                f"config {config!r} or harmonic {harmonic!r} is not in this result "
                f"(configs {list(self.configs)}, harmonics {list(self.harmonics)})"
            ) from None

    @checked
    def response(
        self,
        rotor_frequency: float,
        *,
        pendulum_frequency: float = 0.0,
        quality_factor: float = math.inf,
        arm_length: Optional[float] = None,
    ) -> TestMassResponse:
        """The suspended test mass's motion at each harmonic n of ``rotor_frequency`` (Hz).

        Along each axis x_n = F_n / (M (w0^2 - w^2 + i w w0 / Q)) at w = 2 pi n f_rot
        (``pendulum_frequency`` f0 = w0 / 2 pi, 0: a free mass); the angles are those of the
        free body, -tau_n / (I w^2); with ``arm_length`` L, the strain h = x / L along x.
        """
        c, h, d, _ = self.force.shape
        six = np.concatenate([self.force, self.torque], axis=-1).reshape(-1, 6)
        harmonics = [n for n in self.harmonics for _ in range(d)] * c
        out = _gravpy.test_mass_response(
            self.setup.to_dict(), np.ascontiguousarray(six), harmonics, float(rotor_frequency),
            float(pendulum_frequency), float(quality_factor),
        )
        displacement = np.asarray(out["displacement"]).reshape(c, h, d, 3)
        strain = None
        if arm_length is not None:
            if not (isinstance(arm_length, (int, float)) and math.isfinite(arm_length) and arm_length > 0):
                raise OutOfRangeError(f"arm_length = {arm_length!r} is not allowed: it must be finite and > 0 m")
            strain = displacement[..., 0] / float(arm_length)
            if not np.all(np.isfinite(strain)):
                raise OutOfRangeError(f"arm_length = {arm_length!r} is not allowed: it must be such that the strain x / L is finite")
        return TestMassResponse(displacement, np.asarray(out["angle"]).reshape(c, h, d, 3), strain)

    def records(self) -> list[dict[str, Any]]:
        """One dict per (config, harmonic, distance): amplitudes (2 |c_n|) and phases (deg)."""
        rows: list[dict[str, Any]] = []
        for ci, config in enumerate(self.configs):
            for hi, n in enumerate(self.harmonics):
                for di, d0 in enumerate(self.d0):
                    row: dict[str, Any] = {"config": config, "harmonic": n, "d0": float(d0)}
                    for name, values, errors in (
                        ("force", self.force, self.force_error),
                        ("torque", self.torque, self.torque_error),
                    ):
                        v = values[ci, hi, di]
                        row[name] = {
                            "amplitude": [float(2 * abs(x)) for x in v],
                            "phase_deg": [float(np.degrees(np.angle(x))) for x in v],
                        }
                        if errors is not None:
                            row[name]["amplitude_error"] = [float(2 * e) for e in errors[ci, hi, di]]
                    rows.append(row)
        return rows


@checked
def test_mass_sweep(
    setup: TestMassSetup,
    d0: Union[float, Sequence[float]],
    configs: Union[str, Sequence[str], None] = None,
    harmonics: Union[int, Sequence[int]] = (2, 3),
    resolution: Optional[Resolution] = None,
    threads: Optional[int] = None,
    progress: bool = False,
    force: bool = False,
    error_estimate: bool = True,
) -> TestMassResult:
    """Force and torque on the test mass of ``setup`` (see :func:`gravpy.sweep`)."""
    distances = [float(d0)] if isinstance(d0, (int, float)) else [float(d) for d in d0]
    if isinstance(configs, str):
        configs = [configs]
    names = list(configs) if configs is not None else setup.configuration_names()
    ns = [int(harmonics)] if isinstance(harmonics, int) else [int(n) for n in harmonics]
    for n in ns:
        if n < 0:
            raise OutOfRangeError(f"harmonic = {n} is not allowed: it must be an integer >= 1")
    res = resolution.to_dict() if resolution is not None else _gravpy.test_mass_resolution()
    from .progress_bar import distance_progress

    with distance_progress(progress, len(distances)) as callback:
        out = _gravpy.test_mass_sweep(
            setup.to_dict(), distances, res, names, ns, threads=threads, progress=callback,
            force=force, error_estimate=error_estimate,
        )
    result = TestMassResult(
        setup=setup,
        d0=np.asarray(distances),
        configs=tuple(names),
        harmonics=tuple(ns),
        force=np.asarray(out["force"]),
        torque=np.asarray(out["torque"]),
        force_error=np.asarray(out["force_error"]) if "force_error" in out else None,
        torque_error=np.asarray(out["torque_error"]) if "torque_error" in out else None,
    )
    _warn_where_inaccurate(result)
    return result


def _warn_where_inaccurate(result: TestMassResult) -> None:
    """A NumericalAccuracyWarning, as for a beam's Gamma, where an error bar exceeds
    RELATIVE_WARNING of the size of its vector (the force's or the torque's three
    components): the first such entry, and how many there are."""
    from .accuracy import RELATIVE_WARNING
    from .caller_warnings import NumericalAccuracyWarning, warn_at_caller

    for name, values, errors in (("force", result.force, result.force_error),
                                 ("torque", result.torque, result.torque_error)):
        if errors is None:
            continue
        size = np.linalg.norm(np.abs(values), axis=-1, keepdims=True)
        with np.errstate(divide="ignore", invalid="ignore"):
            relative = np.where(errors > 0, errors / size, 0.0)
        bad = np.argwhere(relative > RELATIVE_WARNING)
        if bad.size:
            c, h, d, a = (int(i) for i in bad[0])
            warn_at_caller(
                f"the numerical error bar of the {name} reaches {relative[c, h, d, a]:.1e} of its size at "
                f"{result.configs[c]}, n = {result.harmonics[h]}, d0 = {result.d0[d]:g} m, along "
                f"{'xyz'[a]} (and {len(bad) - 1} more), above the accuracy threshold {RELATIVE_WARNING:.0e}: "
                "the line is too small for the resolution (or zero), or it needs more angles or points",
                NumericalAccuracyWarning)
