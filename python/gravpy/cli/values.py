"""Option types that check a value's range while the command line is parsed, so that a bad
value is a one-line usage error naming the option (argparse adds ``argument --name:``)."""

from __future__ import annotations

import argparse
import math

from typing import Any, Callable, Optional, Sequence, Union

from .._engine.limits import MAX_D0_COUNT
from ..errors import OutOfRangeError

__all__ = ["AppendDistance", "bounded", "non_empty", "relative_uncertainty"]


def bounded(low: float, high: float, what: str) -> Callable[[str], float]:
    """An option type: a finite number from ``low`` to ``high`` (``what`` it is, for the
    message)."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
        if not (math.isfinite(value) and low <= value <= high):
            raise argparse.ArgumentTypeError(f"{text} is not allowed: {what} is from {low:g} to {high:g}")
        return value

    parse.__name__ = "number"  # what argparse calls the type in its messages
    return parse


def non_empty(what: str) -> Callable[[str], str]:
    """An option type: any text but the empty one (or only blanks), which would otherwise read
    as "not given" (``--out ''`` writing nothing, ``--scheduler ''`` running locally);
    ``what`` the value must be, for the message."""

    def parse(text: str) -> str:
        if not text.strip():
            raise argparse.ArgumentTypeError(f"{text!r} is not allowed: it must be {what}")
        return text

    parse.__name__ = "text"  # what argparse calls the type in its messages
    return parse


def relative_uncertainty(text: str) -> float:
    """A relative standard uncertainty: a finite number from 0 to 1."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (math.isfinite(value) and 0.0 <= value <= 1.0):
        raise argparse.ArgumentTypeError(f"{text} is not allowed: a relative uncertainty is from 0 to 1")
    return value


def yukawa_term(text: str) -> tuple[float, float]:
    """``--yukawa ALPHA,RANGE``: a finite strength alpha (either sign) and a finite range > 0 m."""
    parts = text.split(",")
    try:
        alpha, range_ = (float(p) for p in parts) if len(parts) == 2 else (math.nan, math.nan)
    except ValueError:
        alpha = range_ = math.nan
    if len(parts) != 2 or not math.isfinite(alpha):
        raise argparse.ArgumentTypeError(
            f"{text!r} is not allowed: it must be ALPHA,RANGE, two numbers such as 1e-3,0.05 "
            "(alpha finite, either sign; range finite and > 0 m)")
    if not (math.isfinite(range_) and range_ > 0):
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: RANGE must be finite and > 0 m")
    return alpha, range_


yukawa_term.__name__ = "ALPHA,RANGE"  # what argparse calls the type in its messages


def log_ranges(values: Optional[Sequence[float]]) -> Optional[list[float]]:
    """``--ranges MIN MAX COUNT``: COUNT log-spaced ranges from MIN to MAX m (None when the
    option is absent)."""
    if values is None:
        return None
    low, high, count = values
    if not (math.isfinite(low) and math.isfinite(high) and 0 < low < high and count == int(count)
            and 2 <= count <= 200):
        raise OutOfRangeError(f"--ranges {low:g} {high:g} {count:g} is not allowed: it must be 0 < MIN < MAX "
                              "(m) and COUNT an integer from 2 to 200")
    step = (math.log10(high) - math.log10(low)) / (int(count) - 1)
    return [10 ** (math.log10(low) + step * i) for i in range(int(count))]


class AppendDistance(argparse.Action):
    """``action="append"`` for a repeatable ``--d0``: appends in place (argparse's own copies
    the list on every use, quadratic in the count) and refuses more than
    :data:`~gravpy._engine.limits.MAX_D0_COUNT` distances while parsing."""

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace,
                 values: Union[str, Sequence[Any], None], option_string: Optional[str] = None) -> None:
        items = getattr(namespace, self.dest, None)
        if items is None:
            items = []
            setattr(namespace, self.dest, items)
        if len(items) >= MAX_D0_COUNT:
            parser.error(f"{option_string}: more than {MAX_D0_COUNT} distances, the cap")
        items.append(values)
