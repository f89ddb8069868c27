"""P(Delta t) for three rates with power-law and exponential fits (the paper's Fig. simpdf)."""

from .common import np, plt


def draw(s):
    rates = s.rate.values[::-1]  # fastest first, as the paper's (a) exponential ... (c) power law
    fig, axes = plt.subplots(len(rates), 1, figsize=(4.2, 2.6 * len(rates)), squeeze=False)
    for ax, r, lab in zip(axes[:, 0], rates, "abcdefgh"):
        d = s.sel(rate=r)
        x, p = d.bin_centre.values, d.pdf.values
        ok = np.isfinite(x)
        ax.loglog(x[ok], p[ok], "o", ms=3, color="k")
        a, xm = float(d.alpha), float(d.xmin)
        if np.isfinite(a):
            xx = np.logspace(np.log10(xm), np.log10(x[ok].max()), 20)
            # power-law tail normalised to the fraction of intervals in it
            frac = float(d.n_tail) / float(d.n_intervals)
            label = f"power law α = {a:.2f} ± {float(d.alpha_err):.2f}"
            if "alpha_ci_low" in d and np.isfinite(float(d.alpha_ci_low)):  # the spread over seeds
                label += (f"\n95% over {int(d.alpha_n_runs)} seeds: [{float(d.alpha_ci_low):.2f}, "
                          f"{float(d.alpha_ci_high):.2f}]")
            ax.loglog(xx, frac * (a - 1) / xm * (xx / xm) ** (-a), "-", color="tab:red", label=label)
        lam = float(d.exp_rate)
        if np.isfinite(lam):
            xx = np.linspace(x[ok].min(), x[ok].max(), 100)
            ax.loglog(xx, lam * np.exp(-lam * xx), "--", color="tab:blue", label=f"exponential, rate {lam:.2f}")
        ax.set_ylim(max(p[ok].min() / 5, 1e-8), p[ok].max() * 5)
        ax.set_ylabel("P(r Δt)")
        cls = f", class: {d.flow_class.values.item()}" if "flow_class" in d else ""
        ax.set_title(f"({lab}) r = {r:g}{cls}", fontsize=9, loc="left")
        ax.legend(fontsize=7)
    axes[-1, 0].set_xlabel("r Δt")
    fig.tight_layout()
    return fig
