"""The mean arch size at a clog against w/d, each g, with its 95% interval over runs."""

from .clogsurvival import g_colours
from .common import np, plt


def draw(s):
    fig, ax = plt.subplots(figsize=(5.0, 3.8))
    for c, g in zip(g_colours(s.g.size), s.g.values):
        d = s.sel(g=g)
        w, m = d.exit_width.values, d.arch_size.values
        lo, hi = d.arch_size_ci_low.values, d.arch_size_ci_high.values
        ok = np.isfinite(m)
        bars = ok & np.isfinite(lo) & np.isfinite(hi)
        ax.errorbar(w[bars], m[bars], yerr=[(m - lo)[bars], (hi - m)[bars]], fmt="none", ecolor=c, capsize=2)
        ax.plot(w[ok], m[ok], "s-", color=c, mfc="none", lw=0.8, label=f"g = {g:g}")
    ax.set_xlabel("exit width w/d")
    ax.set_ylabel("droplets in the clog's arch, mean")
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig
