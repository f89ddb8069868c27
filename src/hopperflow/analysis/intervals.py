"""Exit intervals and counts: Delta t, log-binned PDFs, CCDFs, windowed counts."""

from __future__ import annotations

import math

import numpy as np
from scipy import stats

WINDOW_MEAN_COUNT = 10  # the paper's Fig. ava (g-i): windows holding 10 exits on average


def intervals(exit_times) -> np.ndarray:
    """Delta t between successive exits (times sorted first)."""
    return np.diff(np.sort(np.asarray(exit_times, float)))


def log_binned_pdf(x, bins_per_decade: int = 5):
    """Normalised PDF on logarithmic bins: (bin centres, density, counts).

    Zeros (simultaneous exits) cannot sit on a log axis and are left out;
    the density is normalised by the count of positive samples.
    """
    x = np.asarray(x, float)
    x = x[x > 0]
    if x.size == 0:
        return np.zeros(0), np.zeros(0), np.zeros(0, int)
    lo, hi = math.floor(math.log10(x.min())), math.ceil(math.log10(x.max()) + 1e-12)
    edges = np.logspace(lo, hi, int((hi - lo) * bins_per_decade) + 1)
    counts, _ = np.histogram(x, edges)
    centres = np.sqrt(edges[:-1] * edges[1:])
    dens = counts / (x.size * np.diff(edges))
    keep = counts > 0
    return centres[keep], dens[keep], counts[keep]


def ccdf(x):
    """(sorted x, P(X >= x)) for the complementary cumulative distribution."""
    x = np.sort(np.asarray(x, float))
    return x, 1.0 - np.arange(x.size) / x.size


def cumulative_exits(exit_times):
    """(sorted times, 1..n): droplets out versus time."""
    t = np.sort(np.asarray(exit_times, float))
    return t, np.arange(1, t.size + 1)


def windowed_counts(exit_times, mean_count: float = WINDOW_MEAN_COUNT):
    """Exits per window, the window chosen so the mean count is ``mean_count``.

    Returns (window length, counts, skewness of the counts).  The window is
    mean_count / (measured rate) over the span of the exits; the last
    partial window is dropped.
    """
    t = np.sort(np.asarray(exit_times, float))
    if t.size < 2 * mean_count:
        raise ValueError(f"{t.size} exits are too few for windows of {mean_count} on average")
    span = t[-1] - t[0]
    window = mean_count * span / (t.size - 1)
    nwin = int(span // window)
    counts, _ = np.histogram(t, t[0] + window * np.arange(nwin + 1))
    return window, counts, float(stats.skew(counts)) if counts.std() > 0 else 0.0
