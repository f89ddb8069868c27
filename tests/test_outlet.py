"""The outlet beyond the exit (hopper.outlet_length, hopper.outlet_walls; docs/model.md, "Geometry").

A droplet past the exit line keeps every interaction until its centre passes
x = outlet_length d; it is counted once, when its centre crosses x = 0; the
outflow area counts it whole from the moment it is wholly past the line; the
run file records when it was removed.  Default (length 0): removed once
wholly out, as before the outlet existed.
"""

import math

import numpy as np
import pytest
from conftest import SMALL, _contacts, _forces, params

from hopperflow.driving import cap_area
from hopperflow.engine import Engine
from hopperflow.hopper import Hopper, removable, wall_distance, wall_force
from hopperflow.params import ConfigError
from hopperflow.run import make_run, simulate
from hopperflow.viscous import lagged_velocities

OUTLET = {"hopper": {**SMALL["hopper"], "outlet_length": 5.0, "outlet_walls": True}}


def _geom(**hopper):
    return Hopper.from_params(params({"hopper": {"exit_width": 1.4, **hopper}})).as_array()


def test_outlet_walls_push_inward_continue_the_corner_and_end_at_the_outlet():
    g = _geom(outlet_length=5.0, outlet_walls=True)
    hw, R = 1.4, 1.0  # w/2 = 0.7 d = 1.4 at d = 2
    for x in (0.0, 1.0, 9.9):
        fx, fy, side = wall_force(x, hw - 0.4, R, g)  # 0.4 from the upper wall
        assert fx == 0.0 and fy == pytest.approx(-(1.0 - 0.4 / R)) and side == 1
        fx, fy, side = wall_force(x, -(hw - 0.4), R, g)
        assert fx == 0.0 and fy == pytest.approx(1.0 - 0.4 / R) and side == 2
        assert wall_distance(x, hw - 0.4, g) == pytest.approx(0.4)
    # across the exit corner the push is continuous: corner obstacle behind, wall ahead
    a = np.array(wall_force(-1e-9, hw - 0.4, R, g)[:2])
    b = np.array(wall_force(1e-9, hw - 0.4, R, g)[:2])
    assert np.allclose(a, b, atol=1e-8)
    # beyond the outlet's end (x = 10) only its end point pushes
    fx, fy, _ = wall_force(10.3, hw - 0.4, R, g)
    assert fx > 0.0 and fy < 0.0
    assert wall_force(12.0, hw - 0.4, R, g)[2] == 0
    # no outlet walls: past the exit nothing but the corner pushes
    g0 = _geom(outlet_length=5.0)
    assert wall_force(1.5, hw - 0.4, R, g0)[2] == 0
    assert wall_force(0.3, hw - 0.4, R, g0)[2] == 1  # the corner, 0.5 away


def test_removal_needs_wholly_out_and_past_the_outlets_end():
    g0, g5 = _geom(), _geom(outlet_length=5.0)
    assert not removable(0.99, 1.0, g0) and removable(1.01, 1.0, g0)  # default: wholly past x = 0
    assert not removable(9.9, 1.0, g5) and removable(10.1, 1.0, g5)  # 5 d = 10 length units
    g_short = _geom(outlet_length=0.1)  # an outlet shorter than a radius: wholly out still needed
    assert not removable(0.5, 1.0, g_short) and removable(1.01, 1.0, g_short)


def test_outlet_walls_need_a_length():
    with pytest.raises(ConfigError, match="hopper.outlet_walls"):
        params({"hopper": {"outlet_walls": True}})
    with pytest.raises(ConfigError, match="hopper.outlet_length"):
        params({"hopper": {"outlet_length": -1.0}})


def _pair(outlet: bool):
    """A droplet at the exit and an exited one overlapping it from the outlet side."""
    p = params({**SMALL, **(OUTLET if outlet else {}), "driving": {"mode": "fixed", "g": 0.01}})
    e = Engine(p, np.array([[-0.6, 0.0], [1.2, 0.0]]), np.array([1.0, 1.0]), np.arange(2), np.random.default_rng(0))
    e.exited[1] = 1
    return e


def test_a_droplet_in_the_outlet_keeps_its_contacts_and_its_drag():
    e = _pair(outlet=True)
    m, _ = _forces(e)
    assert m == 1  # the exited droplet still touches the one behind it
    assert e.work.F[0, 0] < 0.0 < e.work.F[1, 0]  # and pushes it back
    e.advance(1)
    assert e.n == 2 and not e.removed  # still in play
    # lagged viscous coupling: the droplet behind is dragged by the one ahead
    e.vel[:2] = [[0.0, 0.0], [0.5, 0.0]]
    v_dragged = _lagged_v0(e)
    e.vel[1] = 0.0
    assert v_dragged > _lagged_v0(e)
    # the same pair without an outlet: the exited droplet is wholly out after a step, and leaves
    e0 = _pair(outlet=False)
    e0.advance(1)
    assert e0.n == 2 and e0.removed and e0.removed[0][1] == 1  # replaced at the back, id 1 removed


def _lagged_v0(e):
    _contacts(e, g=0.01, lag=True)
    v = np.zeros((e.n, 2))
    lagged_velocities(e.work.F, e.work.S, e.rad, e.n, e.work.nc, v)
    return v[0, 0]


def _checked_run(p, small_packing, monkeypatch):
    """A run whose every removal and step end is checked against the outlet's rule."""
    run = make_run(p, small_packing)
    end = p.hopper.outlet_length * p.diameter
    original = Engine._remove_exited
    seen = []

    def checked(self):
        due = [i for i in range(self.n) if removable(self.pos[i, 0], self.rad[i], self.geom)]
        assert due and all(self.pos[i, 0] > end and self.pos[i, 0] - self.rad[i] > 0 for i in due)
        assert all(self.exited[i] == 1 for i in due)  # counted before it leaves
        seen.extend(int(self.ids[i]) for i in due)
        original(self)
        assert not any(removable(self.pos[i, 0], self.rad[i], self.geom) for i in range(self.n))

    monkeypatch.setattr(Engine, "_remove_exited", checked)
    return run, seen


@pytest.mark.parametrize("hopper", [OUTLET["hopper"], {**SMALL["hopper"], "outlet_length": 3.0}])
def test_outlet_run_removes_at_the_end_counts_once_and_keeps_a_out_exact(small_packing, monkeypatch, hopper):
    p = params({**SMALL, "hopper": hopper, "driving": {"mode": "fixed", "g": 0.05},
                "run": {"exits": 60, "transient_exits": 0, "max_time": 4e3}})
    run, removed = _checked_run(p, small_packing, monkeypatch)
    run.execute()
    e, r = run.e, run.rec
    assert len(r.exit_id) == len(set(r.exit_id)) >= 60  # every exit once
    assert removed == r.removal_id and set(removed) <= set(r.exit_id)  # removed only after exiting
    in_outlet = {int(e.ids[i]) for i in range(e.n) if e.exited[i]}
    assert set(r.exit_id) == set(removed) | in_outlet  # each exited droplet is removed or still in the outlet
    assert any(e.pos[i, 0] > 2.0 for i in range(e.n))  # the outlet holds droplets wholly past the line
    # A_out: removed area + what lies beyond the exit line (whole disks in the outlet, segments)
    _, _, a_out = e.driving()
    beyond = math.fsum(cap_area(x, R) for x, R in zip(e.pos[: e.n, 0], e.rad[: e.n]))
    assert a_out == pytest.approx(sum(e.a_removed) + beyond, rel=1e-12)
    # the file: each exit's removal time, after its exit; NaN for those still in the outlet
    ds = _dataset(run)
    t_rm = ds.removal_time.values
    done = np.isfinite(t_rm)
    assert (t_rm[done] > ds.exit_time.values[done]).all()
    assert set(ds.droplet_id.values[~done].tolist()) == in_outlet
    # at g = 0.05 a free droplet crosses the outlet (from x = 0 to its end) in about L d / g
    lag = np.median(t_rm[done] - ds.exit_time.values[done])
    assert 0.5 * hopper["outlet_length"] * 2.0 / 0.05 < lag < 3.0 * hopper["outlet_length"] * 2.0 / 0.05


def _dataset(run):
    from hopperflow.output import run_dataset

    return run_dataset(run)


def test_default_outlet_removes_as_soon_as_wholly_out(small_packing):
    p = params({**SMALL, "driving": {"mode": "fixed", "g": 0.05},
                "run": {"exits": 30, "transient_exits": 0, "max_time": 4e3}})
    run = make_run(p, small_packing).execute()
    ds = _dataset(run)
    done = np.isfinite(ds.removal_time.values)
    lag = ds.removal_time.values[done] - ds.exit_time.values[done]
    # from the centre crossing to wholly out: about R / (speed at the exit), never more than a few R / g
    assert (lag > 0).all() and np.median(lag) < 3.0 * 1.0 / 0.05
    assert not any(run.e.exited[: run.e.n] & (run.e.pos[: run.e.n, 0] - run.e.rad[: run.e.n] > 0))


def test_draining_with_an_outlet_counts_the_outlet_as_present(small_packing, tmp_path):
    p = params({**SMALL, **OUTLET, "driving": {"mode": "fixed", "g": 0.05},
                "run": {"replace": False, "exits": 1000, "transient_exits": 0, "max_time": 2e4}})
    ds = simulate(p, tmp_path / "drain.nc", packing=small_packing)
    left = int(ds.n_droplets_left)
    assert ds.attrs["stop_reason"] in ("empty", "clogged")
    removed = int(np.isfinite(ds.removal_time.values).sum())
    assert left == 60 - removed  # N counts the hopper and the outlet together
    assert (left == 0) == (ds.attrs["stop_reason"] == "empty")


def test_a_clog_with_outlet_walls_has_its_arch_behind_the_exit(small_packing, tmp_path):
    p = params({**SMALL, **OUTLET, "driving": {"mode": "fixed", "g": 0.003},
                "run": {"exits": 500, "clogs": 1, "transient_exits": 0, "max_time": 6e4}})
    run = make_run(p, small_packing)
    seen = []
    original = type(run).check_clog

    def check(self):
        e = self.e
        before = {int(e.ids[i]): float(e.pos[i, 0]) for i in range(e.n)}
        got = original(self)
        if got:
            seen.append([before[i] for i in self.rec.arch_ids[-1]])
        return got

    run.check_clog = check.__get__(run)
    run.execute()
    assert run.stop_reason == "clogs" and seen
    assert 2 <= len(seen[0]) <= 6 and all(x < 0.0 for x in seen[0])  # the arch droplets are behind the exit line


def test_outlet_keys_leave_the_packing_alone(small_packing):
    p = params({**SMALL, **OUTLET})
    run = make_run(p, small_packing)  # the packing made without an outlet fits a run with one
    assert run.e.hopper.outlet_end == pytest.approx(10.0) and run.e.hopper.outlet_walls


def test_drain_window_rates_count_droplets_left_by_removal():
    import xarray as xr

    from hopperflow.analysis.observables import discharge_rates

    def run(removals, exits):  # a drained run's removal times (NaN: an exited droplet still in the outlet)
        return xr.Dataset({"removal_time": ("exit", np.r_[removals, np.full(exits - len(removals), np.nan)])})

    # 10 droplets removed one per time unit from t = 1: 10 -> 6 left takes 4 units after t = 0 ... 5
    rates = discharge_rates(run(np.arange(1.0, 11.0), 10), 10, (10, 6, 2, 0))
    assert rates[0] == pytest.approx(4 / 4.0) and rates[1] == pytest.approx(4 / 4.0)
    assert np.isnan(discharge_rates(run(np.arange(1.0, 4.0), 5), 10, (10, 6, 2))[1])  # never got to 2 left


def test_scene_study_runs_end_to_end_on_a_tiny_hopper(monkeypatch):
    from hopperflow.studies import outlet

    monkeypatch.setattr(outlet, "SCENE_ENGINE", {**outlet.SCENE_ENGINE, "droplets": {"n": 30},
                                                 "hopper": {"exit_width": 1.4, "channel_width": 5.0},
                                                 "packing": {"max_time": 300.0}})
    monkeypatch.setattr(outlet, "SCENE_POINTS", {
        "<g>": ({"mode": "compliance", "rate": 3e-2, "stiffness": 1e-3}, {"exits": 8, "transient_exits": 4,
                                                                         "max_time": 2e3}),
        "P_clog": ({"mode": "fixed", "g": 0.01}, {"exits": 20, "transient_exits": 2, "clogs": 2, "max_time": 2e3})})
    rows = []
    table = outlet.scenes(2, rows.append)
    assert len(rows) == 2 and table == rows[-1] and table.count("\n") == 3
    assert "nan" not in table.splitlines()[2]  # <g> is measured with and without the outlet


def test_removals_are_recorded_when_a_run_stops_off_its_chunk_grid(small_packing):
    p = params({**SMALL, "driving": {"mode": "fixed", "g": 0.05},
                "run": {"exits": 10**6, "transient_exits": 0, "max_time": 1295.0, "sample_dt": 100.0}})
    run = make_run(p, small_packing).execute()
    e = run.e
    assert run.stop_reason == "max_time" and e.step % run.chunk != 0
    gone = set(run.rec.exit_id) - {int(e.ids[i]) for i in range(e.n)}
    assert gone and gone == set(run.rec.removal_id)
