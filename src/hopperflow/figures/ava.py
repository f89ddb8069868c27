"""Cumulative exits and windowed exit counts with skewness: smooth, intermediate, avalanche flow."""

from matplotlib.ticker import MaxNLocator

from .common import np, plt


def draw(s):
    units = s.attrs["time_units"]
    fig, axes = plt.subplots(2, 3, figsize=(9.0, 5.2))
    for col, lab in enumerate(s.example.values):
        k = int(s.example_index.values[col])
        t, n = s.example_time.values[col], s.example_cumulative.values[col]
        ok = np.isfinite(t)
        ax = axes[0, col]
        ax.plot(t[ok], n[ok], lw=0.9, color="k", drawstyle="steps-post")
        ax.set_title(f"({'abc'[col]}) {lab}: {s.experiment_id.values[k]}", fontsize=8, loc="left")
        ax.set_xlabel(f"time ({units})")
        counts = s.example_counts.values[col]
        counts = counts[np.isfinite(counts)]
        ax = axes[1, col]
        if counts.size:
            ax.hist(counts, bins=np.arange(-0.5, counts.max() + 1.5), color="0.6", edgecolor="k", lw=0.4)
            ax.yaxis.set_major_locator(MaxNLocator(integer=True))  # windows are counted: no 0.5 of one
        ax.set_title(f"({'ghi'[col]}) skewness {float(s.count_skewness.values[k]):.2f}, "
                     f"class: {s.flow_class.values[k]}", fontsize=8, loc="left")
        ax.set_xlabel("exits per window (mean 10)")
    axes[0, 0].set_ylabel("droplets out")
    axes[1, 0].set_ylabel("windows")
    fig.tight_layout()
    return fig
