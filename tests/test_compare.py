"""studies/compare.py: two results folders of the same points, run for run."""

import math
import shutil

import pytest
from conftest import COMPLIANCE, params

from hopperflow.run import simulate
from hopperflow.studies import compare


@pytest.fixture(scope="module")
def folders(small_packing, tmp_path_factory):
    """Three seeds of one compliance point, fixed steps and adaptive steps, as a workflow lays them out."""
    root = tmp_path_factory.mktemp("cmp")
    for name, step in (("ref", "fixed"), ("cand", "adaptive")):
        for seed in (1, 2, 3):
            out = root / name / "runs" / "compliance" / f"w1.4_r0.01_s0.001_seed{seed}.nc"
            p = params(COMPLIANCE, run__seed=seed, run__exits=40, run__transient_exits=5, integrator__step=step)
            simulate(p, out, packing=small_packing)
    return root


def test_a_folder_against_itself_differs_by_zero_and_passes_only_a_margin_wider_than_its_noise(folders):
    """Equivalence is shown, not assumed: three short runs are too noisy for 5% on <g>, and pass a margin of
    ten times the value."""
    rows = compare.compare(folders / "ref", folders / "ref")
    stats = {r["observable"]: r for r in rows}
    assert {"mean_g", "flux", "alpha", "intervals (distribution)"} <= set(stats)
    for o in ("mean_g", "flux"):
        r = stats[o]
        assert r["n"] == 3 and r["diff"] == 0.0 and r["ci_low"] == -r["ci_high"] < 0
        assert r["passes"] == (r["ci_high"] < r["margin"])
    # alpha is the pooled fit the figures publish: its standard error is a bootstrap over runs, which needs 4
    assert stats["alpha"]["diff"] == 0.0 and math.isnan(stats["alpha"]["ci_low"]) and not stats["alpha"]["passes"]
    assert stats["intervals (distribution)"]["p_same"] == 1.0
    wide = compare.compare(folders / "ref", folders / "ref", {"mean_g": 10.0, "flux": 10.0, "alpha": 10.0})
    assert all(r["passes"] for r in wide if "passes" in r and r["observable"] != "alpha")


def test_adaptive_against_fixed_steps_gives_every_row_and_a_table(folders, tmp_path, capsys):
    md = tmp_path / "t.md"
    assert compare.main([str(folders / "ref"), str(folders / "cand"), "--margins", "alpha=0.5",
                         "--markdown", str(md)]) == 0
    text = md.read_text()
    assert "runs/compliance/w1.4_r0.01_s0.001" in text and "| alpha |" in text and "±0.5 |" in text
    rows = compare.compare(folders / "ref", folders / "cand", {"alpha": 0.5})
    assert all(r["diff"] != 0.0 for r in rows if "diff" in r)  # different steps, different runs


def test_unmatched_folders_and_bad_margins_are_refused(folders, tmp_path):
    (tmp_path / "empty" / "runs").mkdir(parents=True)
    with pytest.raises(SystemExit):
        compare.main([str(folders / "ref"), str(tmp_path / "empty")])
    with pytest.raises(SystemExit):
        compare.main([str(folders / "ref"), str(folders / "cand"), "--margins", "speed=0.1"])
    shutil.rmtree(tmp_path / "empty")
