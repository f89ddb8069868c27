"""One module per figure; each has ``draw(summary) -> matplotlib Figure``.

Figures read only summaries (summaries.py) and compute nothing of
substance: restyling one never reruns a simulation or a fit.
"""

from __future__ import annotations

import importlib

NAMES = ("chamber", "simpic", "intervala", "gravtime", "simpdf", "gravity", "alpha",
         "ava", "intervalhist", "phase", "intervalfitting", "stability", "accuracy")


def draw(name: str, summary):
    if name not in NAMES:
        raise KeyError(f"unknown figure {name!r} (known: {', '.join(NAMES)})")
    return importlib.import_module(f"{__name__}.{name}").draw(summary)
