"""g against normalised time r t for several rates (the paper's Fig. gravtime): the first seed's run drawn, the
largest g of every seed's run in the legend (the spread over seeds)."""

from .common import np, plt


def draw(s):
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    for k, r in enumerate(s.rate.values):
        rt, g = s.rt.values[k], s.g.values[k]
        ok = np.isfinite(rt)
        label = f"r = {r:g}"
        if "g_max_per_seed" in s:
            per = s.g_max_per_seed.values[k]
            per = per[np.isfinite(per)]
            if per.size >= 2:
                label += f", max g over {per.size} seeds {per.mean():.3g} ± {per.std(ddof=1):.2g}"
        ax.plot(rt[ok], g[ok], lw=0.8, label=label)
    ax.set_xlabel("normalised time  r t")
    ax.set_ylabel("g")
    ax.set_yscale("log")
    ax.set_title(f"w/d = {s.attrs['exit_width_d']:g}, s = {s.attrs['stiffness']:g}", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig
