"""Whole runs (run.py): clogs and the arch, draining, seeds, the output file, packing checks, kill and resume,
the CLI."""

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import xarray as xr
import yaml
from conftest import COMPLIANCE, SMALL, assert_same_data, params

from hopperflow.output import run_dataset
from hopperflow.run import make_run, simulate


def test_fixed_g_at_small_g_clogs_and_records_the_arch(small_packing, tmp_path):
    p = params({**SMALL, "driving": {"mode": "fixed", "g": 0.003},
                "run": {"exits": 500, "clogs": 1, "transient_exits": 0, "max_time": 6e4}})
    ds = simulate(p, tmp_path / "clog.nc", packing=small_packing)
    assert ds.attrs["stop_reason"] == "clogs"
    assert ds.sizes["clog"] == 1
    size = int(ds.arch_size[0])
    assert 2 <= size <= 6  # w/d = 1.4: a few droplets span the exit
    ids = ds.arch_droplet_id.values[0, :size]
    assert (ids >= 0).all() and len(set(ids)) == size
    assert float(ds.unclog_time[0]) - float(ds.clog_time[0]) >= p.clog.quiet_time
    assert int(ds.clog_exits[0]) == ds.sizes["exit"]


def test_draining_without_replacement_records_what_is_left(small_packing, tmp_path):
    p = params({**SMALL, "driving": {"mode": "fixed", "g": 0.05},
                "run": {"replace": False, "exits": 1000, "transient_exits": 0, "max_time": 2e4}})
    ds = simulate(p, tmp_path / "drain.nc", packing=small_packing)
    left = int(ds.n_droplets_left)
    assert ds.attrs["stop_reason"] in ("empty", "clogged")
    assert left == 60 - ds.sizes["exit"] or ds.attrs["stop_reason"] == "clogged"
    assert (left == 0) == (ds.attrs["stop_reason"] == "empty")


def test_same_seed_gives_identical_files_and_another_seed_does_not(tmp_path):
    cfg = {**COMPLIANCE, "droplets": {"n": 40}, "packing": {"max_time": 500.0},
           "run": {**COMPLIANCE["run"], "exits": 15}}
    a = simulate(params(cfg), tmp_path / "a.nc")
    b = simulate(params(cfg), tmp_path / "b.nc")
    assert_same_data(xr.load_dataset(tmp_path / "a.nc"), xr.load_dataset(tmp_path / "b.nc"))
    c = simulate(params(cfg, run__seed=2), tmp_path / "c.nc")
    assert not np.array_equal(a.exit_time.values[:5], c.exit_time.values[:5])
    assert a.attrs["config"] == b.attrs["config"] and yaml.safe_load(a.attrs["config"])["run"]["seed"] == 1


def test_output_schema_has_units_names_and_provenance(small_packing, tmp_path):
    p = params({**COMPLIANCE, "run": {**COMPLIANCE["run"], "snapshot_times": [0.0, 100.0]}})
    simulate(p, tmp_path / "o.nc", packing=small_packing)
    ds = xr.open_dataset(tmp_path / "o.nc", engine="netcdf4")
    for name in list(ds.data_vars) + ["sample_time", "snapshot_time", "exit"]:
        assert ds[name].attrs.get("units") and ds[name].attrs.get("long_name"), name
    for key in ("config", "seed", "hopperflow_version", "git_commit", "numpy_version", "numba_version",
                "python_version", "Conventions", "history", "references", "stop_reason", "transient_end_time"):
        assert key in ds.attrs
    assert ds.sizes["snapshot"] == 2 and ds.sizes["slot"] == 60
    assert (np.diff(ds.exit_time.values) >= 0).all()
    assert ds.steady.values.sum() == 40 and ds.attrs["stop_reason"] == "exits"
    # sampled every sample_dt from t = 0
    assert np.allclose(np.diff(ds.sample_time.values), 10.0)
    ds.close()


def test_packing_mismatch_is_refused(small_packing):
    from hopperflow.params import ConfigError

    with pytest.raises(ConfigError, match="droplets.n"):
        make_run(params({**SMALL, "droplets": {"n": 61}}), small_packing)


def _cli(*args, **kw):
    env = dict(os.environ, HOPPERFLOW_NO_PROGRESS="1")
    return subprocess.Popen([sys.executable, "-m", "hopperflow", *args], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, **kw)


def test_kill_and_resume_gives_an_identical_file(small_packing, tmp_path):
    cfg = {**COMPLIANCE, "run": {"exits": 60, "transient_exits": 10, "sample_dt": 10.0, "checkpoint_every_s": 0.0}}
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(cfg))
    ref = tmp_path / "ref.nc"
    out = tmp_path / "run.nc"
    assert _cli("simulate", str(tmp_path / "c.yaml"), "-o", str(ref), "--packing", str(small_packing),
                "--quiet").wait(timeout=300) == 0
    proc = _cli("simulate", str(tmp_path / "c.yaml"), "-o", str(out), "--packing", str(small_packing), "--quiet")
    ck = tmp_path / "run.nc.ckpt"
    deadline = time.time() + 120
    while time.time() < deadline and not ck.exists():
        time.sleep(0.05)
    time.sleep(1.0)  # let it get further than the first checkpoint
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert ck.exists() and not out.exists()
    assert _cli("simulate", str(tmp_path / "c.yaml"), "-o", str(out), "--packing", str(small_packing),
                "--quiet").wait(timeout=300) == 0
    assert not ck.exists()
    assert_same_data(xr.load_dataset(ref), xr.load_dataset(out))


def test_cli_reports_bad_config_without_running(tmp_path):
    (tmp_path / "bad.yaml").write_text("driving: {rate: -1}\n")
    proc = _cli("simulate", str(tmp_path / "bad.yaml"), "-o", str(tmp_path / "x.nc"))
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 2 and b"driving.rate = -1" in err and b"> 0" in err
    assert not (tmp_path / "x.nc").exists()


def test_run_dataset_of_a_fresh_run_is_well_formed(small_packing):
    run = make_run(params(COMPLIANCE), small_packing)
    run.stop_reason = None
    run.packing_source = "test"
    ds = run_dataset(run)
    assert ds.sizes["exit"] == 0 and ds.attrs["stop_reason"] == "unfinished"
