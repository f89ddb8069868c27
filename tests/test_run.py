"""Whole runs: outflow bookkeeping, blocked exit, replacement, clogs, output, resume."""

import math
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import xarray as xr
import yaml
from conftest import SMALL, assert_same_data, params

from hopperflow.driving import cap_area
from hopperflow.output import run_dataset
from hopperflow.placement import wall_limit_x
from hopperflow.engine import Engine, SimulationError
from hopperflow.run import make_run, simulate

COMPLIANCE = {**SMALL, "driving": {"mode": "compliance", "rate": 1e-2, "stiffness": 1e-3},
              "run": {"exits": 40, "transient_exits": 10, "sample_dt": 10.0}}


def test_outflow_area_is_removed_area_plus_straddling_segments(small_packing):
    """At every check A_out = sum of pi R^2 over removed droplets + segments beyond x = 0."""
    p = params(COMPLIANCE)
    run = make_run(p, small_packing)
    e = run.e
    present0 = set(e.ids[: e.n].tolist())
    radius_of = dict(zip(e.ids[: e.n].tolist(), e.rad[: e.n].tolist()))
    checks = 0
    while len(run.rec.exit_time) < 30:
        for t, did, R in e.advance(50):
            run._on_exit(t, did, R)
        radius_of.update(zip(e.ids[: e.n].tolist(), e.rad[: e.n].tolist()))
        present = set(e.ids[: e.n].tolist())
        removed = (present0 | set(radius_of)) - present
        a_removed = math.fsum(math.pi * radius_of[i] ** 2 for i in removed)
        segs = math.fsum(cap_area(x, R) for x, R in zip(e.pos[: e.n, 0], e.rad[: e.n]))
        g, a_exc, a_out = e.driving()
        assert a_out == pytest.approx(a_removed + segs, rel=1e-13, abs=1e-12)
        assert a_exc == pytest.approx(p.driving.rate * p.a0 * e.time - a_out, rel=1e-13, abs=1e-12)
        assert g == pytest.approx(math.log1p(p.driving.stiffness * a_exc), rel=1e-13, abs=1e-15)
        checks += 1
    assert checks > 10 and len(removed) > 20


def test_blocked_exit_gives_the_pure_ramp(small_packing, tmp_path):
    """Nothing leaves a closed hopper: g(t) = ln(1 + s r a0 t) exactly."""
    p = params({**COMPLIANCE, "hopper": {**SMALL["hopper"], "exit_blocked": True},
                "run": {"max_time": 3000.0, "sample_dt": 10.0}})
    ds = simulate(p, tmp_path / "blocked.nc", packing=small_packing)
    t = ds.time.values
    s, r, a0 = p.driving.stiffness, p.driving.rate, p.a0
    assert ds.sizes["exit"] == 0 and (ds.A_out.values == 0).all()
    # exact up to the last-bit difference between numba's and numpy's log1p
    np.testing.assert_allclose(ds.g.values, np.log1p(s * (r * a0 * t)), rtol=1e-15, atol=0)
    assert np.array_equal(ds.A_excess.values, r * a0 * t)
    assert ds.attrs["stop_reason"] == "max_time" and float(ds.final_time) == 3000.0


def test_replacement_never_creates_an_overlap(small_packing, monkeypatch):
    p = params({**COMPLIANCE, "driving": {"mode": "fixed", "g": 0.05}, "run": {"exits": 80, "transient_exits": 0}})
    run = make_run(p, small_packing)
    e = run.e
    hop = e.hopper
    original = Engine._put
    placed = []

    def checked_put(self, i, x, y, R, did):
        original(self, i, x, y, R, did)
        others = np.arange(self.n) != i
        d = np.hypot(self.pos[: self.n][others, 0] - x, self.pos[: self.n][others, 1] - y)
        assert (d >= self.rad[: self.n][others] + R - 1e-12).all()
        assert abs(y) <= hop.half_channel - R + 1e-12 and x <= wall_limit_x(hop, R, y) + 1e-12
        placed.append(did)

    monkeypatch.setattr(Engine, "_put", checked_put)
    run.execute()
    assert len(placed) >= 70 and e.n == 60  # the last exits may not be wholly out yet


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
    cfg = {**COMPLIANCE, "droplets": {"n": 40}, "packing": {"max_time": 500.0}, "run": {**COMPLIANCE["run"], "exits": 15}}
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
    for name in list(ds.data_vars) + ["time", "snapshot_time"]:
        assert ds[name].attrs.get("units") and ds[name].attrs.get("long_name"), name
    for key in ("config", "seed", "hopperflow_version", "git_commit", "stop_reason", "transient_end_time"):
        assert key in ds.attrs
    assert ds.sizes["snapshot"] == 2 and ds.sizes["slot"] == 60
    assert (np.diff(ds.exit_time.values) >= 0).all()
    assert ds.steady.values.sum() == 40 and ds.attrs["stop_reason"] == "exits"
    # sampled every sample_dt from t = 0
    assert np.allclose(np.diff(ds.time.values), 10.0)
    ds.close()


def test_blow_up_stops_with_a_message_and_leaves_no_file(small_packing, tmp_path):
    p = params({**SMALL, "driving": {"mode": "fixed", "g": 1.0},
                "integrator": {"dt": 2.5, "viscous": "lagged", "allow_unstable_dt": True},
                "run": {"max_time": 100.0}})
    out = tmp_path / "boom.nc"
    with pytest.raises(SimulationError) as err:
        simulate(p, out, packing=small_packing)
    msg = str(err.value)
    assert "droplet" in msg and "t = " in msg and "step" in msg and "stability limit" in msg
    assert not out.exists() and not (tmp_path / "boom.nc.ckpt").exists()


@pytest.mark.parametrize("method,law", [("rk4", "linear"), ("rk2", "linear"), ("euler", "inverse")])
def test_dt_above_the_stability_limit_is_refused_with_the_bound(small_packing, method, law):
    from hopperflow.params import ConfigError
    from hopperflow.stability import dt_limit

    p = params({**SMALL, "hopper": {**SMALL["hopper"], "wall_force": law}, "integrator": {"method": method}})
    rmin = 1.0 * (1 - 3 * 0.1)  # the smallest radius the distribution can draw
    limit = dt_limit(method, rmin, law)
    ds = xr.load_dataset(small_packing)
    pos, rad = np.stack([ds.x.values, ds.y.values], 1), ds.radius.values

    def engine(dt):
        return Engine(p.replace({"integrator.dt": dt}), pos, rad, ds.droplet_id.values, np.random.default_rng(0))

    engine(0.999 * limit)  # just below: accepted
    with pytest.raises(ConfigError) as err:
        engine(1.01 * limit)
    assert f"{limit:.4g}" in str(err.value) and "integrator.dt" in str(err.value)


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
