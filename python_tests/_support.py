"""Helpers shared by the test modules (imported as ``_support``)."""

from __future__ import annotations

import numpy as np

from gravpy import AxisRule, Resolution, SweepResult

#: The issue's example setup file (one bar, stiffness given, no measured resonance).
EXAMPLE_TOML = """\
[detector]
length = 1.0
width = 8.49e-3
height = 16.97e-3
mass = 0.6477
bending_stiffness = 92.924
quality_factor = 44819

[[bars]]
length = 0.49986
width = 10.06e-3
height = 10.06e-3
mass = 0.9708
x = 0.1
"""

#: Distances used by the paper-number tests (Sec. 3 uses 296 mm).
PAPER_D0 = (0.296, 0.3, 0.6)


#: A coarse resolution for property tests: ~0.2 ms a sweep, a few % from converged.
COARSE = Resolution.default().replace(
    angles=16,
    bar_length=AxisRule(2, 3),
    bar_width=AxisRule(1, 2),
    bar_height=AxisRule(1, 2),
    detector_length=AxisRule(4, 3),
    detector_width=AxisRule(1, 2),
    detector_height=AxisRule(1, 2),
)


def by_config(result: SweepResult) -> dict[str, np.ndarray]:
    """Coefficient arrays (harmonic, distance) keyed by configuration name."""
    return {c: result.coefficient[i] for i, c in enumerate(result.configs)}


def curve_fit_exponent(x: np.ndarray, y: np.ndarray) -> float:
    """The oracle of the power-law fit: scipy's curve_fit of y = g x^-a, started from the
    log-log solution and converged tightly, in units scaled to O(1)."""
    from scipy.optimize import curve_fit

    x_ref, y_ref = float(np.median(x)), float(np.median(y))
    slope, intercept = np.polyfit(np.log(x / x_ref), np.log(y / y_ref), 1)

    def model(t: np.ndarray, g: float, a: float) -> np.ndarray:
        return np.asarray(g * t ** (-a))

    (_, a), _ = curve_fit(model, x / x_ref, y / y_ref, p0=[float(np.exp(intercept)), float(-slope)], xtol=1e-15, ftol=1e-15, gtol=1e-15)
    return float(a)



def refined_exponent(x: np.ndarray, y: np.ndarray, start: float) -> float:
    """An independent, more precise reference for the power-law fit: Newton's method on the
    full two-parameter sum of squares sum (y - g x^-a)^2 (analytic gradient and Hessian) in
    extended precision (np.longdouble), from ``start``."""
    t = np.asarray(x, dtype=np.longdouble) / np.longdouble(float(np.median(x)))
    v = np.asarray(y, dtype=np.longdouble) / np.longdouble(float(np.median(y)))
    log_t = np.log(t)
    a = np.longdouble(start)
    u = t ** (-a)
    g = np.dot(v, u) / np.dot(u, u)
    for _ in range(50):
        u = t ** (-a)
        r = v - g * u
        grad = np.array([-2 * np.sum(r * u), 2 * g * np.sum(r * log_t * u)])
        h_gg = 2 * np.sum(u * u)
        h_ga = -2 * g * np.sum(log_t * u * u) + 2 * np.sum(r * log_t * u)
        h_aa = 2 * g * g * np.sum(log_t**2 * u * u) - 2 * g * np.sum(r * log_t**2 * u)
        det = h_gg * h_aa - h_ga * h_ga
        dg = (h_aa * grad[0] - h_ga * grad[1]) / det
        da = (h_gg * grad[1] - h_ga * grad[0]) / det
        g, a = g - dg, a - da
        if abs(da) < 1e-17 * max(1.0, abs(float(a))):
            break
    return float(a)


def forced_in_worker(_chunk: object) -> bool:
    """Whether a chunk runs inside a ``forcing`` block (top level: a spawned worker imports
    it from here, as map_chunks' function)."""
    from gravpy._engine.limits import forced

    return forced()


def warn_in_worker(message: str) -> str:
    """Warn with ``message`` twice (one warning travels once), then return it (a chunk's
    function for map_chunks)."""
    import warnings

    for _ in range(2):
        warnings.warn(message, UserWarning)
    return message


class UnpicklableWarning(UserWarning):
    """A warning whose state does not pickle (it carries a lambda)."""

    def __init__(self, text: str) -> None:
        super().__init__(text)
        self.callback = lambda: text


def warn_unpicklably(message: str) -> str:
    """Warn with an :class:`UnpicklableWarning`, then return ``message``."""
    import warnings

    warnings.warn(UnpicklableWarning(message))
    return message
