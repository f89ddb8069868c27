"""The fit report of one experiment: what ``hopperflow fit`` prints, versioned and described by a JSON Schema.

``fit_report(exit_times, ...)`` returns a dict ready for ``json.dumps``
(``allow_nan=False`` holds: non-finite numbers are None); its keys, their
types, meanings and units are in ``fit.schema.json`` beside this module
(``fit_schema()`` loads it) and summarised in docs/analysis.md.
``SCHEMA_VERSION`` goes up whenever a key is added, removed or changes
meaning.
"""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from importlib import resources

import numpy as np

from .intervals import intervals
from .resampling import Progress
from .tails import MAX_CANDIDATES, check_fit_options, fit_intervals

SCHEMA_VERSION = 1
ABOUT_KEYS = ("file", "id", "source", "time_units", "flux", "phi")  # the input's description, from the caller
FIT_KEYS = ("n", "alpha", "alpha_err", "xmin", "n_tail", "ks", "exponential", "truncated_power_law", "pl_vs_exp",
            "pl_vs_exp_broad", "pl_vs_truncated", "alpha_boot_std", "alpha_boot_lo", "alpha_boot_hi", "xmin_boot_std",
            "boot_count", "gof_p", "gof_count", "class", "reason")  # fit_intervals' keys, in the report's order
# the value of a key fit_intervals leaves out (a part not computed): every key is always in the report
_NOT_COMPUTED = {"boot_count": 0, "gof_count": 0}


def json_ready(v):
    """v with numpy scalars and arrays as Python values and every non-finite float as None."""
    if isinstance(v, dict):
        return {str(k): json_ready(x) for k, x in v.items()}
    if isinstance(v, list | tuple | np.ndarray):
        return [json_ready(x) for x in v]
    if isinstance(v, np.generic):
        v = v.item()
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def fit_report(exit_times, *, bootstrap: int = 100, gof: int = 100, max_candidates: int = MAX_CANDIDATES,
               seed: int = 0, progress: Progress | None = None, about: dict | None = None,
               exit_intervals=None) -> dict:
    """Every fit of the intervals between the exit times (or of ``exit_intervals`` where given: a run's own,
    observables.exit_intervals), as the schema's JSON-ready dict.

    bootstrap, gof, max_candidates, seed: as ``hopperflow fit``'s options
    (ConfigError, naming the option, when out of range); progress(stage,
    done, total): called after each resample (``progress_bars`` draws it);
    about: the input's description, keys from ``ABOUT_KEYS``.
    """
    check_fit_options(bootstrap, gof, max_candidates, seed)
    about = dict(about or {})
    extra = sorted(set(about) - set(ABOUT_KEYS))
    if extra:
        raise ValueError(f"about: unknown keys {extra}; allowed: {', '.join(ABOUT_KEYS)}")
    t = np.asarray(exit_times, float)
    dt = intervals(t) if exit_intervals is None else np.asarray(exit_intervals, float)
    res = fit_intervals(dt, rng=np.random.default_rng(seed), bootstrap=bootstrap, gof=gof,
                        max_candidates=max_candidates, progress=progress)
    if set(res) - set(FIT_KEYS):  # a new key must go into the schema (and SCHEMA_VERSION up) first
        raise AssertionError(f"fit_intervals keys not in the report: {sorted(set(res) - set(FIT_KEYS))}")
    settings = {"bootstrap": bootstrap, "gof": gof, "max_candidates": max_candidates, "seed": seed}
    out = {"schema_version": SCHEMA_VERSION, **about, "n_exits": int(t.size), "settings": settings,
           **{k: res.get(k, _NOT_COMPUTED.get(k)) for k in FIT_KEYS}}
    return json_ready(out)


def fit_schema() -> dict:
    """The JSON Schema of ``fit_report``'s dict (fit.schema.json)."""
    return json.loads(resources.files(__package__).joinpath("fit.schema.json").read_text(encoding="utf-8"))


@contextmanager
def progress_bars(file=None, disable: bool = False) -> Iterator[Progress]:
    """A ``progress`` callback drawing one tqdm bar per stage (bootstrap, gof) on stderr; closed on exit."""
    from tqdm import tqdm

    bars = {}

    def progress(stage: str, done: int, total: int) -> None:
        if stage not in bars:
            bars[stage] = tqdm(total=total, desc=stage, unit="resample", file=file or sys.stderr, disable=disable)
        bars[stage].update(done - bars[stage].n)

    try:
        yield progress
    finally:
        for bar in bars.values():
            bar.close()
