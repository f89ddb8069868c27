"""g against normalised time r t for several rates (the paper's Fig. gravtime)."""

from .common import np, plt


def draw(s):
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    for k, r in enumerate(s.rate.values):
        rt, g = s.rt.values[k], s.g.values[k]
        ok = np.isfinite(rt)
        ax.plot(rt[ok], g[ok], lw=0.8, label=f"r = {r:g}")
    ax.set_xlabel("normalised time  r t")
    ax.set_ylabel("g")
    ax.set_yscale("log")
    ax.set_title(f"w/d = {s.attrs['exit_width_d']:g}, s = {s.attrs['stiffness']:g}", fontsize=9)
    ax.legend(fontsize=8)
    return fig
