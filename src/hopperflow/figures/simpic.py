"""Droplets coloured by the time each later exits (the paper's Fig. simpic)."""

from .common import draw_disks, draw_hopper, np, plt


def draw(s):
    a = s.attrs
    x, y, r, te = s.x.values, s.y.values, s.radius.values, s.exit_time.values
    rt = te * a["rate"]
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    cmap = plt.get_cmap("autumn")
    finite = np.isfinite(rt)
    top = np.nanmax(rt) if finite.any() else 1.0
    cols = [cmap(v / top) if np.isfinite(v) else (0.8, 0.8, 0.8, 1) for v in rt]
    draw_disks(ax, x, y, r, cols)
    back = float(x.min() - 3)
    draw_hopper(ax, a, back)
    sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(0, top))
    fig.colorbar(sm, ax=ax, label="r × (exit time − snapshot time)   (grey: not exited)")
    ax.set_aspect("equal")
    ax.set_xlim(back, max(5.0, float(a.get("outlet_end", 0.0)) + 2.0))
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_title(f"w/d = {a['exit_width_d']:g}, r = {a['rate']:g}, s = {a['stiffness']:g};  "
                 f"P(Δt) tail α = {a['alpha']:.2f} ± {a['alpha_err']:.2f}", fontsize=9)
    return fig
