"""alpha versus r at fixed s (a) and versus s at fixed r (b), both exit widths; each seed's own fit as a dot."""

from .common import colour, marker, np, plt


def _err(d, name):
    """Error bars: the 95% interval of the bootstrap over runs where there is one; else the largest of the
    fit's standard error, the spread over seeds and the bootstrap over x_min."""
    a = d[name].values
    e = d[f"{name}_err"].values
    for extra in (f"{name}_seed_sd", f"{name}_boot_std"):
        if extra in d:
            v = d[extra].values
            e = np.where(np.isfinite(v), np.fmax(e, v), e)
    lo, hi = e.copy(), e.copy()
    if f"{name}_ci_low" in d:
        cl, ch = d[f"{name}_ci_low"].values, d[f"{name}_ci_high"].values
        ok = np.isfinite(cl) & np.isfinite(ch)
        lo = np.where(ok, np.clip(a - cl, 0, None), lo)
        hi = np.where(ok, np.clip(ch - a, 0, None), hi)
    return np.array([lo, hi])


def draw(s):
    fig, (a, b) = plt.subplots(1, 2, figsize=(8.0, 3.6), sharey=True)
    for w in s.exit_width.values:
        d = s.sel(exit_width=w)
        for ax, name, xs in ((a, "alpha_vs_rate", d.rate.values), (b, "alpha_vs_stiffness", d.stiffness.values)):
            y = d[name].values
            ok = np.isfinite(y)
            ax.errorbar(xs[ok], y[ok], yerr=_err(d, name)[:, ok], fmt=marker(w), color=colour(w), mfc="none",
                        capsize=2, label=f"w/d = {w:g}")
            if f"{name}_per_seed" in d:  # the spread over seeds
                per = d[f"{name}_per_seed"].values
                xx = np.broadcast_to(xs[:, None], per.shape)
                seen = np.isfinite(per)
                ax.plot(xx[seen], per[seen], ".", color=colour(w), ms=2, alpha=0.5)
    a.set_xscale("log")
    b.set_xscale("log")
    a.set_xlabel("flux rate r")
    b.set_xlabel("stiffness s")
    a.set_ylabel("α")
    a.set_title(f"(a) s = {s.attrs['fixed_stiffness']:g}", fontsize=9, loc="left")
    b.set_title(f"(b) r = {s.attrs['fixed_rate']:g}", fontsize=9, loc="left")
    a.legend(fontsize=7)
    fig.tight_layout()
    return fig
