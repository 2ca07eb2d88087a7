"""Setups: the detector beam, the transmitter bars and G, in SI units.

The setup file schema (TOML) is defined and validated in gravkernel (``spec.rs``); these
dataclasses mirror it one to one, and every construction is validated there, so a bad value
raises ``ValueError`` naming the field (e.g. ``bars[0].mass``).
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from dataclasses import dataclass
from typing import Any, Optional, Union

from .. import _gravpy
from .arguments import check_fields, checked
from ..errors import ArgumentTypeError, InvalidValueError, OutOfRangeError

__all__ = ["Detector", "Bar", "Hole", "Cylinder", "PointBody", "Sector", "Rotor", "Yukawa", "Setup", "paper_setup"]


@dataclass(frozen=True)
class Detector:
    """A free-free beam along x, bending along y (docs/design.md#conventions, #detector-and-modes).

    Parameters
    ----------
    length, width, height : float
        Size along x, y (the bending direction) and z, m.
    mass : float
        Mass, kg.
    quality_factor : float
        Q of the first bending mode.
    bending_stiffness : float, optional
        E I_z, Pa m^4. Give this or ``youngs_modulus``.
    youngs_modulus : float, optional
        Young's modulus, Pa.
    resonance_frequency : float, optional
        Measured first bending resonance, Hz; when absent it follows from the stiffness.
    """

    length: float
    width: float
    height: float
    mass: float
    quality_factor: float
    bending_stiffness: Optional[float] = None
    youngs_modulus: Optional[float] = None
    resonance_frequency: Optional[float] = None

    def __post_init__(self) -> None:
        check_fields(self)


@dataclass(frozen=True)
class Bar:
    """A homogeneous cuboid bar turning about the vertical axis through its centre.

    Parameters
    ----------
    length, width, height : float
        Size, m (length along the bar's own axis, height along z).
    mass : float
        Mass, kg.
    x : float
        Rotation centre along the detector axis (the detector spans 0..length), m.
    z : float
        Height offset of the rotation centre, m.
    phase_offset_deg : float
        Offset added to the bar's angle, degrees (the paper's "bar angle difference").
    eccentricity_x, eccentricity_y : float
        Offset of the centre of mass from the rotation axis in the bar's own frame (along
        its length, across it), m. Non-zero values break the half-turn symmetry.
    """

    length: float
    width: float
    height: float
    mass: float
    x: float
    z: float = 0.0
    phase_offset_deg: float = 0.0
    eccentricity_x: float = 0.0
    eccentricity_y: float = 0.0

    def __post_init__(self) -> None:
        check_fields(self)


@dataclass(frozen=True)
class Hole:
    """A hole through a :class:`Cylinder`, parallel to its axis.

    Parameters
    ----------
    radius : float
        Hole radius, m.
    distance : float
        Distance of the hole's axis from the disc's axis, m.
    angle_deg : float
        Angle of the hole in the disc's frame, counter-clockwise from its x axis, degrees.
    fill_density : float
        Density of what fills it, kg/m^3 (0: empty).
    """

    radius: float
    distance: float
    angle_deg: float = 0.0
    fill_density: float = 0.0

    def __post_init__(self) -> None:
        check_fields(self)


@dataclass(frozen=True)
class Cylinder:
    """A homogeneous disc or annulus turning about its own (vertical) axis, with holes: the
    rotor of a Newtonian calibrator.

    Parameters
    ----------
    radius, height : float
        Outer radius and height, m.
    density : float
        Density of the disc, kg/m^3.
    x : float
        Rotation axis along the detector axis, m.
    y : float
        Offset of the rotation axis from d0 along y, m.
    z : float
        Height of the disc's middle, m.
    phase_offset_deg : float
        Offset added to its angle, degrees.
    inner_radius : float
        Inner radius of an annulus, m.
    holes : tuple of Hole
        Holes through the disc.
    """

    radius: float
    height: float
    density: float
    x: float
    y: float = 0.0
    z: float = 0.0
    phase_offset_deg: float = 0.0
    inner_radius: float = 0.0
    holes: tuple[Hole, ...] = ()

    def __post_init__(self) -> None:
        check_fields(self)
        object.__setattr__(self, "holes", tuple(self.holes))

    def to_dict(self) -> dict[str, Any]:
        """The ``[[bodies]]`` table of this body."""
        d = dataclasses.asdict(self)
        d["kind"] = "cylinder"
        d["holes"] = [dataclasses.asdict(h) for h in self.holes]
        return d


@dataclass(frozen=True)
class PointBody:
    """Arbitrary point masses turning rigidly about a vertical axis.

    Parameters
    ----------
    x_points, y_points, z_points : sequence of float
        Positions in the body's own frame, origin on its rotation axis, m.
    masses : sequence of float
        Masses, kg.
    x, y, z, phase_offset_deg : float
        Rotation axis position (y relative to d0), m, and phase offset, degrees.
    """

    x_points: tuple[float, ...]
    y_points: tuple[float, ...]
    z_points: tuple[float, ...]
    masses: tuple[float, ...]
    x: float
    y: float = 0.0
    z: float = 0.0
    phase_offset_deg: float = 0.0

    def __post_init__(self) -> None:
        check_fields(self)
        for name in ("x_points", "y_points", "z_points", "masses"):
            try:
                values = tuple(float(v) for v in getattr(self, name))
            except (TypeError, ValueError):
                raise ArgumentTypeError(f"{name} must be a sequence of real numbers") from None
            object.__setattr__(self, name, values)

    def to_dict(self) -> dict[str, Any]:
        """The ``[[bodies]]`` table of this body."""
        d = dataclasses.asdict(self)
        d["kind"] = "points"
        return {k: list(v) if isinstance(v, tuple) else v for k, v in d.items()}


@dataclass(frozen=True)
class Sector:
    """A homogeneous annular sector turning about a vertical axis (Virgo's calibrator rotors).

    Its opening is centred on the body's own +x axis; ``phase_offset_deg`` turns it.

    Parameters
    ----------
    radius, inner_radius : float
        Outer and inner radius, m.
    opening_angle_deg : float
        Opening angle, degrees (0 < angle <= 360).
    height : float
        Thickness along z, m.
    density : float
        Density, kg/m^3.
    x, y, z, phase_offset_deg : float
        Rotation axis (y relative to d0), m, and phase offset, degrees; as a part of a
        :class:`Rotor`, its place in the rotor's frame.
    """

    radius: float
    opening_angle_deg: float
    height: float
    density: float
    x: float
    y: float = 0.0
    z: float = 0.0
    phase_offset_deg: float = 0.0
    inner_radius: float = 0.0

    def __post_init__(self) -> None:
        check_fields(self)

    def to_dict(self) -> dict[str, Any]:
        """The ``[[bodies]]`` table of this body."""
        d = dataclasses.asdict(self)
        d["kind"] = "sector"
        return d


@dataclass(frozen=True)
class Rotor:
    """Several parts turning as one rotor about a vertical axis (a calibrator's masses).

    Each part (a :class:`Cylinder`, :class:`Sector` or :class:`PointBody`) is placed in the
    rotor's frame by its own ``x``, ``y``, ``z``, and turned about its own axis by its
    ``phase_offset_deg``. Parts do not nest.

    Parameters
    ----------
    parts : tuple of bodies
        The parts.
    x, y, z, phase_offset_deg : float
        Rotation axis (y relative to d0), m, and phase offset, degrees.
    """

    parts: tuple[Union[Cylinder, PointBody, Sector], ...]
    x: float
    y: float = 0.0
    z: float = 0.0
    phase_offset_deg: float = 0.0

    def __post_init__(self) -> None:
        check_fields(self)
        if not isinstance(self.parts, (tuple, list)):
            raise ArgumentTypeError(f"parts must be a tuple of bodies, got {type(self.parts).__name__}")
        object.__setattr__(self, "parts", tuple(self.parts))
        for j, part in enumerate(self.parts):
            if not isinstance(part, (Cylinder, PointBody, Sector)):
                raise ArgumentTypeError(
                    f"parts[{j}] must be a gravpy.Cylinder, Sector or PointBody, got {type(part).__name__}"
                )

    def to_dict(self) -> dict[str, Any]:
        """The ``[[bodies]]`` table of this rotor."""
        return {
            "kind": "parts", "x": self.x, "y": self.y, "z": self.z,
            "phase_offset_deg": self.phase_offset_deg, "parts": [p.to_dict() for p in self.parts],
        }


Body = Union[Cylinder, PointBody, Sector, Rotor]


@dataclass(frozen=True)
class Yukawa:
    """A Yukawa term added to Newton's potential, V = -G m1 m2 / r (1 + alpha e^(-r/range)).

    The pair force becomes G m1 m2 / r^2 (1 + alpha (1 + r/range) e^(-r/range))
    (docs/design.md#yukawa-interaction). A range shorter than the quadrature resolves (half the
    coarsest point spacing of the detector's or a rotor's rule) is refused when a sweep or a
    field is computed.

    Parameters
    ----------
    alpha : float
        Strength relative to Newton's attraction, dimensionless, either sign; finite.
    range : float
        Range lambda, m; finite and > 0.
    """

    alpha: float
    range: float

    def __post_init__(self) -> None:
        check_fields(self)
        _check_numbers("yukawa", self)
        if not self.range > 0.0:
            raise OutOfRangeError(f"yukawa.range = {self.range!r} is not allowed: it must be finite and > 0 m")

    def to_dict(self) -> dict[str, float]:
        """The ``[yukawa]`` table of the setup file."""
        return {"alpha": self.alpha, "range": self.range}


def _body_from_dict(data: dict[str, Any]) -> Body:
    d = dict(data)
    kind = d.pop("kind")
    if kind == "cylinder":
        holes = tuple(Hole(**h) for h in d.pop("holes", []))
        return Cylinder(**d, holes=holes)
    if kind == "sector":
        return Sector(**d)
    if kind == "parts":
        parts = tuple(_body_from_dict(p) for p in d.pop("parts", []))
        return Rotor(parts=parts, **d)  # type: ignore[arg-type]
    return PointBody(**d)


@dataclass(frozen=True)
class Setup:
    """A detector, its transmitter bars (bar 1 first) and the gravitational constant.

    The distance d0 between the detector axis and the rotation centres is not part of a
    setup: sweeps vary it. ``misalignment_deg`` is the angle about z from the detector axis
    to the line through the rotation centres (the transmitter turns about (L/2, d0)).
    ``yukawa`` adds a :class:`Yukawa` term to Newton's law (``None``: pure Newton).
    Construction validates every field (``ValueError`` names it).
    """

    detector: Detector
    bars: tuple[Bar, ...]
    gravitational_constant: float = _gravpy.G_CODATA_2018
    misalignment_deg: float = 0.0
    bodies: tuple[Body, ...] = ()
    yukawa: Optional[Yukawa] = None

    def __post_init__(self) -> None:
        check_fields(self)
        if not isinstance(self.detector, Detector):
            raise ArgumentTypeError(f"detector must be a gravpy.Detector, got {type(self.detector).__name__}")
        for name in ("bars", "bodies"):
            value = getattr(self, name)
            if isinstance(value, (Bar, Cylinder, PointBody)) or not isinstance(value, (tuple, list)):
                raise ArgumentTypeError(f"{name} must be a tuple of bodies, got {type(value).__name__}")
            object.__setattr__(self, name, tuple(value))
        _check_numbers("detector", self.detector)
        if self.yukawa is not None and not isinstance(self.yukawa, Yukawa):
            raise ArgumentTypeError(f"yukawa must be a gravpy.Yukawa or None, got {type(self.yukawa).__name__}")
        for name in ("gravitational_constant", "misalignment_deg"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ArgumentTypeError(f"{name} = {value!r} is not allowed: it must be a real number")
        for i, bar in enumerate(self.bars):
            if not isinstance(bar, Bar):
                raise ArgumentTypeError(f"bars[{i}] must be a gravpy.Bar, got {type(bar).__name__}")
            _check_numbers(f"bars[{i}]", bar)
        for i, body in enumerate(self.bodies):
            if not isinstance(body, (Cylinder, PointBody, Sector, Rotor)):
                raise ArgumentTypeError(
                    f"bodies[{i}] must be a gravpy.Cylinder, Sector, PointBody or Rotor, "
                    f"got {type(body).__name__}"
                )
            _check_body(f"bodies[{i}]", body)
        _gravpy.validate_setup(self.to_dict())

    def to_dict(self) -> dict[str, Any]:
        """The setup in the setup-file schema (``None`` fields left out)."""
        detector = {k: v for k, v in dataclasses.asdict(self.detector).items() if v is not None}
        out: dict[str, Any] = {
            "gravitational_constant": self.gravitational_constant,
            "misalignment_deg": self.misalignment_deg,
            "detector": detector,
            "bars": [dataclasses.asdict(b) for b in self.bars],
        }
        if self.bodies:
            out["bodies"] = [b.to_dict() for b in self.bodies]
        if self.yukawa is not None:
            out["yukawa"] = self.yukawa.to_dict()
        return out

    @classmethod
    @checked
    def from_dict(cls, data: dict[str, Any]) -> "Setup":
        """A setup from its dict form; unknown keys raise ``ValueError``."""
        _gravpy.validate_setup(data)
        return cls(
            detector=Detector(**data["detector"]),
            bars=tuple(Bar(**b) for b in data.get("bars", [])),
            bodies=tuple(_body_from_dict(b) for b in data.get("bodies", [])),
            gravitational_constant=data.get("gravitational_constant", _gravpy.G_CODATA_2018),
            misalignment_deg=data.get("misalignment_deg", 0.0),
            yukawa=Yukawa(**data["yukawa"]) if data.get("yukawa") is not None else None,
        )

    @classmethod
    @checked
    def from_toml(cls, text: str) -> "Setup":
        """A setup from the text of a TOML setup file."""
        return cls.from_dict(_gravpy.parse_setup(text))

    def to_toml(self) -> str:
        """The setup as a TOML setup file."""
        return _gravpy.setup_to_toml(self.to_dict())

    def replace(self, **changes: Any) -> "Setup":
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)

    def min_distances(self) -> list[float]:
        """Smallest d0 (m) at which each bar clears the detector over a full turn."""
        return _gravpy.min_distances(self.to_dict())

    def check_distance(self, d0: float) -> None:
        """Raise ``ValueError`` if a bar would hit the detector at ``d0`` (m)."""
        _gravpy.check_distance(self.to_dict(), float(d0))

    @property
    def angular_frequency(self) -> float:
        """First bending resonance omega0 used for the response, rad/s."""
        return _gravpy.detector_properties(self.to_dict())["angular_frequency"]

    @property
    def modal_mass(self) -> float:
        """Modal mass m* = M_d / 4 of the first bending mode, kg."""
        return _gravpy.detector_properties(self.to_dict())["modal_mass"]

    @property
    def time_constant(self) -> float:
        """Detector time constant tau = 2 Q / omega0, s."""
        return _gravpy.detector_properties(self.to_dict())["time_constant"]

    def configuration_names(self) -> list[str]:
        """Every rotation configuration of this setup, in the paper's order."""
        return _gravpy.configuration_names(self.rotor_count)

    @property
    def rotor_count(self) -> int:
        """Number of rotating transmitters: the bars, then the bodies."""
        return len(self.bars) + len(self.bodies)


def _check_body(prefix: str, body: object) -> None:
    """Every number of a body (its holes and parts included) is real and finite."""
    if isinstance(body, Cylinder):
        _check_numbers(prefix, body, skip=("holes",))
        for h, hole in enumerate(body.holes):
            if not isinstance(hole, Hole):
                raise ArgumentTypeError(f"{prefix}.holes[{h}] must be a gravpy.Hole")
            _check_numbers(f"{prefix}.holes[{h}]", hole)
    elif isinstance(body, Sector):
        _check_numbers(prefix, body)
    elif isinstance(body, Rotor):
        _check_numbers(prefix, body, skip=("parts",))
        for j, part in enumerate(body.parts):
            _check_body(f"{prefix}.parts[{j}]", part)


def _check_numbers(prefix: str, part: object, skip: tuple[str, ...] = ()) -> None:
    """Every field of a setup part is a real number (or None where optional)."""
    for f in dataclasses.fields(part):  # type: ignore[arg-type]
        if f.name in skip:
            continue
        value = getattr(part, f.name)
        if value is None and f.default is None:
            continue
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise ArgumentTypeError(
                f"{prefix}.{f.name} = {value!r} is not allowed: it must be a real number"
            )
        try:
            as_float = float(value)
        except OverflowError:
            as_float = float("inf")
        if not math.isfinite(as_float):
            raise OutOfRangeError(f"{prefix}.{f.name} = {value!r} is not allowed: it must be finite")
        # numpy scalars (float32, int64, ...) and ints are real numbers too; store plain floats.
        object.__setattr__(part, f.name, as_float)


def paper_setup() -> Setup:
    """The paper's setup: Table S1 and Sec. 3 (x0 = 800 mm, Q = 44819, f0 = 42.650759 Hz).

    Returns
    -------
    Setup
    """
    return Setup.from_dict(_gravpy.paper_setup())
