"""Droplet radii: a Gaussian of relative width ``polydispersity``, truncated.

Convention (docs/model.md, "Units and droplets"): radii ~ Normal(mean, (p mean)^2) truncated at +-3
sigma (values outside are redrawn, so there are no atoms at the cut), and the
initial sample is rescaled so its mean is exactly ``mean``.  Replacement
droplets are single fresh draws from the same truncated Gaussian.
"""

from __future__ import annotations

import math

import numpy as np

CUT_SIGMAS = 3.0  # truncation of the Gaussian, in standard deviations


def draw_radii(rng: np.random.Generator, n: int, mean: float, polydispersity: float) -> np.ndarray:
    """``n`` fresh radii from the truncated Gaussian (no rescaling)."""
    sigma = polydispersity * mean
    out = np.empty(n)
    filled = 0
    while filled < n:
        x = rng.normal(mean, sigma, size=n - filled) if sigma > 0 else np.full(n - filled, mean)
        x = x[np.abs(x - mean) <= CUT_SIGMAS * sigma]
        out[filled : filled + x.size] = x
        filled += x.size
    return out


def initial_radii(rng: np.random.Generator, n: int, mean: float, polydispersity: float) -> np.ndarray:
    """The starting population: truncated Gaussian rescaled to sample mean ``mean``."""
    r = draw_radii(rng, n, mean, polydispersity)
    return r * (mean / r.mean())


def mean_square_radius(mean: float, polydispersity: float) -> float:
    """<R^2> of the truncated Gaussian: mean^2 + its variance.

    For a Gaussian truncated symmetrically at +-c sigma the variance is
    sigma^2 (1 - 2 c phi(c) / (2 Phi(c) - 1)).
    """
    sigma = polydispersity * mean
    c = CUT_SIGMAS
    phi = math.exp(-0.5 * c * c) / math.sqrt(2 * math.pi)
    mass = math.erf(c / math.sqrt(2))
    return mean * mean + sigma * sigma * (1.0 - 2.0 * c * phi / mass)


def smallest_radius(mean: float, polydispersity: float) -> float:
    """The smallest radius the distribution can produce (before rescaling)."""
    return mean * (1.0 - CUT_SIGMAS * polydispersity)
