"""Numerical resolution: how finely bars, detector and the turn are sampled."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Literal

from .. import _gravpy
from .arguments import check_fields
from ..errors import ArgumentTypeError, InvalidValueError, OutOfRangeError

__all__ = ["AxisRule", "BodyRule", "Resolution", "RESOLUTION_AXES"]

#: The names :meth:`Resolution.refined` accepts.
RESOLUTION_AXES = (
    "bar_length",
    "bar_width",
    "bar_height",
    "detector_length",
    "detector_width",
    "detector_height",
    "angles",
)


@dataclass(frozen=True)
class AxisRule:
    """Composite Gauss-Legendre rule: ``cells`` equal cells, ``order`` points each
    (``order = 1`` is the midpoint rule of equal cells)."""

    cells: int
    order: int

    def __post_init__(self) -> None:
        check_fields(self)

    @property
    def points(self) -> int:
        """Points the rule places."""
        return self.cells * self.order


@dataclass(frozen=True)
class BodyRule:
    """How discs are split into point masses: Gauss-Legendre across the radius and height,
    ``azimuthal`` equal steps around each ring."""

    radial: AxisRule = AxisRule(4, 6)
    azimuthal: int = 96
    height: AxisRule = AxisRule(1, 4)

    def __post_init__(self) -> None:
        check_fields(self)


@dataclass(frozen=True)
class Resolution:
    """Everything that sets the numerical error of a computation.

    Use :meth:`default` (converged to better than 1e-4 relative in Gamma) or :meth:`paper`
    (the paper's 396 bar elements and 64 angles, App. B). ``bar_model`` chooses point masses,
    the exact prism (Nagy et al. 2000) or a thin rod for the bars.
    """

    bar_length: AxisRule
    bar_width: AxisRule
    bar_height: AxisRule
    detector_length: AxisRule
    detector_width: AxisRule
    detector_height: AxisRule
    model: Literal["1d", "3d"] = "3d"
    angles: int = 64
    half_turn_symmetry: bool = True
    bar_model: Literal["points", "prism", "rod"] = "points"
    body: BodyRule = BodyRule()

    def __post_init__(self) -> None:
        check_fields(self)
        if self.model not in ("1d", "3d"):
            raise InvalidValueError(f"model = {self.model!r} is not allowed: it must be '1d' or '3d'")
        if self.bar_model not in ("points", "prism", "rod"):
            raise InvalidValueError(
                f"bar_model = {self.bar_model!r} is not allowed: it must be 'points', 'prism' or 'rod'"
            )
        for name in RESOLUTION_AXES[:-1]:
            rule = getattr(self, name)
            if not isinstance(rule, AxisRule):
                raise ArgumentTypeError(f"{name} must be a gravpy.AxisRule, got {type(rule).__name__}")
            for part in ("cells", "order"):
                value = getattr(rule, part)
                if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                    raise OutOfRangeError(
                        f"{name}.{part} = {value!r} is not allowed: it must be an integer >= 1"
                    )
        if isinstance(self.angles, bool) or not isinstance(self.angles, int) or self.angles < 2:
            raise OutOfRangeError(f"angles = {self.angles!r} is not allowed: it must be an integer >= 2")
        _gravpy.validate_resolution(self.to_dict())

    @classmethod
    def default(cls) -> "Resolution":
        """The converged default."""
        return cls.from_dict(_gravpy.default_resolution())

    @classmethod
    def test_mass(cls) -> "Resolution":
        """The default of a rigid test mass: 10 Gauss points along each of its own coordinates
        (``detector_length`` along the axis; ``detector_width``, ``detector_height`` across
        it, see docs/design.md#rigid-test-masses), rotor parts at 4 x 16 x 4, 32 angles."""
        return cls.from_dict(_gravpy.test_mass_resolution())

    @classmethod
    def paper(cls) -> "Resolution":
        """The paper's resolution: 99 x 2 x 2 equal bar cells, 64 angles, 576 3D nodes."""
        return cls.from_dict(_gravpy.paper_resolution())

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> "Resolution":
        """From the nested dict form used by the extension."""
        bar, det = data["bar"], data["detector"]
        return cls(
            bar_length=AxisRule(**bar["length"]),
            bar_width=AxisRule(**bar["width"]),
            bar_height=AxisRule(**bar["height"]),
            detector_length=AxisRule(**det["length"]),
            detector_width=AxisRule(**det["width"]),
            detector_height=AxisRule(**det["height"]),
            model=data["model"],
            angles=data["angles"],
            half_turn_symmetry=data["half_turn_symmetry"],
            bar_model=data.get("bar_model", "points"),
            body=BodyRule(
                radial=AxisRule(**data["body"]["radial"]),
                azimuthal=data["body"]["azimuthal"],
                height=AxisRule(**data["body"]["height"]),
            )
            if "body" in data
            else BodyRule(),
        )

    def to_dict(self) -> dict[str, Any]:
        """The nested dict form used by the extension."""
        rule = dataclasses.asdict
        return {
            "bar": {
                "length": rule(self.bar_length),
                "width": rule(self.bar_width),
                "height": rule(self.bar_height),
            },
            "detector": {
                "length": rule(self.detector_length),
                "width": rule(self.detector_width),
                "height": rule(self.detector_height),
            },
            "model": self.model,
            "angles": self.angles,
            "half_turn_symmetry": self.half_turn_symmetry,
            "bar_model": self.bar_model,
            "body": {
                "radial": rule(self.body.radial),
                "azimuthal": self.body.azimuthal,
                "height": rule(self.body.height),
            },
        }

    def replace(self, **changes: Any) -> "Resolution":
        """A copy with some fields changed."""
        return dataclasses.replace(self, **changes)

    def refined(self, axis: str, factor: int = 2) -> "Resolution":
        """A copy with one axis ``factor`` times finer (more cells, or more angles)."""
        if axis == "angles":
            return self.replace(angles=self.angles * factor)
        if axis not in RESOLUTION_AXES:
            raise InvalidValueError(f"axis = {axis!r} is not allowed: it must be one of {RESOLUTION_AXES}")
        rule: AxisRule = getattr(self, axis)
        return self.replace(**{axis: AxisRule(rule.cells * factor, rule.order)})

    def coarsened(self) -> "Resolution":
        """A copy about half as fine on every axis (half the cells, or one point less per
        cell where there is a single cell; half the angles): the second evaluation behind the
        error estimates of :func:`gravpy.sweep`."""

        def half(rule: AxisRule) -> AxisRule:
            if rule.cells >= 2:
                return AxisRule(rule.cells // 2, rule.order)
            return AxisRule(1, max(1, rule.order - 1))

        return self.replace(
            bar_length=half(self.bar_length),
            bar_width=half(self.bar_width),
            bar_height=half(self.bar_height),
            detector_length=half(self.detector_length),
            detector_width=half(self.detector_width),
            detector_height=half(self.detector_height),
            angles=max(2, self.angles // 2),
        )

    @property
    def bar_points(self) -> int:
        """Point masses per bar."""
        return self.bar_length.points * self.bar_width.points * self.bar_height.points

    @property
    def detector_nodes(self) -> int:
        """Detector quadrature nodes."""
        if self.model == "1d":
            return self.detector_length.points
        return (
            self.detector_length.points
            * self.detector_width.points
            * self.detector_height.points
        )
