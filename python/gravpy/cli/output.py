"""What the command prints, made safe for the terminal it prints to: characters the stream's
encoding cannot show (an ASCII locale, ``PYTHONIOENCODING=ascii``) fall back to ASCII words
("deg" for the degree sign), decided once when the command starts; an error or a warning is
exactly one line, with control characters (a newline in a file name) escaped."""

from __future__ import annotations

import codecs
import math
import re
import sys
from typing import TextIO

__all__ = ["ASCII_FALLBACK", "configure_streams", "number", "one_line", "short_numbers"]

#: ASCII spellings of the non-ASCII characters gravpy prints.
ASCII_FALLBACK = {
    "\u00b0": " deg", "\u00b1": "+/-", "\u00d7": "x", "\u00b5": "u", "\u03bc": "u",
    "\u2212": "-", "\u2013": "-", "\u2014": "--", "\u2026": "...", "\u00b2": "^2", "\u00b3": "^3",
    "\u2009": " ", "\u00a0": " ", "\u0393": "Gamma", "\u03c9": "omega", "\u03c3": "sigma",
    "\u03c7": "chi", "\u0394": "Delta", "\u03b4": "delta", "\u03c6": "phi", "\u2248": "~",
    "\u2264": "<=", "\u2265": ">=", "\u2192": "->", "\u221e": "inf", "\u00b7": "*",
}
_HANDLER = "gravpy-ascii-fallback"


def _fallback(error: UnicodeError) -> tuple[str, int]:
    if not isinstance(error, UnicodeEncodeError):
        raise error
    bad = error.object[error.start:error.end]
    text = "".join(ASCII_FALLBACK.get(c, c.encode("ascii", "backslashreplace").decode("ascii")) for c in bad)
    return text, error.end


codecs.register_error(_HANDLER, _fallback)


def _configure(stream: TextIO) -> None:
    # The handler runs only for a character the encoding cannot show (none, for UTF-8).
    reconfigure = getattr(stream, "reconfigure", None)
    if reconfigure is not None:
        reconfigure(errors=_HANDLER)


def configure_streams() -> None:
    """Make stdout and stderr fall back to ASCII words where their encoding cannot show a
    character (called once, before the command prints anything)."""
    for stream in (sys.stdout, sys.stderr):
        if stream is not None:
            _configure(stream)


def number(value: float, spec: str, unknown: str = "undefined") -> str:
    """``value`` formatted with ``spec``, or ``unknown`` for NaN or an infinity (printed
    results never show nan or inf)."""
    return format(value, spec) if math.isfinite(value) else unknown


#: A number written out in positional notation, not part of a name or path: Rust's `{}`
#: prints 1e-300 as "0." and 299 zeros and a 1, and 1e300 as 301 digits.
_POSITIONAL = re.compile(r"(?<![\w./-])-?\d+(?:\.\d+)?(?![\w/-]|\.\w)")
#: Digits beyond which a number is positional padding, not precision: a double's shortest
#: exact form has at most 17 significant digits.
_MAX_DIGITS = 17


def short_numbers(message: str) -> str:
    """``message`` with every number of more than 17 digits (zeros written out) shown as
    ``%.6g``, so that a value of 1e-300 in an error is ``1e-300``, not 302 characters."""

    def shorten(m: "re.Match[str]") -> str:
        text = m.group(0)
        return f"{float(text):.6g}" if sum(c.isdigit() for c in text) > _MAX_DIGITS else text

    return _POSITIONAL.sub(shorten, message)


def one_line(message: str) -> str:
    """``message`` with its control characters escaped (``\\n`` for a newline in a file name),
    so that it stays one line."""
    if message.isprintable():
        return message
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in message)
