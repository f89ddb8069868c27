"""P(Delta t) of smooth, intermediate and avalanche flow, with the fitted tails."""

from .common import np, plt


def draw(s):
    fig, axes = plt.subplots(1, 3, figsize=(9.0, 3.2))
    for col, lab in enumerate(s.example.values):
        k = int(s.example_index.values[col])
        x, p = s.example_pdf_x.values[col], s.example_pdf.values[col]
        ok = np.isfinite(x)
        ax = axes[col]
        ax.loglog(x[ok], p[ok], "o", ms=3, color="k")
        a = float(s.alpha.values[k])
        # the fits are in data units; the PDF is in units of the mean interval
        mean = 1.0 / float(s.flux.values[k]) if np.isfinite(s.flux.values[k]) else 1.0
        xm = float(s.xmin.values[k]) / mean
        frac = float(s.n_tail.values[k]) / max(float(s.n_exits.values[k]) - 1, 1)
        if np.isfinite(a) and ok.any():
            xx = np.logspace(np.log10(xm), np.log10(x[ok].max()), 20)
            ax.loglog(xx, frac * (a - 1) / xm * (xx / xm) ** (-a), "-", color="tab:red", label=f"α = {a:.2f}")
        lam = float(s.exp_rate.values[k]) * mean
        if np.isfinite(lam) and ok.any():
            xx = np.linspace(xm, x[ok].max(), 60)
            ax.loglog(xx, frac * lam * np.exp(-lam * (xx - xm)), "--", color="tab:blue", label="exponential")
        if ok.any():
            ax.set_ylim(p[ok].min() / 5, p[ok].max() * 5)
        ax.set_title(f"({'abc'[col]}) {lab} ({s.flow_class.values[k]})", fontsize=8, loc="left")
        ax.set_xlabel("Δt / <Δt>")
        ax.legend(fontsize=7)
    axes[0].set_ylabel("P(Δt / <Δt>)")
    fig.tight_layout()
    return fig
