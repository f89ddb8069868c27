"""One module per figure; each has ``draw(summary) -> matplotlib Figure``.

Figures read only summaries (summaries.py) or study outputs and compute
nothing of substance: restyling one never reruns a simulation or a fit.
Which figures there are, and what each reads, is in registry.py.
"""

from __future__ import annotations

import importlib

from .registry import FIGURES

NAMES = tuple(FIGURES)


def draw(name: str, summary):
    if name not in NAMES:
        raise KeyError(f"unknown figure {name!r} (known: {', '.join(NAMES)})")
    return importlib.import_module(f"{__name__}.{name}").draw(summary)
