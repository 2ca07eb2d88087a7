"""The sampling and the statistics of the QMC uncertainty (:mod:`gravpy.analysis.uncertainty`):
scrambled Sobol points as normal deviates, and first-order variance shares by linear
regression."""

from __future__ import annotations

import numpy as np

from .._engine.arrays import FloatArray

__all__ = ["sobol_deviates", "linear_shares"]


def sobol_deviates(dimensions: int, samples: int, seed: int) -> FloatArray:
    """Scrambled Sobol points mapped to standard normal deviates (sample, dimension)."""
    from scipy.stats import norm, qmc

    try:
        engine = qmc.Sobol(d=dimensions, scramble=True, rng=np.random.default_rng(seed))
    except TypeError:  # scipy < 1.15 calls it seed
        engine = qmc.Sobol(d=dimensions, scramble=True, seed=np.random.default_rng(seed))
    u = engine.random_base2(int(np.log2(samples)))
    # Scrambled points are never exactly 0 or 1; clip anyway so ppf stays finite.
    tiny = np.finfo(np.float64).eps
    return np.asarray(norm.ppf(np.clip(u, tiny, 1.0 - tiny)), dtype=np.float64)


def linear_shares(x: FloatArray, y: FloatArray) -> tuple[FloatArray, FloatArray]:
    """First-order shares by linear regression of y (sample, outputs) on x (sample, inputs):
    beta_i^2 var(x_i) / var(y), and the regression's R^2."""
    xc = x - x.mean(axis=0)
    yc = y - y.mean(axis=0)
    beta, *_ = np.linalg.lstsq(xc, yc, rcond=None)
    var_y = np.var(yc, axis=0)
    safe = np.where(var_y > 0, var_y, 1.0)
    shares = beta**2 * np.var(xc, axis=0)[:, None] / safe
    residual = np.var(yc - xc @ beta, axis=0)
    r2 = np.where(var_y > 0, 1.0 - residual / safe, 1.0)
    shares = np.where(var_y > 0, shares, 0.0)
    return np.asarray(shares), np.asarray(r2)
