"""Cutting a run to smaller stop rules gives the run those rules make from the same seed (studies.cut)."""

import numpy as np
import pytest
import xarray as xr
import yaml
from conftest import COMPLIANCE, SLOW, SMALL, params

from hopperflow.output import run_dataset, write_atomic
from hopperflow.run import make_run
from hopperflow.studies import cut

FIXED = {**SMALL, "driving": {"mode": "fixed", "g": 0.003},
         "run": {"exits": 40, "transient_exits": 5, "clogs": 4, "sample_dt": 10.0, "max_time": 3.0e4}}
# (60 droplets at g = 0.003: four clogs within 3e4, about 5 steady exits between them)


def _dataset(cfg, packing):
    return run_dataset(make_run(params(cfg), packing).execute())


def _assert_prefix(cut_ds, short):
    """cut_ds holds what the shorter run holds, and ends where it ends."""
    for k in ("exit_time", "droplet_id", "droplet_radius", "steady"):
        assert np.array_equal(cut_ds[k].values, short[k].values), k
    for k in ("clog_time", "unclog_time", "clog_exits", "arch_size"):
        assert np.array_equal(cut_ds[k].values, short[k].values), k
    t = short.sample_time.values
    keep = t <= float(cut_ds.final_time)
    assert np.array_equal(cut_ds.sample_time.values, t[keep])
    for k in ("g", "A_excess", "A_out"):
        assert np.array_equal(cut_ds[k].values, short[k].values[keep]), k
    assert float(short.final_time) == float(cut_ds.final_time)
    assert np.array_equal(cut_ds.removal_time.values, short.removal_time.values, equal_nan=True)
    assert cut_ds.attrs["stop_reason"] == short.attrs["stop_reason"]


def test_cut_compliance_run_is_the_shorter_run(small_packing):
    long = _dataset({**COMPLIANCE, "run": {**COMPLIANCE["run"], "exits": 40}}, small_packing)
    short = _dataset({**COMPLIANCE, "run": {**COMPLIANCE["run"], "exits": 20}}, small_packing)
    c = cut.cut_run(long, 20)
    _assert_prefix(c, short)
    assert np.isfinite(long.removal_time.values).sum() > np.isfinite(c.removal_time.values).sum()
    assert yaml.safe_load(c.attrs["config"])["run"]["exits"] == 20
    assert "from run.exits = 40" in c.attrs["cut"] and "wall_seconds are the whole run's" in c.attrs["cut"]
    assert cut.cut_run(long, 40) is None  # no earlier than it ended: nothing to cut


def test_cut_adaptive_fast_forward_run_is_the_shorter_run(small_packing):
    # the low-rate scene: fast-forward jumps through its clogs, adaptive steps between them
    cfg = {**SLOW, "integrator": {**SLOW["integrator"], "step": "adaptive", "error_tol": 1e-3},
           "fastforward": {"enabled": True}, "run": {**SLOW["run"], "exits": 10, "max_time": 1.0e6}}
    long = _dataset(cfg, small_packing)
    assert long.attrs["stop_reason"] == "exits" and long.attrs["fastforward_jumps"] > 0
    short = _dataset({**cfg, "run": {**cfg["run"], "exits": 5}}, small_packing)
    _assert_prefix(cut.cut_run(long, 5), short)


@pytest.mark.parametrize("exits, clogs, ff", [(40, 2, False), (2, 4, False), (40, 2, True)])
def test_cut_fixed_run_stops_at_clogs_or_exits(small_packing, exits, clogs, ff):
    cfg = {**FIXED, "fastforward": {"enabled": ff}, "run": {**FIXED["run"], "max_time": 2.0e5 if ff else 3.0e4}}
    long = _dataset(cfg, small_packing)
    assert long.attrs["stop_reason"] == "clogs" and long.sizes["clog"] == 4
    assert (long.attrs["fastforward_jumps"] > 0) == ff
    short = _dataset({**cfg, "run": {**cfg["run"], "exits": exits, "clogs": clogs}}, small_packing)
    assert short.attrs["stop_reason"] == ("clogs" if exits == 40 else "exits")
    _assert_prefix(cut.cut_run(long, exits, clogs), short)


def test_cut_folder_copies_inputs_first_and_refuses_a_used_destination(small_packing, tmp_path):
    src = tmp_path / "src"
    (src / "configs" / "compliance").mkdir(parents=True)
    (src / "configs" / "compliance" / "a_seed1.yaml").write_text("x: 1\n")
    long = _dataset({**COMPLIANCE, "run": {**COMPLIANCE["run"], "exits": 40}}, small_packing)
    write_atomic(long, src / "runs" / "compliance" / "a_seed1.nc")
    write_atomic(long, src / "runs" / "compliance" / "simpic_a_seed1.nc")
    counts = cut.cut_folder(src, tmp_path / "dst", 20, 20, 5)
    assert counts == {"cut": 1, "whole": 1}
    dst = tmp_path / "dst"
    cfg, run = dst / "configs" / "compliance" / "a_seed1.yaml", dst / "runs" / "compliance" / "a_seed1.nc"
    assert run.stat().st_mtime > cfg.stat().st_mtime  # Snakemake sees the cut run as up to date
    with xr.open_dataset(run) as a:
        assert int(a.steady.sum()) == 20
    with xr.open_dataset(dst / "runs" / "compliance" / "simpic_a_seed1.nc") as b:
        assert int(b.steady.sum()) == 40  # an illustration keeps its own run
    with pytest.raises(SystemExit, match="exists"):
        cut.cut_folder(src, dst, 20, 20, 5)


def test_a_run_whose_stop_checks_fall_between_its_samples_is_refused_before_any_work(small_packing, tmp_path):
    cfg = {**COMPLIANCE, "run": {**COMPLIANCE["run"], "exits": 12, "sample_dt": 250.0}}  # 2500 steps a sample
    write_atomic(_dataset(cfg, small_packing), tmp_path / "src" / "runs" / "compliance" / "b_seed1.nc")
    with pytest.raises(SystemExit, match="2500 steps is above the 1000"):
        cut.cut_folder(tmp_path / "src", tmp_path / "dst", 6, 6, 2)
    assert not (tmp_path / "dst").exists()
