"""Figures a reader can read: every figure drawn from the smoke summaries, and a run's one-page quick look
(``hopperflow show``), with no two tick labels overlapping and no text leaving the canvas (matplotlib's own
renderer measures them)."""

import matplotlib.pyplot as plt
import pytest
import xarray as xr

from hopperflow import cli
from hopperflow.figures import draw, registry
from hopperflow.figures.common import tidy_log_ticks
from hopperflow.figures.show import draw as draw_show
from hopperflow.quicklook import summarize_run
from hopperflow.runfile import open_run


def unreadable(fig) -> list[str]:
    """Tick labels (of ticks inside the view) that overlap on one axis, and any drawn text outside the figure."""
    for ax in fig.axes:
        tidy_log_ticks(ax)  # as figures.common.save does before writing
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    out, ticks, shown = [], set(), set()
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            lo, hi = sorted(axis.get_view_interval())
            labels = []
            for tick in axis.get_major_ticks() + axis.get_minor_ticks():
                for t in (tick.label1, tick.label2):
                    ticks.add(id(t))
                    inside = lo - 1e-9 * abs(lo) <= tick.get_loc() <= hi + 1e-9 * abs(hi)
                    if t.get_visible() and t.get_text() and inside:
                        labels.append(t)
                        shown.add(id(t))
            boxes = [t.get_window_extent(r) for t in labels]
            out += [f"overlap: {labels[i].get_text()!r} and {labels[j].get_text()!r}"
                    for i in range(len(boxes)) for j in range(i + 1, len(boxes)) if boxes[i].overlaps(boxes[j])]
    w, h = fig.bbox.width, fig.bbox.height
    for t in fig.findobj(plt.Text):
        if not t.get_visible() or not t.get_text() or (id(t) in ticks and id(t) not in shown):
            continue
        b = t.get_window_extent(r)
        if b.x0 < -1 or b.y0 < -1 or b.x1 > w + 1 or b.y1 > h + 1:
            out.append(f"outside the figure: {t.get_text()[:40]!r}")
    plt.close(fig)
    return out


SUMMARY_FIGURES = [name for name, f in registry.FIGURES.items() if isinstance(f.reads, registry.Summary)]


@pytest.mark.parametrize("name", SUMMARY_FIGURES)
def test_every_figure_of_the_smoke_run_is_readable(smoke_dir, name):
    ds = xr.load_dataset(smoke_dir / "results/smoke" / registry.FIGURES[name].reads.path)
    assert unreadable(draw(name, ds)) == []


def test_the_check_sees_overlapping_and_cut_off_labels():
    fig, ax = plt.subplots(figsize=(1.5, 1.5))
    ax.set_xticks([1.0, 1.01])
    ax.set_xticklabels(["a long label", "another long one"])
    ax.set_ylabel("a label far too long for so small a figure, which leaves the canvas")
    problems = unreadable(fig)
    assert any(p.startswith("overlap") for p in problems) and any(p.startswith("outside") for p in problems)


@pytest.mark.parametrize("kind", ["compliance", "fixed"])
def test_show_draws_one_run_on_one_readable_page(smoke_dir, tmp_path, kind, capsys):
    run = next((smoke_dir / "results/smoke" / "runs" / kind).glob("w*.nc"))
    s = summarize_run(run)
    assert s.attrs["n_exits"] == s.sizes["exit"] and s.attrs["driving_mode"] == kind
    assert ("exit_rate" in s) == (kind == "fixed")
    assert unreadable(draw_show(s)) == []
    out = tmp_path / "run.pdf"
    assert cli.main(["show", str(run), "-o", str(out)]) == 0
    assert out.exists() and out.with_suffix(".png").exists()


def test_show_draws_a_chosen_snapshot_and_refuses_one_the_run_does_not_have(smoke_dir, tmp_path, capsys):
    run = next((smoke_dir / "results/smoke" / "runs" / "compliance").glob("simpic_*.nc"))
    first = summarize_run(run, snapshot=0)
    times = open_run(run).snapshot_time.values
    assert first.sizes["droplet"] > 0 and first.attrs["snapshot_time"] == times[0]
    assert summarize_run(run).attrs["snapshot_time"] == times[-1]  # the last unless another is chosen
    assert cli.main(["show", str(run), "-o", str(tmp_path / "x.pdf"), "--snapshot", "10000"]) == 2
    assert "snapshot 10000 does not exist" in capsys.readouterr().err and not (tmp_path / "x.pdf").exists()
