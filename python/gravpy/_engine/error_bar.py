"""The warning side of the numerical error bar every sweep reports by default
(docs/design.md, "Error model").

The bar itself is gravkernel's (``gravkernel::ErrorBar``: round-off, the angular aliasing
tail, two embedded lower-order quadrature rules, and no bound where a point body passes the
detector nearer than half its node spacing), computed inside the extension's sweep. This
module holds the thresholds the Python guard applies to it, the harmonic content it is judged
against, and the warning for values without a bound.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import _gravpy
from .arrays import FloatArray
from .accuracy import NOISE_CONTENT, RELATIVE_WARNING, unresolved_warning
from .caller_warnings import NumericalAccuracyWarning, warn_at_caller
from .resolution import Resolution

__all__ = ["NOISE_CONTENT", "RELATIVE_WARNING", "harmonic_content", "unresolved", "warn_unresolved"]

def _turning(name: str) -> list[bool]:
    """Which rotors of configuration ``name`` turn (an "off" rotor adds nothing for n >= 1)."""
    return [part.upper() != "OFF" for part in name.split("-")]


def unresolved(setup: dict[str, Any], distances: FloatArray, resolution: Resolution,
               names: list[str], harmonics: list[int]) -> tuple[Any, FloatArray, float]:
    """Where a turning point body passes the detector closer than half its node spacing
    (gravkernel's ``UNRESOLVED_CLEARANCE``): a (configuration, harmonic, distance) mask, the
    clearance behind each entry (m; of the closest turning point body, inf where none turns),
    and the spacing (m).

    The clearance is the kernel's: the gap between the body's swept volume and the
    detector's box over a full turn (below, beside, above or beyond an end). Over 576 random
    coarse cases of ``python_tests/test_error_bar.py`` (six seeds) the mask takes 17 %, every
    one at least 26 % off a twofold finer run (the median 140 %), and the finite bars of the
    others cover their error in 98.7 % (97.3 % in the worst seed). Before it, 4.5 % of all
    cases had a finite bar below the error, by up to 100x, most of them such bodies.
    """
    d = np.asarray(distances, dtype=np.float64).tolist()
    mask, clearance, spacing = _gravpy.unresolved(setup, d, resolution.to_dict(), names, harmonics)
    return mask, clearance, spacing


def warn_unresolved(setup: dict[str, Any], distances: FloatArray, resolution: Resolution,
                    names: list[str], harmonics: list[int]) -> None:
    """The warning of :func:`unresolved`'s entries (no error bound), once for all of them."""
    mask, clearance, spacing = unresolved(setup, distances, resolution, names, harmonics)
    if not np.any(mask):
        return
    i, j, k = (int(x) for x in np.unravel_index(int(np.argmax(mask)), mask.shape))
    warn_at_caller(
        unresolved_warning(names[i], harmonics[j], float(distances[k]), int(np.sum(mask)),
                           int(mask.size), float(clearance[i, j, k]), spacing),
        NumericalAccuracyWarning,
    )


def _gamma_scale(gamma: Any, coefficient: Any) -> float:
    """2 / (G m*): Gamma = 2 c_n / (G m*) is one constant times c_n (paper Eq. 2)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        ratios = np.abs(gamma) / np.abs(coefficient)
    finite = ratios[np.isfinite(ratios)]
    return float(finite.max()) if finite.size else 0.0


def harmonic_content(gamma: Any, coefficient: Any, bar_coefficients: Any,
                     names: list[str]) -> FloatArray:
    """The harmonic content the error bar is judged against, per (configuration, harmonic,
    distance): 2 / (G m*) times the sum over the turning rotors of their largest harmonic
    n >= 1 (a harmonic zero by symmetry is known to be zero within the bar; a far-field one
    whose content is itself below the round-off is noise)."""
    gamma = np.asarray(gamma)
    scale = _gamma_scale(gamma, np.asarray(coefficient))
    largest = np.abs(np.asarray(bar_coefficients))[:, :, 1:].max(axis=2, initial=0.0)
    content = np.zeros(gamma.shape)
    for i, name in enumerate(names):
        content[i] = 2.0 * scale * (largest @ np.asarray(_turning(name), dtype=np.float64))[None, :]
    return content
