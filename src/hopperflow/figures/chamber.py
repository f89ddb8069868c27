"""The simulated hopper from the config: walls, exit, channel, angle, with a settled packing."""

from .common import draw_disks, draw_hopper, np, plt


def draw(s):
    a = s.attrs
    x, y, r = s.x.values, s.y.values, s.radius.values
    back = float(min(x.min() - 3, a["x_meet"] - 4))
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    draw_disks(ax, x, y, r, "0.85")
    draw_hopper(ax, a, back)
    hw, hch, th = a["half_exit"], a["half_channel"], a["theta_rad"]
    ax.annotate("", xy=(1.0, hw), xytext=(1.0, -hw), arrowprops=dict(arrowstyle="<->", lw=0.8))
    ax.text(1.6, 0, f"w = {a['exit_width_d']:g} d", va="center", fontsize=8)
    ax.annotate("", xy=(back + 1.5, hch), xytext=(back + 1.5, -hch), arrowprops=dict(arrowstyle="<->", lw=0.8))
    ax.text(back + 2.2, 0.55 * hch, f"W = {a['channel_width_d']:g} d", fontsize=8)
    arc = np.linspace(np.pi, np.pi - th, 30)
    # the funnel wall's angle to the flow axis, measured at the upper exit corner
    ax.plot(4 * np.cos(arc), hw + 4 * np.sin(arc), lw=0.6, color="k")
    ax.plot([0, -5], [hw, hw], lw=0.5, ls=":", color="k")
    ax.text(-5.5, hw + 1.0, f"{a['angle_deg']:g}°", fontsize=8)
    ax.axhline(0, color="0.7", lw=0.5, ls=":")
    ax.annotate("flow", xy=(4.5, -hch * 0.6), xytext=(0.5, -hch * 0.6), arrowprops=dict(arrowstyle="->"), fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlim(back, max(8.0, float(a.get("outlet_end", 0.0)) + 2.0))
    ax.set_ylim(-hch - 1, hch + 1)
    ax.set_xlabel("x (simulation units; exit at x = 0)")
    ax.set_ylabel("y")
    ax.set_title(f"simulated hopper, {a['n_droplets']} droplets settled with the exit closed", fontsize=9)
    return fig
