"""Warnings that point at the user's code: the first frame outside the gravpy package.

A fixed ``stacklevel`` counts frames, and the count differs by route: :func:`gravpy.sweep`
called by the user runs inside the :func:`~gravpy._engine.arguments.checked` wrapper, and
called by :func:`gravpy.convergence_study` it is two more frames down. Walking out of the
package finds the caller on every route. (Python 3.12's ``skip_file_prefixes`` does this,
but gravpy supports 3.9.)
"""

from __future__ import annotations

import os
import sys
import warnings
from pathlib import Path

__all__ = ["NumericalAccuracyWarning", "warn_at_caller"]


class NumericalAccuracyWarning(UserWarning):
    """A result whose numerical error bar exceeds the relative threshold
    (:data:`gravpy._engine.accuracy.RELATIVE_WARNING`, or ``tolerance`` of the opt-in full
    estimate), or has no bound at all."""

#: The gravpy package folder, spelt as the code objects of its modules spell it.
_PACKAGE = str(Path(__file__).resolve().parent.parent) + os.sep


def _in_package(filename: str) -> bool:
    return os.path.realpath(filename).startswith(_PACKAGE)


def warn_at_caller(message: str, category: type[Warning]) -> None:
    """``warnings.warn(message, category)`` attributed to the first frame outside gravpy.

    Parameters
    ----------
    message : str
        The warning's text.
    category : type of Warning
        Its class.
    """
    level = 1
    frame = sys._getframe(0)
    # Every frame from here out of the package; the outermost one if all are in it (the CLI).
    while frame.f_back is not None and _in_package(frame.f_code.co_filename):
        frame = frame.f_back
        level += 1
    warnings.warn(message, category, stacklevel=level)
