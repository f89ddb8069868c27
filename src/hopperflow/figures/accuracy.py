"""Speed versus accuracy: error against cost for every observable, the Pareto front joined.

Top row: deterministic errors over the window (position, g), every
candidate.  Bottom row: statistical errors of full runs (mean g, alpha,
flux, P_clog) with the noise (twice the combined standard error) as a
grey band per point; filled symbols are within noise of the reference.
"""

from ..analysis.comparison import pareto_front, within_noise
from .common import np, plt

METHOD_MARK = {"rk4": "o", "rk2": "s", "euler": "^"}
VISCOUS_COLOR = {"exact": "tab:red", "lagged": "tab:blue"}
SCENE_COLORS = ("k", "tab:orange", "tab:green", "tab:purple")


def _panel(ax, cost, err, methods, viscous, ff, label, filled=None, edge="k"):
    for i in range(len(cost)):
        if not (np.isfinite(cost[i]) and np.isfinite(err[i])):
            continue
        mk = "*" if ff[i] else METHOD_MARK.get(methods[i], "x")
        c = VISCOUS_COLOR.get(viscous[i], "k")
        face = c if (filled is None or filled[i]) else "none"
        ax.plot(cost[i], max(err[i], 1e-16), mk, color=c, mfc=face, mec=edge, ms=5)
    front = pareto_front(cost, np.maximum(err, 1e-16))
    if front.size:
        ax.plot(np.asarray(cost)[front], np.maximum(np.asarray(err)[front], 1e-16), "-", color="0.4", lw=0.8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.xaxis.set_minor_formatter(plt.NullFormatter())
    ax.set_title(label, fontsize=8)


def draw(s):
    scenes = [str(x) for x in s.scene.values]
    fig, axes = plt.subplots(2, 4, figsize=(11, 5.5))
    meth = [str(x) for x in s.method.values]
    visc = [str(x) for x in s.viscous.values]
    ff = s.fastforward.values.astype(bool)
    for k, (var, lab) in enumerate((("window_position_error", "position error (RMS / R)"),
                                    ("window_g_error", "g error (max / mean g)"))):
        ax = axes[0, k]
        for j, scene in enumerate(scenes):
            if var == "window_g_error" and scene.startswith("g"):
                continue  # g is fixed there
            d = s.sel(scene=scene)
            ref = np.asarray(d[var].values, float).copy()
            ref[0] = np.nan  # the reference itself has error 0
            _panel(ax, d.window_cost.values, ref, meth, visc, ff, f"{lab}, window {s.attrs['window']:g}",
                   edge=SCENE_COLORS[j % len(SCENE_COLORS)])
        ax.set_xlabel("core-s per time unit")
    smeth = [str(x) for x in s.stat_method.values]
    svisc = [str(x) for x in s.stat_viscous.values]
    sff = s.stat_fastforward.values.astype(bool)
    for k, o in enumerate(("mean_g", "alpha", "flux", "p_clog")):
        ax = axes[1, k]
        ax.set_title(f"{o}: relative error (runs)", fontsize=8)
        for j, scene in enumerate(scenes):
            d = s.sel(scene=scene)
            err = np.asarray(d[f"{o}_error"].values, float).copy()
            if not np.isfinite(err[1:]).any():
                continue
            err[0] = np.nan
            rel = err / np.abs(np.asarray(d[o].values, float)[0])
            noise = 2 * np.asarray(d[f"{o}_noise"].values, float) / abs(float(d[o].values[0]))
            filled = [within_noise(s, scene, str(c)) for c in s.stat_candidate.values]
            _panel(ax, d.cost.values, rel, smeth, svisc, sff, f"{o}: relative error (runs)", filled,
                   edge=SCENE_COLORS[j % len(SCENE_COLORS)])
            for i in range(1, len(rel)):
                if np.isfinite(noise[i]) and np.isfinite(d.cost.values[i]):
                    ax.plot([d.cost.values[i]] * 2, [1e-4, max(noise[i], 1e-4)], "-", color="0.8", lw=3, zorder=0)
        ax.set_xlabel("core-s per run")
    axes[0, 2].axis("off")
    axes[0, 3].axis("off")
    handles = [plt.Line2D([], [], ls="", marker=m, color="k", mfc="none", label=k) for k, m in METHOD_MARK.items()]
    handles += [plt.Line2D([], [], ls="", marker="*", color="k", label="fast-forward")]
    handles += [plt.Line2D([], [], ls="", marker="o", color=c, label=k) for k, c in VISCOUS_COLOR.items()]
    handles += [plt.Line2D([], [], color="0.4", lw=0.8, label="Pareto front")]
    handles += [plt.Line2D([], [], ls="", marker="o", mfc="none", mec=SCENE_COLORS[j % len(SCENE_COLORS)],
                           label=f"scene {sc} (edge)") for j, sc in enumerate(scenes)]
    handles += [plt.Line2D([], [], color="0.8", lw=3, label="runs: 2 x standard error")]
    axes[0, 2].legend(handles=handles, loc="center left", fontsize=8, frameon=False)
    fig.tight_layout()
    return fig
