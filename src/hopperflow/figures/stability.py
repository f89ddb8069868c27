"""Largest stable dt against the smallest radius: measured (symbols) and analytic bound (lines)."""

from .common import np, plt

METHOD_STYLE = {"rk4": ("o", "tab:red"), "rk2": ("s", "tab:blue"), "euler": ("^", "tab:green")}


def draw(s):
    fig, axes = plt.subplots(1, len(s.wall_force), figsize=(8.5, 3.8), sharey=True, squeeze=False)
    rr = np.logspace(np.log10(float(s.radius.min()) * 0.9), np.log10(float(s.radius.max()) * 1.1), 50)
    for ax, law in zip(axes[0], s.wall_force.values):
        for m in s.method.values:
            mk, c = METHOD_STYLE.get(str(m), ("x", "k"))
            d = s.sel({"wall_force": law, "method": m})  # dict: "method" is also a sel() keyword
            ax.plot(s.radius.values, d.lone_dt_max.values, mk, color=c, mfc="none", label=f"{m}, lone droplet")
            # the analytic bound scales as R^3 (linear) or R^4 (inverse): draw it through the computed points
            k = float(d.lone_dt_bound.values[-1]) / float(s.radius.values[-1]) ** (3 if law == "linear" else 4)
            ax.plot(rr, k * rr ** (3 if law == "linear" else 4), "-", color=c, lw=0.8)
        for v, mk in zip(s.viscous.values, ("D", "P")):
            d = s.sel(wall_force=law, viscous=v)
            ax.plot(d.jammed_smallest_radius.values, d.jammed_dt_max.values, mk, color="k", ms=6,
                    label=f"rk4, jammed packing, {v}")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("smallest droplet radius")
        ax.set_title(f"{law} wall law (lines: analytic bound)", fontsize=9)
    axes[0, 0].set_ylabel("largest stable dt")
    axes[0, 0].legend(fontsize=6)
    fig.tight_layout()
    return fig
