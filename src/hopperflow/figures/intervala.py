"""The definition of Delta t: two snapshots at successive exits, exiting droplets marked."""

from .common import draw_disks, draw_hopper, plt


def draw(s):
    a = s.attrs
    fig, axes = plt.subplots(1, 2, figsize=(7.5, 3.6), sharey=True)
    for ax, name in zip(axes, ("first", "second")):
        x, y, r, ids = (s[f"{name}_{k}"].values for k in ("x", "y", "radius", "id"))
        ex = a[f"{name}_exit_id"]
        cols = ["tab:red" if i == ex else "0.85" for i in ids]
        draw_disks(ax, x, y, r, cols)
        draw_hopper(ax, a, -14.0)
        ax.set_aspect("equal")
        ax.set_xlim(-14, max(4.0, float(a.get("outlet_end", 0.0)) + 2.0))
        ax.set_ylim(-a["half_channel"] - 1, a["half_channel"] + 1)
        ax.set_xlabel("x")
        ax.set_title(f"t = {a[f'{name}_snapshot_time']:.0f}: droplet {ex} about to exit "
                     f"(at t = {a[f'{name}_exit_time']:.1f})", fontsize=8)
    axes[0].set_ylabel("y")
    fig.suptitle(f"Δt = {a['delta_t']:.1f} between successive exits  (r = {a['rate']:g}, s = {a['stiffness']:g})",
                 fontsize=9)
    fig.tight_layout()  # the x labels and the suptitle inside the canvas, clear of the stamp
    return fig
