"""The exceptions gravpy raises, as one hierarchy (as polars and pydantic-core do).

Every error of the user's making is a :class:`GravpyError`, which is a ``ValueError``, so that
code written as ``except ValueError`` keeps working. Each variant of gravkernel's ``Error`` is
raised as its own class, one to one:

============================  =================================
gravkernel ``Error``          Python class
============================  =================================
``OutOfRange``                :class:`OutOfRangeError`
``Missing``                   :class:`MissingValueError`
``Invalid``                   :class:`InvalidValueError`
``Collision``                 :class:`ClearanceError`
``BodiesOverlap``             :class:`OverlapError`
``SingularFieldPoint``        :class:`SingularPointError`
``UnknownConfiguration``      :class:`ConfigurationError`
``UnknownMode``               :class:`ModeError`
``SetupFile``                 :class:`SetupFileError`
``TooLarge``                  :class:`TooLargeError`
``NonFinite``                 :class:`NumericalError`
``Internal``                  :class:`InternalError` (a ``RuntimeError``: please report it)
``Interrupted``               ``KeyboardInterrupt``
(none: Python only)           :class:`OutputFileError`
============================  =================================

:class:`OutputFileError` has no gravkernel variant: gravkernel writes no files, and every
file gravpy writes goes through its Python file layer (:mod:`gravpy.io`).

An argument of the wrong type raises :class:`ArgumentTypeError`, which is both a ``TypeError``
(what Python code expects of a wrong type) and a :class:`GravpyError`.
"""

from __future__ import annotations

__all__ = [
    "with_context",
    "ArgumentTypeError",
    "ClearanceError",
    "ConfigurationError",
    "GeometryError",
    "GravpyError",
    "InputFileError",
    "InternalError",
    "InvalidValueError",
    "MissingValueError",
    "ModeError",
    "NumericalError",
    "OutOfRangeError",
    "OutputFileError",
    "OverlapError",
    "SetupError",
    "SetupFileError",
    "SingularPointError",
    "TooLargeError",
]


class GravpyError(ValueError):
    """Base of every error gravpy raises for a bad input, setup, resolution or file."""


class ArgumentTypeError(GravpyError, TypeError):
    """An argument of the wrong type; the message names the argument and the types allowed."""


class OutOfRangeError(GravpyError):
    """A number outside its allowed range (NaN and infinity included); the message names the
    field (``bars[0].mass``, ``resolution.angles``, ``d0``) and the range allowed."""


class MissingValueError(GravpyError):
    """A required value that was not given; the message names it and what it must be."""


class InvalidValueError(GravpyError):
    """A value not allowed for a reason other than its range: a name not in a list, samples
    out of order, an array of the wrong shape."""


class SetupError(GravpyError):
    """Base of the errors in a setup: its geometry, or the file it was read from."""


class GeometryError(SetupError):
    """Bodies that cannot stand where they were put."""


class ClearanceError(GeometryError):
    """A body whose swept volume would hit the detector at the distance asked for; the
    message gives the smallest d0 that keeps it clear."""


class OverlapError(GeometryError):
    """Two transmitter bodies whose swept volumes overlap."""


class SingularPointError(GeometryError):
    """A field point where the field is infinite: on a point mass (or on a rod's axis inside
    it)."""


class ConfigurationError(GravpyError):
    """A configuration name that this setup does not have (e.g. three directions for two
    bars)."""


class ModeError(GravpyError):
    """A detector mode name that is not known."""


class InputFileError(GravpyError):
    """A file that cannot be read as what it should hold (setup TOML, sweep or measurement
    CSV); the message names the line or column where it can."""


class OutputFileError(GravpyError):
    """A file that cannot be written (a folder in its place, a missing or read-only folder, a
    full disk); the message names the file and the reason, and the previous file, if any, is
    intact. Python only: no gravkernel variant (gravkernel writes no files)."""


class SetupFileError(InputFileError, SetupError):
    """A setup file (or setup dict) that does not follow the setup schema."""


class TooLargeError(GravpyError):
    """A request over a cap or the cost budget (too many points, distances, angles or
    interactions); the message names the knob, and ``force=True`` lifts the cost budget."""


class NumericalError(GravpyError):
    """A computation that would give NaN or infinity (never returned silently)."""


class InternalError(RuntimeError):
    """A failure inside gravkernel that no input should cause; please report it."""


def with_context(error: ValueError, context: str, default: type[GravpyError]) -> GravpyError:
    """``error`` again with ``context`` (a file name, a line) in front of its message: of its own
    class when it is already a :class:`GravpyError` (a ``bars[0].mass`` out of range in a
    setup file stays an :class:`OutOfRangeError`), else of class ``default``."""
    cls = type(error) if isinstance(error, GravpyError) else default
    return cls(f"{context}: {error}")
