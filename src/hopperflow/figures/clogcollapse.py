"""(a) <s> against w/d over w*(g), the width where the Thomas-Durian fit (a = 2) reaches <s> = s_star; (b) w*
against the deformation delta = g R^2 / F0, with its bootstrap interval (each resample's own fit)."""

import math

from .clogsurvival import g_colours
from .common import np, plt


def draw(s):
    fig, (a, b) = plt.subplots(1, 2, figsize=(8.4, 3.8))
    s_star = float(s.attrs["s_star"])
    for c, g in zip(g_colours(s.g.size), s.g.values):
        d = s.sel(g=g)
        star = float(d.law_w_star)
        m = d.mean_avalanche.values
        ok = np.isfinite(m) & (m > 0)
        if math.isfinite(star) and ok.any():
            a.plot(d.exit_width.values[ok] / star, m[ok], "o", color=c, mfc="none", label=f"g = {g:g}")
    a.set_yscale("log")
    a.set_xlabel(f"w/d over w*, where the fit reaches ⟨s⟩ = {s_star:g}")
    a.set_ylabel("⟨s⟩ (droplets)")
    a.axhline(s_star, color="0.7", lw=0.6)
    a.set_title("(a) every g on one curve?", fontsize=9, loc="left")
    if a.get_legend_handles_labels()[0]:
        a.legend(fontsize=7)
    delta, ws = s.deformation.values, s.law_w_star.values
    lo, hi = s.law_w_star_ci_low.values, s.law_w_star_ci_high.values
    ok = np.isfinite(ws) & np.isfinite(delta)
    bars = ok & np.isfinite(lo) & np.isfinite(hi)
    b.errorbar(delta[bars], ws[bars], yerr=[np.clip(ws - lo, 0, None)[bars], np.clip(hi - ws, 0, None)[bars]],
               fmt="none", ecolor="k", capsize=2)
    b.plot(delta[ok], ws[ok], "ko", mfc="none")
    b.set_xscale("log")
    b.set_xlabel("deformation δ = g R² / F0")
    b.set_ylabel("w*/d")
    b.set_title(f"(b) the width at ⟨s⟩ = {s_star:g}", fontsize=9, loc="left")
    fig.tight_layout()
    return fig
