"""(a) <g> versus r with 10-90 percentile bars, each seed's <g> as a dot, fixed-g flux lines; (b) P_clog versus g."""

from .common import colour, marker, np, plt


def draw(s):
    fig, (a, b) = plt.subplots(1, 2, figsize=(8.0, 3.8), sharey=True)
    for w in s.exit_width.values:
        d = s.sel(exit_width=w)
        r, m = d.rate.values, d.mean_g.values
        ok = np.isfinite(m)
        a.vlines(r[ok], d.g_p10.values[ok], d.g_p90.values[ok], color=colour(w), lw=0.7)
        a.plot(r[ok], m[ok], marker(w), color=colour(w), mfc="none", label=f"compliance, w/d = {w:g}")
        if "mean_g_per_seed" in d:  # each seed's <g>: the spread over seeds
            per = d.mean_g_per_seed.values
            seen = np.isfinite(per)
            a.plot(np.broadcast_to(r[:, None], per.shape)[seen], per[seen], ".", color=colour(w), ms=2, alpha=0.5)
        f = d.fixed_flux.values
        okf = np.isfinite(f) & (f > 0)
        a.plot(f[okf], d.g.values[okf], "-", lw=2.0, color=colour(w), alpha=0.6, label=f"fixed g, w/d = {w:g}")
        pc, elo, ehi = d.p_clog.values, d.p_clog_exact_low.values, d.p_clog_exact_high.values
        okp = np.isfinite(pc) & (pc > 0)
        b.errorbar(pc[okp], d.g.values[okp], xerr=[(pc - elo)[okp], (ehi - pc)[okp]], fmt=marker(w),
                   color=colour(w), mfc="none", label=f"w/d = {w:g}")
        up = (pc == 0) & np.isfinite(ehi)  # no clog seen: the estimate is 0, drawn as its upper bound
        b.plot(ehi[up], d.g.values[up], "<", color=colour(w), mfc="none", ms=5)
    a.set_xscale("log")
    a.set_yscale("log")
    a.set_xlabel("flux rate r")
    a.set_ylabel("g")
    a.set_title(f"(a) s = {s.attrs['stiffness']:g}", fontsize=9, loc="left")
    a.legend(fontsize=7)
    b.set_xscale("log")
    b.set_xlabel("P_clog, exact 95%  (◁: bound, no clog)")
    b.set_title("(b) fixed g", fontsize=9, loc="left")
    b.legend(fontsize=7)
    fig.tight_layout()
    return fig
