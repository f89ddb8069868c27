"""One run on one page (``hopperflow show RUN.nc``), from its quick-look summary (quicklook.summarize_run).

(a) g(t) under compliance, or the exit rate over time at fixed g; (b) droplets out against time; both with the
transient's end and the clogs.  (c) P(Delta t) of the run's exit intervals with the power-law tail and the
exponential fitted to them.  (d) the droplets at one snapshot.
"""

from .common import draw_disks, draw_hopper, np, plt


def _marks(ax, a, s):
    """The transient's end (dashed) and each clog (grey band)."""
    t0 = a["transient_end_time"]
    if np.isfinite(t0):
        ax.axvline(t0, color="0.4", ls="--", lw=0.8, label="end of transient")
    for k, (c0, c1) in enumerate(zip(s.clog_start.values, s.clog_end.values)):
        ax.axvspan(c0, c1, color="0.85", lw=0, label="clog" if k == 0 else None)


def _title(a) -> str:
    drive = f"g = {a['fixed_g']:g}" if a["driving_mode"] == "fixed" else f"r = {a['rate']:g}, s = {a['stiffness']:g}"
    return (f"w/d = {a['exit_width_d']:g}, {drive}, seed {a['seed']}: {a['n_exits']} exits, {a['n_clogs']} clogs, "
            f"stopped by {a['stop_reason']}")


def draw(s):
    a = s.attrs
    fixed = a["driving_mode"] == "fixed"
    fig, axes = plt.subplots(2, 2, figsize=(9.0, 6.6))
    (ag, ae), (ap, ad) = axes
    if fixed:
        ag.step(s.window_time.values, s.exit_rate.values, where="mid", color="k", lw=0.8)
        ag.set_ylabel("exits per unit time")
        ag.set_title(f"(a) exit rate; flux while flowing {a['flux']:.3g}, P_clog {a['p_clog']:.3g}", fontsize=8,
                     loc="left")
    else:
        ag.plot(s.sample_time.values, s.g.values, "-", color="k", lw=0.6)
        ag.set_ylabel("g")
        ag.set_title(f"(a) g(t); steady ⟨g⟩ = {a['mean_g']:.3g}", fontsize=8, loc="left")
    _marks(ag, a, s)
    ag.set_xlabel("t")
    t = s.exit_time.values
    ae.step(t, np.arange(1, t.size + 1), where="post", color="k", lw=0.8)
    _marks(ae, a, s)
    ae.set_xlabel("t")
    ae.set_ylabel("droplets out")
    ae.set_title(f"(b) exits; {'flux while flowing' if fixed else 'steady flux'} {a['flux']:.3g}", fontsize=8,
                 loc="left")
    ae.legend(fontsize=6, loc="upper left")
    x, p = s.pdf_x.values, s.pdf.values
    if x.size:
        ap.loglog(x, p, "o", ms=3, color="k")
        al, xm = a["alpha"], a["xmin"]
        if np.isfinite(al):
            xx = np.logspace(np.log10(xm), np.log10(x.max()), 20)
            frac = a["n_tail"] / max(a["n_intervals"], 1)
            ap.loglog(xx, frac * (al - 1) / xm * (xx / xm) ** (-al), "-", color="tab:red",
                      label=f"power law above x_min: α = {al:.2f} ± {a['alpha_err']:.2f}")
        lam = a["exp_rate"]
        if np.isfinite(lam):
            xx = np.logspace(np.log10(x.min()), np.log10(x.max()), 60)
            ap.loglog(xx, lam * np.exp(-lam * xx), "--", color="tab:blue", label=f"exponential, rate {lam:.3g}")
        ap.set_ylim(max(p.min() / 5, 1e-12), p.max() * 5)
        ap.legend(fontsize=6)
    ap.set_xlabel("Δt" + (" (flowing intervals only)" if fixed else ""))
    ap.set_ylabel("P(Δt)")
    ap.set_title(f"(c) {a['n_intervals']} exit intervals", fontsize=8, loc="left")
    if "x" in s:
        draw_disks(ad, s.x.values, s.y.values, s.radius.values, "tab:orange")
        back = float(s.x.values.min() - 2)
        draw_hopper(ad, a, back)
        ad.set_xlim(back, max(3.0, float(a.get("outlet_end", 0.0)) + 2.0))
        ad.set_ylim(-a["half_channel"] - 1, a["half_channel"] + 1)
        ad.set_title(f"(d) droplets at t = {a['snapshot_time']:.6g}", fontsize=8, loc="left")
        ad.set_aspect("equal")
        ad.set_xlabel("x")
        ad.set_ylabel("y")
    else:
        ad.text(0.5, 0.5, "no snapshot in this run\n(set run.snapshot_times)", ha="center", va="center", fontsize=8)
        ad.set_axis_off()
    fig.suptitle(_title(a), fontsize=9)
    fig.tight_layout()
    return fig
