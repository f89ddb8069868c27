"""Shared drawing helpers: the hopper outline, markers, saving with provenance."""

from __future__ import annotations

import math
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402
from matplotlib.ticker import FuncFormatter, LogFormatterSciNotation, LogLocator, NullFormatter  # noqa: E402

from ..provenance import provenance  # noqa: E402

MARKERS = {1.4: "o", 2.0: "^"}  # the paper's symbols: circles w/d 1.4, triangles w/d 2.0
COLOURS = {1.4: "tab:red", 2.0: "tab:blue"}


def marker(w):
    return MARKERS.get(round(float(w), 6), "s")


def colour(w):
    return COLOURS.get(round(float(w), 6), "tab:green")


def draw_hopper(ax, attrs, back: float, lw=1.5):
    """Walls from x = back to the exit corners, and the outlet, from a summary's geometry attributes.

    Outlet walls are drawn as walls; an outlet without walls as a dotted line where droplets are removed.
    """
    hw, hch, xm = attrs["half_exit"], attrs["half_channel"], attrs["x_meet"]
    end = float(attrs.get("outlet_end", 0.0))
    walls = bool(int(attrs.get("outlet_walls", 0)))
    for s in (1, -1):
        xs, ys = [back, xm, 0.0], [s * hch, s * hch, s * hw]
        if walls:
            xs.append(end)
            ys.append(s * hw)
        ax.plot(xs, ys, color="k", lw=lw, solid_capstyle="round")
    if end > 0:
        ax.plot([end, end], [-hw, hw], color="0.5", lw=0.6, ls=":")


def draw_disks(ax, x, y, r, colours, **kw):
    patches = [Circle((a, b), c) for a, b, c in zip(x, y, r)]
    pc = PatchCollection(patches, facecolors=colours, edgecolors="k", linewidths=0.3, **kw)
    ax.add_collection(pc)
    return pc


def tidy_log_ticks(ax) -> None:
    """Log axes whose tick labels cannot overlap: labels at decades when the axis spans two or more, at 1, 2
    and 5 times a decade when it spans less, at every mantissa when less than one decade shows (plain numbers,
    which stay short); never on minor ticks (matplotlib labels those on short axes, and they collide)."""
    for axis, lim in ((ax.xaxis, ax.get_xlim()), (ax.yaxis, ax.get_ylim())):
        lo, hi = sorted(lim)
        if axis.get_scale() != "log" or not lo > 0:
            continue
        span = math.log10(hi / lo)
        axis.set_minor_formatter(NullFormatter())
        if span >= 2:
            axis.set_major_locator(LogLocator(base=10, numticks=12))
            axis.set_major_formatter(LogFormatterSciNotation())
            continue
        subs = (1.0, 2.0, 5.0) if span >= 0.8 else (1.0, 2.0, 3.0, 5.0) if span >= 0.4 else tuple(range(1, 10))
        axis.set_major_locator(LogLocator(base=10, subs=subs, numticks=30))
        axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:.3g}"))


def save(fig, path) -> list[Path]:
    """Write ``path`` (PDF) and the PNG beside it, atomically, with provenance metadata (log axes tidied)."""
    for ax in fig.axes:
        tidy_log_ticks(ax)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    prov = provenance()
    note = f"hopperflow {prov['hopperflow_version']} ({prov['git_commit']})"
    fig.text(0.995, 0.003, note, ha="right", va="bottom", fontsize=4, color="0.6")
    out = []
    for p, fmt, meta in ((path.with_suffix(".pdf"), "pdf", {"Creator": note}),
                         (path.with_suffix(".png"), "png", {"Software": note})):
        tmp = p.with_name(f".{p.name}.tmp")
        fig.savefig(tmp, format=fmt, metadata=meta, dpi=200)
        os.replace(tmp, p)
        out.append(p)
    plt.close(fig)
    return out


__all__ = ["plt", "np", "marker", "colour", "draw_hopper", "draw_disks", "save"]
