"""<s> against w/d at each g with its 95% interval, and the laws fitted by likelihood on the clogs."""

from .clogsurvival import g_colours
from .common import np, plt

STYLES = {"thomas_durian": ("-", "Thomas–Durian"), "thomas_durian_a2": (":", "Thomas–Durian, a = 2"),
          "critical": ("--", "critical w_c")}


def draw(s):
    fig, ax = plt.subplots(figsize=(5.4, 4.0))
    named = set()  # each law named in the legend once, at the first g it was fitted at
    for c, g in zip(g_colours(s.g.size), s.g.values):
        d = s.sel(g=g)
        w, m = d.exit_width.values, d.mean_avalanche.values
        lo, hi = d.mean_avalanche_ci_low.values, d.mean_avalanche_ci_high.values
        ok = np.isfinite(m) & (m > 0)
        bars = np.isfinite(lo) & np.isfinite(hi) & ok
        ax.errorbar(w[bars], m[bars], yerr=[np.clip(m - lo, 0, None)[bars], np.clip(hi - m, 0, None)[bars]],
                    fmt="none", ecolor=c, capsize=2, lw=0.8)
        ax.plot(w[ok], m[ok], "o", color=c, mfc="none", label=f"g = {g:g}")
        for law, (ls, name) in STYLES.items():
            y = d.law_mean_avalanche.sel(law=law).values
            okl = np.isfinite(y)
            if okl.any():
                ax.plot(d.width_fine.values[okl], y[okl], ls, color=c, lw=0.9,
                        label=None if law in named else name)
                named.add(law)
    ax.set_yscale("log")
    ax.set_xlabel("exit width w/d")
    ax.set_ylabel("mean avalanche size ⟨s⟩ (droplets)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig
