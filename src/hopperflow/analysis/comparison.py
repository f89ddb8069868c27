"""Comparing candidates against a reference: the Pareto front, the noise test, a run-permutation test.

Shared by the speed/accuracy study (studies/accuracy.py), which computes
the comparison, and its figure (figures/accuracy.py), which draws it; they
need no engine.
"""

from __future__ import annotations

import itertools
import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import xarray as xr

# the statistical observables of a study's runs (analysis.observables.point_estimate), in table order
OBSERVABLES = ("mean_g", "flux", "alpha", "p_clog")


def pareto_front(cost, err) -> np.ndarray:
    """Indices of the candidates no other beats in both cost and error, by increasing cost."""
    cost, err = np.asarray(cost, float), np.asarray(err, float)
    ok = np.isfinite(cost) & np.isfinite(err)
    idx = [i for i in np.argsort(cost) if ok[i]]
    front, best = [], math.inf
    for i in idx:
        if err[i] < best:
            front.append(i)
            best = err[i]
    return np.array(front, int)


def within_noise(ds: xr.Dataset, scene: str, name: str) -> bool:
    """Every statistical observable of the candidate within twice the combined standard error; one with a
    difference but no standard error (a pooled alpha needs ensemble.MIN_RUNS_BOOTSTRAP runs) is not shown
    within noise."""
    sub = ds.sel({"scene": scene, "stat_candidate": name})
    for o in OBSERVABLES:
        e, n = float(sub[f"{o}_error"]), float(sub[f"{o}_noise"])
        if math.isfinite(e) and e > 0 and (not math.isfinite(n) or e > 2.0 * n):
            return False
    return True


def ks_distance(a, b) -> float:
    """The two-sample Kolmogorov-Smirnov statistic sup |F_a - F_b| (scipy's ks_2samp statistic,
    without its p-value: for samples under 10^4 that is an exact computation far costlier than
    the statistic, and the permutation test needs thousands of statistics)."""
    a = np.sort(np.asarray(a, float))
    b = np.sort(np.asarray(b, float))
    x = np.concatenate([a, b])
    return float(np.abs(np.searchsorted(a, x, side="right") / a.size
                        - np.searchsorted(b, x, side="right") / b.size).max())


def two_sample_p(runs_a, runs_b, max_splits: int = 20000) -> float:
    """p-value that two candidates' samples (one array per seed) come from one distribution.

    The statistic is the Kolmogorov-Smirnov distance between the pooled
    samples; its null distribution comes from permuting whole runs between
    the two sides (every split of the seeds' runs into two groups of the
    original sizes).  Samples within a run are correlated (g drifts slowly,
    avalanches cluster), which makes the textbook KS p-value far too small;
    runs with different seeds are independent, so permuting runs is exact.
    With k + k runs the smallest p possible is 1/C(2k, k).  Beyond
    ``max_splits`` splits (C(16, 8) = 12870 is enumerated; C(32, 16) is 6e8)
    a fixed-seed random sample of ``max_splits`` splits stands in for them,
    with p = (hits + 1)/(draws + 1), so the result stays reproducible and
    never 0.  NaN when either side has fewer than 5 samples.
    """
    runs_a = [np.asarray(x, float) for x in runs_a]
    runs_b = [np.asarray(x, float) for x in runs_b]
    if sum(x.size for x in runs_a) < 5 or sum(x.size for x in runs_b) < 5:
        return math.nan
    every = runs_a + runs_b
    obs = ks_distance(np.concatenate(runs_a), np.concatenate(runs_b))
    n, k = len(every), len(runs_a)
    sampled = math.comb(n, k) > max_splits
    if sampled:
        rng = np.random.default_rng(0)
        splits = (rng.permutation(n)[:k] for _ in range(max_splits))
    else:
        splits = itertools.combinations(range(n), k)
    hits = total = 0
    for left in splits:
        inside = set(int(i) for i in left)
        a = np.concatenate([every[i] for i in inside])  # order is irrelevant: the distance sorts
        b = np.concatenate([every[i] for i in range(n) if i not in inside])
        if a.size and b.size:
            total += 1
            hits += ks_distance(a, b) >= obs - 1e-12
    return (hits + 1) / (total + 1) if sampled else hits / total


def scene_scores(table: xr.Dataset, scene: str) -> list[dict]:
    """Each candidate of the per-scene fidelity table (studies/scenes.py) at one scene: its CPU relative to
    the full model, its worst |difference| over margin (either end of the interval, so that a wide interval
    scores badly), whether it passes everything, the observables it fails (probe: observable), and how many
    of its rows the study could not resolve (passed there means no difference detected)."""
    rows = table.scene.values == scene
    out = []
    for model in dict.fromkeys(str(m) for m in table.model.values[rows]):
        sel = np.nonzero(rows & (table.model.values == model))[0]
        far = np.maximum(np.abs(table.ci_low.values[sel]), np.abs(table.ci_high.values[sel]))
        with np.errstate(invalid="ignore", divide="ignore"):
            ratio = far / table.margin.values[sel]
        fails = [f"{table.probe.values[i]}: {table.observable.values[i]}" for i in sel
                 if not int(table.passes.values[i])]
        weak = int(sum(1 for i in sel if not int(table.resolvable.values[i]))) if "resolvable" in table else 0
        out.append({"model": model, "cost_ratio": float(table.cost_ratio.values[sel[0]]),
                    "worst": float(np.nanmax(ratio)) if np.isfinite(ratio).any() else math.nan,
                    "passes": not fails, "fails": fails, "unresolvable": weak, "rows": int(sel.size)})
    return out
