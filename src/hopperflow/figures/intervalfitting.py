"""alpha against flux, error bars from the x_min choice (bootstrap that re-chooses x_min)."""

from .common import np, plt


def draw(s):
    fig, ax = plt.subplots(figsize=(5.0, 3.8))
    err = np.where(np.isfinite(s.alpha_boot_std.values), s.alpha_boot_std.values, s.alpha_err.values)
    ok = np.isfinite(s.alpha.values)
    ax.errorbar(s.flux.values[ok], s.alpha.values[ok], yerr=err[ok], fmt="o", mfc="none", color="k", capsize=2)
    ax.axhline(3.0, color="0.6", lw=0.6, ls="--")
    ax.set_xscale("log")
    ax.set_xlabel(f"flux (exits per {s.attrs['time_units']})")
    ax.set_ylabel("α")
    ax.set_title(f"power-law exponent of P(Δt), bootstrap over x_min ({s.attrs['bootstrap']} resamples)", fontsize=8)
    fig.tight_layout()
    return fig
