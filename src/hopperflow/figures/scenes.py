"""Per-scene fidelity: cost against the worst normalised error, one panel per scene."""

from ..analysis.comparison import scene_scores
from .common import plt


def draw(s):
    scenes = list(dict.fromkeys(str(x) for x in s.scene.values))
    fig, axes = plt.subplots(1, len(scenes), figsize=(3.2 * len(scenes), 3.0), squeeze=False)
    for ax, scene in zip(axes[0], scenes):
        chosen = s.attrs.get(f"chosen_{scene}", "full")
        for score in scene_scores(s, scene):
            cost, worst, ok, model = score["cost_ratio"], score["worst"], score["passes"], score["model"]
            ax.plot(cost, worst, "o", color="tab:blue", mfc="tab:blue" if ok else "none", ms=6)
            if model == chosen:
                ax.plot(cost, worst, "o", mfc="none", mec="tab:red", ms=11)
            ax.annotate(model, (cost, worst), fontsize=6, xytext=(3, 3), textcoords="offset points")
        ax.axhline(1.0, color="0.5", lw=0.6, ls=":")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("CPU relative to the full model")
        ax.set_title(f"{scene} (chosen: {chosen})", fontsize=8)
    axes[0][0].set_ylabel("worst |difference| / margin")
    fig.tight_layout()
    return fig
