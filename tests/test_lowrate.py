"""studies/lowrate.py: alpha of run ensembles, pooled and against the fit's lower cut, on synthetic runs."""

import numpy as np
import pytest

from hopperflow.analysis.resampling import power_law_sample
from hopperflow.analysis.tails import truncated_power_law_sample
from hopperflow.studies import lowrate


def _runs(draw, k=6, n=800, seed=0):
    rng = np.random.default_rng(seed)
    return [draw(rng, n) for _ in range(k)]


def test_a_pure_power_law_gives_its_alpha_at_every_cut():
    """alpha = 2.2 from x = 1: the pooled fit within 3 bootstrap sd, and the fixed cuts flat (no trend with
    x_min beyond their noise)."""
    g = lowrate.group_alpha(_runs(lambda rng, n: power_law_sample(rng, 2.2, 1.0, n)))
    assert g["n_runs"] == 6 and g["n_intervals"] == 4800
    assert abs(g["alpha"] - 2.2) < 3 * g["sd"]
    for c in g["cuts"].values():
        assert abs(c["alpha"] - 2.2) < 3 * c["sd"] + 0.02
    assert len(g["per_run"]) == 6 and abs(g["per_run_mean"] - 2.2) < 4 * g["per_run_se"]


def test_a_cut_off_power_law_steepens_with_the_cut():
    """A power law with an exponential cut-off (alpha 1.5, cut-off scale 50): the local exponent grows with
    x_min, the signature of a fit range that moves alpha."""
    g = lowrate.group_alpha(_runs(lambda rng, n: truncated_power_law_sample(rng, 1.5, 1 / 50.0, 1.0, n)))
    a = [c["alpha"] for c in g["cuts"].values()]
    assert all(b > a0 for a0, b in zip(a, a[1:]))
    assert a[-1] - a[0] > 5 * max(c["sd"] for c in g["cuts"].values())


def test_the_table_states_groups_cuts_and_differences(tmp_path, capsys):
    ga = lowrate.group_alpha(_runs(lambda rng, n: power_law_sample(rng, 2.0, 1.0, n), seed=1))
    gb = lowrate.group_alpha(_runs(lambda rng, n: power_law_sample(rng, 2.6, 1.0, n), seed=2))
    text = lowrate.markdown({"a": ga, "b": gb}, [("a", "b")], "cmd")
    assert "| a | 6 | 4800 |" in text and "x_min at P95" in text and "| a | b |" in text
    with pytest.raises(SystemExit):
        lowrate.main(["--group", f"x={tmp_path}/none*.nc"])


def test_a_table_states_the_command_as_typed_without_its_destination():
    from hopperflow.provenance import module_command

    argv = ["--group", "N500 r1e-4=results/runs/*.nc", "--markdown", "docs/t.md", "--compare", "a b", "c"]
    assert module_command("hopperflow.studies.lowrate", argv) == (
        "python -m hopperflow.studies.lowrate --group 'N500 r1e-4=results/runs/*.nc' --compare 'a b' c")
    assert module_command("m", ["x", "--markdown=t.md"]) == "python -m m x"
