"""Kaplan-Meier survival P(S >= s) of the avalanche sizes on log-linear axes, one panel per g, each w/d a line."""

from .common import np, plt


def g_colours(n):
    return plt.cm.viridis(np.linspace(0.0, 0.85, max(n, 1)))


def draw(s):
    gs = s.g.values
    fig, axes = plt.subplots(1, len(gs), figsize=(3.0 * len(gs) + 0.6, 3.4), sharey=True, squeeze=False)
    sizes = s.avalanche_size.values
    for ax, g in zip(axes[0], gs):
        d = s.sel(g=g)
        colours = plt.cm.plasma(np.linspace(0.0, 0.85, d.exit_width.size))
        for c, w in zip(colours, d.exit_width.values):
            y = d.avalanche_survival.sel(exit_width=w).values
            ok = np.isfinite(y) & (y > 0)
            if ok.any():
                form = str(d.tail_form.sel(exit_width=w).values)
                ax.step(sizes[ok], y[ok], where="post", color=c, lw=1.0, label=f"w/d = {w:g} ({form})")
        ax.set_yscale("log")
        ax.set_xlabel("avalanche size s (droplets)")
        ax.set_title(f"g = {g:g}", fontsize=9, loc="left")
        if ax.get_legend_handles_labels()[0]:  # a panel with no completed avalanche has no line
            ax.legend(fontsize=6)
    axes[0][0].set_ylabel("P(S ≥ s), Kaplan–Meier")
    fig.tight_layout()
    return fig
