"""(a) <s> against w/d over w*(delta), the width where the Thomas-Durian fit (a = 2) reaches <s> = S_STAR; (b) w*
against the deformation delta = g R^2 / F0, with its bootstrap interval from that of C."""

import math

from .clogsurvival import g_colours
from .common import np, plt

S_STAR = 100.0  # droplets: the <s> that defines w*, inside every sweep's range (stated before the runs)


def w_star(ln_s1, c):
    """w/d where ln s1 + C ((w/d)^2 - 1) = ln S_STAR (NaN where the law does not reach it)."""
    x = 1.0 + (math.log(S_STAR) - ln_s1) / c if c > 0 else math.nan
    return math.sqrt(x) if x > 0 else math.nan


def draw(s):
    fig, (a, b) = plt.subplots(1, 2, figsize=(8.4, 3.8))
    delta, ws, lo, hi = [], [], [], []
    for c, g in zip(g_colours(s.g.size), s.g.values):
        d = s.sel(g=g)
        ln_s1, cc = float(d.law_thomas_durian_a2_ln_s1), float(d.law_thomas_durian_a2_C)
        star = w_star(ln_s1, cc) if math.isfinite(cc) else math.nan
        m = d.mean_avalanche.values
        ok = np.isfinite(m) & (m > 0)
        if math.isfinite(star) and ok.any():
            a.plot(d.exit_width.values[ok] / star, m[ok], "o", color=c, mfc="none", label=f"g = {g:g}")
        delta.append(float(d.deformation))
        ws.append(star)
        # C's interval carries to w* (w* falls as C rises), ln s1 held at its estimate
        clo, chi = float(d.law_thomas_durian_a2_C_ci_low), float(d.law_thomas_durian_a2_C_ci_high)
        lo.append(w_star(ln_s1, chi) if math.isfinite(chi) else math.nan)
        hi.append(w_star(ln_s1, clo) if math.isfinite(clo) else math.nan)
    a.set_yscale("log")
    a.set_xlabel(f"w/d over w*, where the fit reaches ⟨s⟩ = {S_STAR:g}")
    a.set_ylabel("⟨s⟩ (droplets)")
    a.axhline(S_STAR, color="0.7", lw=0.6)
    a.set_title("(a) every g on one curve?", fontsize=9, loc="left")
    a.legend(fontsize=7)
    delta, ws, lo, hi = (np.array(v, float) for v in (delta, ws, lo, hi))
    ok = np.isfinite(ws)
    bars = ok & np.isfinite(lo) & np.isfinite(hi)
    b.errorbar(delta[bars], ws[bars], yerr=[(ws - lo)[bars], (hi - ws)[bars]], fmt="none", ecolor="k", capsize=2)
    b.plot(delta[ok], ws[ok], "ko", mfc="none")
    b.set_xscale("log")
    b.set_xlabel("deformation δ = g R² / F0")
    b.set_ylabel("w*/d")
    b.set_title(f"(b) the width at ⟨s⟩ = {S_STAR:g}", fontsize=9, loc="left")
    fig.tight_layout()
    return fig
