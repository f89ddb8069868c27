"""Flow class against area fraction phi and flux."""

from .common import np, plt

STYLE = {"power law": ("v", "tab:red"), "intermediate": ("s", "tab:orange"), "exponential": ("o", "tab:blue")}


def _count(n: int) -> str:
    return f"{n} experiment" + ("" if n == 1 else "s")


def draw(s):
    fig, ax = plt.subplots(figsize=(5.0, 3.8))
    for cls, (m, c) in STYLE.items():
        sel = s.flow_class.values == cls
        ax.plot(s.flux.values[sel], s.phi.values[sel], m, color=c, mfc="none", label=f"{cls}: {_count(int(sel.sum()))}")
    ax.set_xscale("log")
    ax.set_xlabel(f"flux (exits per {s.attrs['time_units']})")
    ax.set_ylabel("area fraction φ near the exit\n(disk area / region area; overlaps count)", fontsize=8)
    src = sorted(set(s.source.values.tolist()))
    ax.set_title(f"flow class ({', '.join(src)} data)", fontsize=9)
    ax.legend(fontsize=7)
    if not np.isfinite(s.phi.values).any():
        ax.text(0.5, 0.5, "no φ recorded", transform=ax.transAxes, ha="center")
    fig.tight_layout()
    return fig
