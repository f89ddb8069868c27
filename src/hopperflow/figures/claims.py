"""The claims ledger on one page: each claim's band, interval, estimate and verdict (``hopperflow claims``).

Not a registry figure: it is drawn from the evaluated claims
(analysis.claims), which ``hopperflow claims`` reads from the stored
summaries, beside the ledger's CSV and Markdown.
"""

from __future__ import annotations

import math

from .common import plt

VERDICT_COLOURS = {"agrees": "tab:green", "disagrees": "tab:red", "unresolved": "0.45"}
ROW_INCHES = 0.32


def _view(c) -> tuple[float, float]:
    """The x range of one row: its interval, estimate and the finite ends of its band, padded."""
    if c.quantity.startswith("rho("):  # a rank correlation
        return -1.05, 1.05
    pts = [v for v in (c.ci_low, c.ci_high, c.measured.value, c.band.low, c.band.high) if math.isfinite(v)]
    if not pts:
        return 0.0, 1.0
    lo, hi = min(pts), max(pts)
    pad = 0.15 * (hi - lo) if hi > lo else max(abs(lo) * 0.2, 0.5)
    return lo - pad, hi + pad


def _short(text: str, width: int = 40) -> str:
    return text if len(text) <= width else text[: width - 1] + "…"


def draw(claims):
    n = max(len(claims), 1)
    fig = plt.figure(figsize=(8.27, 0.9 + ROW_INCHES * n))
    top, height = 1.0 - 0.45 / fig.get_figheight(), ROW_INCHES / fig.get_figheight()
    fig.text(0.01, 1.0 - 0.2 / fig.get_figheight(), "Claims of the paper: band where a claim agrees (green), "
             "interval over runs (black), estimate (dot)", fontsize=8, va="center")
    for k, c in enumerate(claims):
        ax = fig.add_axes((0.36, top - (k + 1) * height + 0.15 * height, 0.42, 0.7 * height))
        lo, hi = _view(c)
        ax.axvspan(max(c.band.low, lo), min(c.band.high, hi), color="tab:green", alpha=0.2, lw=0)
        if not math.isnan(c.ci_low):  # an end at +-inf runs to the edge
            ax.plot([max(c.ci_low, lo), min(c.ci_high, hi)], [0, 0], "-", color="k", lw=1.5)
        if math.isfinite(c.measured.value):
            ax.plot([c.measured.value], [0], "o", color="k", ms=3)
        ax.set_xlim(lo, hi)
        ax.set_ylim(-1, 1)
        ax.set_yticks([])
        ax.tick_params(axis="x", labelsize=5, length=2, pad=1)
        for side in ("top", "right", "left"):
            ax.spines[side].set_visible(False)
        y = top - (k + 0.5) * height
        fig.text(0.01, y, c.claim_id, fontsize=6, va="center")
        fig.text(0.10, y, c.figure[:20], fontsize=5.5, va="center")
        fig.text(0.19, y, _short(c.quantity), fontsize=5, va="center", color="0.3")
        fig.text(0.80, y, f"{c.verdict} (n = {c.measured.n})", fontsize=6, va="center",
                 color=VERDICT_COLOURS.get(c.verdict, "k"))
    return fig

