"""Types at the API, checked in one place: the public functions (:func:`checked`) and the
setup and result dataclasses (:func:`check_fields`) check their arguments against their own
annotations.

An argument of the wrong type raises ``TypeError`` (:class:`gravpy.errors.ArgumentTypeError`, also a ``ValueError``) naming it (``d0 = '0.3' is not allowed: it
must be a number, a sequence of numbers or a numpy array``), before any work, instead of an
``AttributeError``, ``KeyError`` or "cannot unpack" from deep inside. A container of the right
kind but the wrong length raises ``ValueError``. numpy scalars are accepted wherever the
annotation says ``float`` or ``int`` and become Python numbers, so results and stored fields
do not depend on which one the caller passed.

The annotations understood: ``float``, ``int``, ``str``, ``bool``, classes, ``Optional`` and
``Union``, ``Sequence[X]`` / ``list[X]`` / ``tuple[X, ...]`` / ``tuple[X, Y]``,
``numpy.typing.ArrayLike`` and ``NDArray`` (numbers, never text, a mapping or ``None``);
anything else (``Any``, ``Callable``, ``Mapping``, ...) is not checked.
"""

from __future__ import annotations

import collections.abc
import dataclasses
import decimal
import functools
import inspect
import numbers
import sys
import types
import typing
from typing import TYPE_CHECKING, Any, Callable, TypeVar

from ..errors import ArgumentTypeError, InvalidValueError

if TYPE_CHECKING:
    import numpy as np
    import numpy.typing as npt

__all__ = ["checked", "check_fields", "real_array"]

F = TypeVar("F", bound=Callable[..., Any])

#: Checking never looks at more than this many items of a container (a huge list of
#: distances is refused by its count cap, not iterated here).
_MAX_ITEMS_CHECKED = 100_000
_UNCHECKED = object()


def _numpy() -> Any:
    """numpy when something has imported it, else None. Without numpy in the process no value
    can be a numpy object and no annotation a numpy type, so every numpy case of the checks
    below is then skipped: a setup or a resolution is checked without importing numpy (the
    command line's Table 2 runs without it)."""
    return sys.modules.get("numpy")


def _array_like() -> Any:
    """``numpy.typing.ArrayLike``, or None without numpy."""
    if _numpy() is None:
        return None
    import numpy.typing as npt

    return npt.ArrayLike


def _array_like_members() -> set[Any]:
    """The members of numpy's ArrayLike union (a Union holding all of them is array-like)."""
    array_like = _array_like()
    return set(typing.get_args(array_like)) if array_like is not None else set()


def _is(value: Any, kinds: tuple[type, ...]) -> bool:
    """isinstance, without narrowing ``value`` for the type checker (the kinds are built at
    run time)."""
    return isinstance(value, kinds)


def _kinds(python: tuple[type, ...], *numpy_names: str) -> tuple[type, ...]:
    """``python`` plus the numpy scalar types named, when numpy is loaded."""
    np = _numpy()
    return python + tuple(getattr(np, n) for n in numpy_names) if np is not None else python


class _Mismatch(Exception):
    """The value does not fit the annotation (``wrong_length``: a container of the right
    kind but the wrong length, a ValueError)."""

    def __init__(self, wrong_length: bool = False) -> None:
        self.wrong_length = wrong_length


def _describe(hint: Any) -> str:
    if hint is float:
        return "a number"
    if hint is int:
        return "an integer"
    if hint is str:
        return "a str"
    if hint is bool:
        return "True or False"
    if hint is type(None):
        return "None"
    array_like = _array_like()
    if array_like is not None and hint is array_like:
        return "numbers (a number, a sequence or a numpy array)"
    origin = typing.get_origin(hint)
    if origin in (typing.Union, types.UnionType):
        members = typing.get_args(hint)
        known = _array_like_members()
        if known and known <= set(members):
            members = tuple(a for a in members if a not in known) + (array_like,)
        return " or ".join(_describe(a) for a in members)
    np = _numpy()
    if np is not None and origin is np.ndarray:
        return "a numpy array"
    if origin in (list, tuple, collections.abc.Sequence):
        args = typing.get_args(hint)
        if origin is tuple and args and args[-1] is not Ellipsis:
            return f"a tuple of {len(args)} ({', '.join(_describe(a) for a in args)})"
        return f"a sequence of {_describe(args[0])}" if args else "a sequence"
    if isinstance(hint, type):
        return f"a {hint.__name__}"
    return str(hint)


def _convert(value: Any, hint: Any) -> Any:
    """``value`` as ``hint`` says (numpy scalars as Python numbers), or :class:`_Mismatch`."""
    if hint is Any or isinstance(hint, TypeVar):
        return value
    np = _numpy()
    booleans = _kinds((bool,), "bool_")
    if hint is float:
        if _is(value, booleans) or not _is(value, _kinds((int, float), "integer", "floating")):
            raise _Mismatch
        try:
            return float(value)
        except OverflowError:  # an int beyond the float range: infinite, refused by the range checks
            return float("inf") if value > 0 else float("-inf")
    if hint is int:
        if _is(value, booleans) or not _is(value, _kinds((int,), "integer")):
            raise _Mismatch
        return int(value)
    if hint is bool:
        if not _is(value, booleans):
            raise _Mismatch
        return bool(value)
    if hint is complex:
        if _is(value, booleans) or not _is(value, _kinds((int, float, complex), "number")):
            raise _Mismatch
        return complex(value)
    if hint is type(None):
        if value is not None:
            raise _Mismatch
        return None
    array_like = _array_like()
    if array_like is not None and hint is array_like:
        if value is None or isinstance(value, (str, bytes, collections.abc.Mapping, collections.abc.Set)):
            raise _Mismatch
        return value
    origin = typing.get_origin(hint)
    if origin is typing.Literal:
        # The right type is enough here: the function names the allowed values itself.
        if not any(isinstance(value, type(a)) for a in typing.get_args(hint)):
            raise _Mismatch
        return value
    if origin is collections.abc.Mapping or origin is dict:
        if not isinstance(value, collections.abc.Mapping):
            raise _Mismatch
        return value
    if origin in (typing.Union, types.UnionType):
        members = typing.get_args(hint)
        known = _array_like_members()
        if known and known <= set(members):  # Optional[ArrayLike] and the like, flattened
            members = tuple(a for a in members if a not in known) + (array_like,)
        wrong_length = False
        for arg in members:
            try:
                return _convert(value, arg)
            except _Mismatch as e:
                wrong_length = wrong_length or e.wrong_length
        raise _Mismatch(wrong_length)
    if np is not None and origin is np.ndarray:
        if not isinstance(value, np.ndarray):
            raise _Mismatch
        return value
    if origin in (list, tuple, collections.abc.Sequence):
        return _convert_sequence(value, origin, typing.get_args(hint))
    if origin is None and isinstance(hint, type):
        try:
            fits = isinstance(value, hint)
        except TypeError:  # a protocol that cannot be checked at run time
            return value
        if not fits:
            raise _Mismatch
        return value
    return value  # not an annotation checked here


def _convert_sequence(value: Any, origin: Any, args: tuple[Any, ...]) -> Any:
    np = _numpy()
    arrays = (np.ndarray,) if np is not None else ()
    if isinstance(value, (str, bytes, collections.abc.Mapping)) or not _is(
        value, (collections.abc.Sequence, *arrays)
    ):
        raise _Mismatch
    if _is(value, arrays) or not args:
        return value  # numbers (checked by the function), or no item type to check
    if origin is tuple and args[-1] is not Ellipsis:
        if len(value) != len(args):
            raise _Mismatch(wrong_length=True)
        return tuple(_convert(v, a) for v, a in zip(value, args))
    if len(value) > _MAX_ITEMS_CHECKED:
        return value
    items = [_convert(v, args[0]) for v in value]
    # A tuple annotation (a frozen dataclass field) stores a tuple, whatever sequence came in.
    return tuple(items) if origin is tuple or isinstance(value, tuple) else items


def _check(name: str, value: Any, hint: Any) -> Any:
    try:
        return _convert(value, hint)
    except _Mismatch as e:
        message = f"{name} = {_shown(value)} is not allowed: it must be {_describe(hint)}"
        raise (InvalidValueError if e.wrong_length else ArgumentTypeError)(message) from None


def _shown(value: Any) -> str:
    shown = repr(value)
    return shown if len(shown) <= 60 else shown[:57] + "..."


def real_array(name: str, value: Any) -> npt.NDArray[np.float64]:
    """``value`` as a float64 array, or :class:`~gravpy.errors.ArgumentTypeError` naming
    ``name`` (text, complex numbers or other objects inside the array), or
    :class:`~gravpy.errors.InvalidValueError` (a ragged nesting with no array shape).

    The annotation ``ArrayLike`` only refuses text, a mapping or ``None`` at the top: what an
    array holds is checked here, where the function makes its array, so that numpy's
    conversion errors (which do not name the argument) never reach the caller.
    """
    import numpy as np

    try:
        raw = np.asarray(value)
    except ValueError:  # "inhomogeneous shape": a ragged nesting of sequences
        raise InvalidValueError(f"{name} = {_shown(value)} is not allowed: its sequences must "
                                "have equal lengths (an array shape)") from None
    # Objects that are real numbers (Fraction, Decimal, an object array of floats) convert;
    # booleans are not numbers here, as for ``float``, and text is not either.
    if raw.dtype.kind == "O" and all(
        isinstance(v, (numbers.Real, decimal.Decimal)) and not isinstance(v, bool) for v in raw.flat
    ):
        return raw.astype(np.float64)
    if raw.dtype.kind not in "iuf":
        raise ArgumentTypeError(f"{name} = {_shown(value)} is not allowed: it must be real numbers "
                                "(a number, a sequence or a numpy array)")
    return np.asarray(raw, dtype=np.float64)


def _hints(owner: Any, annotations: dict[str, Any]) -> dict[str, Any]:
    """Each annotation evaluated in its module (one that cannot be, e.g. a name imported for
    type checking only, is left unchecked)."""
    module = sys.modules.get(owner.__module__)
    namespace = {**vars(typing), **(vars(module) if module else {})}
    if _numpy() is not None:  # a module may name numpy only under TYPE_CHECKING
        import numpy as np
        import numpy.typing as npt

        namespace.update(npt=npt, np=np)
    out = {}
    for name, text in annotations.items():
        if name == "return":
            continue
        try:
            out[name] = eval(text, namespace) if isinstance(text, str) else text
        except Exception:  # noqa: BLE001 - an annotation this checker cannot read
            continue
    return out


def checked(fn: F) -> F:
    """Decorator: check (and convert numpy scalars in) the arguments of ``fn`` against its
    annotations before it runs; see the module docstring."""
    signature = inspect.signature(fn)
    hints: dict[str, Any] = {}

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        if not hints:
            hints.update(_hints(fn, dict(fn.__annotations__)) or {"": None})
        try:
            bound = signature.bind(*args, **kwargs)
        except TypeError as e:
            raise TypeError(f"{fn.__name__}(): {e}") from None
        for name, value in bound.arguments.items():
            hint = hints.get(name, _UNCHECKED)
            if hint is not _UNCHECKED and signature.parameters[name].kind not in (
                inspect.Parameter.VAR_POSITIONAL, inspect.Parameter.VAR_KEYWORD
            ):
                bound.arguments[name] = _check(name, value, hint)
        return fn(*bound.args, **bound.kwargs)

    return typing.cast(F, wrapper)


_FIELD_HINTS: dict[type, dict[str, Any]] = {}


def check_fields(obj: Any) -> None:
    """Check (and convert numpy scalars in) the fields of a dataclass instance against their
    annotations; call it first thing in ``__post_init__``."""
    cls = type(obj)
    hints = _FIELD_HINTS.get(cls)
    if hints is None:
        annotations: dict[str, Any] = {}
        for klass in reversed(cls.__mro__):
            annotations.update(getattr(klass, "__annotations__", {}))
        hints = _FIELD_HINTS[cls] = _hints(cls, annotations)
    for f in dataclasses.fields(obj):
        if f.name in hints:
            value = getattr(obj, f.name)
            converted = _check(f.name, value, hints[f.name])
            if converted is not value:
                object.__setattr__(obj, f.name, converted)
