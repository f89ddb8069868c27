"""alpha versus r at fixed s (a) and versus s at fixed r (b), both exit widths."""

from .common import colour, marker, np, plt


def _err(d, name):
    """The largest of: the fit's standard error, the spread over seeds, the bootstrap over x_min."""
    e = d[f"{name}_err"].values
    for extra in (f"{name}_seed_sd", f"{name}_boot_std"):
        if extra in d:
            v = d[extra].values
            e = np.where(np.isfinite(v), np.fmax(e, v), e)
    return e


def draw(s):
    fig, (a, b) = plt.subplots(1, 2, figsize=(8.0, 3.6), sharey=True)
    for w in s.exit_width.values:
        d = s.sel(exit_width=w)
        for ax, name, xs in ((a, "alpha_vs_rate", d.rate.values), (b, "alpha_vs_stiffness", d.stiffness.values)):
            y = d[name].values
            ok = np.isfinite(y)
            ax.errorbar(xs[ok], y[ok], yerr=_err(d, name)[ok], fmt=marker(w), color=colour(w), mfc="none",
                        capsize=2, label=f"w/d = {w:g}")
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
