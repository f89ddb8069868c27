"""Adaptive explicit steps (integrate.advance_adaptive): the error control against analytic solutions, the
stability cap, the integer clock and its grids, determinism and checkpoints, the settings' validation."""

import math
import re

import numpy as np
import pytest
from conftest import COMPLIANCE, SMALL, assert_same_data, free_engine, params

from hopperflow import checkpoint as ckpt
from hopperflow.output import run_dataset
from hopperflow.params import ConfigError
from hopperflow.run import make_run
from hopperflow.stability import dt_limit, step_cap
from hopperflow.state import C_DT, C_SPAN, I_LEVEL, S_ESTIMATES, S_REJECTS, S_STEPS, TICKS_PER_DT

R1, R2, D0 = 1.0, 0.8, 1.0


def _pair_engine(**dotted):
    return free_engine([[0.0, 0.0], [D0, 0.0]], [R1, R2], integrator__step="adaptive", **dotted)


def _pair_overlap(t):
    """Two overlapping droplets relax as u(t) = u0 exp(-lambda t) (test_integrate's analytic solution)."""
    s = R1 + R2
    lam = (R1**2 + R2**2) / (s * ((R1**2 + 1) * (R2**2 + 1) - 1))
    return (s - D0) * math.exp(-lam * t)


def _overlap_error(e):
    return abs((R1 + R2 - (e.pos[1, 0] - e.pos[0, 0])) - _pair_overlap(e.time))


@pytest.mark.parametrize("viscous, tols, gain", [("exact", (1e-6, 1e-8), 10.0), ("lagged", (1e-3, 1e-5), 4.0)])
def test_the_error_follows_the_tolerance_on_pair_relaxation(viscous, tols, gain):
    """The global error after T is at most the pairs taken times the tolerance, and falls with it.  Exact
    solve (rk4, local error ~ h^5): about as the tolerance (measured: 4.6e-7, 2.4e-8).  Lagged velocities: their
    first-order lag makes the local error ~ h^2 and the global one ~ sqrt(tolerance) (measured: 1.1e-3, 1.3e-4);
    an estimate blind to the lag would leave that error where it is as the tolerance falls."""
    errs, pairs = [], []
    for tol in tols:
        e = _pair_engine(integrator__viscous=viscous, integrator__error_tol=tol, integrator__tol=1e-14)
        e.advance(e.grid_ticks(8.0))
        assert e.time == pytest.approx(8.0, abs=1e-12)
        errs.append(_overlap_error(e))
        pairs.append(e.stats[S_ESTIMATES])
        assert errs[-1] <= e.stats[S_ESTIMATES] * tol
    assert errs[0] > gain * errs[1]
    assert pairs[0] < pairs[1]  # a tighter tolerance takes more, shorter steps


def test_the_compliance_drive_is_integrated_to_the_tolerance():
    """A lone droplet under g(t) = ln(1 + c t) (nothing flows out): x(T) - x(0) = ((1 + cT) ln(1 + cT) - cT) / c,
    c = s r a0 (test_integrate's analytic solution), with the steps chosen by the error of the time-dependent g."""
    p0 = params({"hopper": {"channel_width": 400.0}, "driving": {"rate": 1.0, "stiffness": 0.1}})
    c = p0.driving.stiffness * p0.driving.rate * p0.a0
    T = 20.0
    exact = ((1 + c * T) * math.log1p(c * T) - c * T) / c
    errs = []
    for tol in (1e-6, 1e-8):
        e = free_engine([[0.0, 0.0]], [1.0], driving__mode="compliance", driving__rate=1.0, driving__stiffness=0.1,
                        integrator__step="adaptive", integrator__error_tol=tol)
        x0 = e.pos[0, 0]
        e.advance(e.grid_ticks(T))
        errs.append(abs(e.pos[0, 0] - x0 - exact))
        assert errs[-1] <= e.stats[S_ESTIMATES] * tol
    # measured 7.6e-9 and 1.2e-9: rk4 on a smooth g(t) is far inside both (the steps here are capped by the
    # neighbour list at the droplet's speed, up to g = 2), and still falls with the tolerance
    assert errs[1] < errs[0] / 3


def test_slow_motion_grows_the_step_to_the_stability_cap_and_no_further():
    """A lone droplet at speed g: no error to control, so the step grows to the cap, the largest power of two
    of ticks whose half is at most 0.9 of the smallest droplet's stability limit (and of dt_max)."""
    e = free_engine([[0.0, 0.0]], [1.0], driving__g=1e-3, integrator__step="adaptive")
    p = e.p
    q = e.ctrl[C_DT]
    assert q == p.integrator.dt / TICKS_PER_DT
    cap = step_cap(p, e.rad[:1])
    assert cap == pytest.approx(0.9 * dt_limit("rk4", 0.7, "linear"), rel=0.05)  # smallest radius 1 - 3 x 0.1
    span = int(e.ctrl[C_SPAN])
    assert (span // 2) * q <= cap < span * q
    e.advance(e.grid_ticks(200.0))
    assert int(e.info[I_LEVEL]) == span // 2
    assert e.pos[0, 0] + 1000.0 == pytest.approx(1e-3 * 200.0, rel=1e-9)
    # fixed dt = 0.1 would take 2000 steps; the pairs take 2 plus one estimate each
    assert e.stats[S_STEPS] + e.stats[S_ESTIMATES] < 2000 / 4
    capped = free_engine([[0.0, 0.0]], [1.0], driving__g=1e-3, integrator__step="adaptive", integrator__dt_max=0.2)
    capped.advance(capped.grid_ticks(50.0))
    assert int(capped.info[I_LEVEL]) * q == pytest.approx(0.2)  # dt_max itself: a power of two of ticks


def test_a_tight_tolerance_shrinks_the_step_with_rejections_and_it_grows_back():
    """Lagged velocities at a tight tolerance: the first pairs (long step dt) are rejected and the steps shrink
    below dt / 2; once the pair has relaxed (nothing left to lag) they grow back past it."""
    e = _pair_engine(integrator__viscous="lagged", integrator__error_tol=1e-6)
    e.advance(e.grid_ticks(0.5))
    assert e.stats[S_REJECTS] > 0 and int(e.info[I_LEVEL]) < TICKS_PER_DT // 2
    e.advance(e.grid_ticks(60.0))
    assert int(e.info[I_LEVEL]) > TICKS_PER_DT // 2


def test_an_exit_is_interpolated_within_the_short_step_that_carries_it():
    """A lone droplet on the axis of a wide exit moves at speed g: its centre crosses x = 0 at -x0 / g, which
    linear interpolation within any step gives to rounding, whatever the step the controller chose."""
    from hopperflow.engine import Engine

    p = params({"hopper": {"exit_width": 4.0, "channel_width": 20.0}, "driving": {"mode": "fixed", "g": 0.01},
                "integrator": {"step": "adaptive"}})
    x0 = -3.3
    e = Engine(p, np.array([[x0, 0.0]]), np.array([1.0]), np.arange(1), np.random.default_rng(0))
    exits = e.advance(e.grid_ticks(400.0))
    assert len(exits) == 1 and exits[0][1] == 0
    assert exits[0][0] == pytest.approx(-x0 / 0.01, rel=1e-9)
    assert int(e.info[I_LEVEL]) == int(e.ctrl[C_SPAN]) // 2  # long steps: the crossing fell inside one


def test_a_long_step_leaving_the_neighbour_list_rebuilds_it_and_never_accepts_a_stale_pair():
    """A droplet that has crept nearly half a skin since the list was built and is faster than the last speed
    seen (as after an avalanche starts): the pair's long step leaves the list's safe region.  The list is
    rebuilt and the pair redone; the droplet moves at its speed, and no pair is accepted from buffers the
    short steps did not fill."""
    from hopperflow.state import C_SKIN, I_VMAX, S_FLOORED, S_REBUILDS

    e = free_engine([[0.0, 0.0]], [1.0], driving__g=1.0, integrator__step="adaptive")
    e.advance(e.grid_ticks(0.2))
    q, half_skin = e.ctrl[C_DT], 0.5 * e.ctrl[C_SKIN]
    for ticks in (2, 32):
        e.nb.ref[0, 0] = e.pos[0, 0] - (half_skin - 1.5 * q)
        e.info[I_VMAX] = 0.0
        x0, t0, builds = e.pos[0, 0], e.time, e.stats[S_REBUILDS]
        e.advance(ticks)
        assert e.pos[0, 0] - x0 == pytest.approx(e.time - t0, rel=1e-9)  # speed g = 1
        assert e.stats[S_REBUILDS] > builds
    assert e.stats[S_FLOORED] == 0


def test_the_longest_pair_is_checkpointed_with_the_run(small_packing):
    """The cap comes from the radii at the start, which a resumed run's droplets need not share."""
    e = make_run(params(ADAPTIVE), small_packing).e
    st = e.state()
    e2 = make_run(params(ADAPTIVE), small_packing).e
    e2.ctrl[C_SPAN] = 2
    e2.restore(st)
    assert e2.ctrl[C_SPAN] == e.ctrl[C_SPAN]


ADAPTIVE = {**COMPLIANCE, "integrator": {**SMALL["integrator"], "step": "adaptive", "error_tol": 1e-3},
            "run": {"exits": 40, "transient_exits": 10, "snapshot_times": [33.3, 250.0]}}


def test_samples_snapshots_and_exits_stay_on_their_grids(small_packing):
    p = params(ADAPTIVE)
    run = make_run(p, small_packing).execute()
    t = np.asarray(run.rec.sample_time)
    # ticks x (dt / 16) is the float fixed steps give (steps x dt): the same grid to the last bit
    every = round(p.run.sample_dt / p.integrator.dt)
    assert t.size > 20 and np.array_equal(t, (np.arange(t.size) * every) * p.integrator.dt)
    # snapshot times are rounded to whole dt, as with fixed steps
    assert np.allclose(run.rec.snap_time, [33.3, 250.0], atol=1e-9)
    ex = np.asarray(run.rec.exit_time)
    assert ex.size >= 50 and np.all(np.diff(ex) >= 0) and ex[-1] <= run.e.time
    assert run.e.stats[S_ESTIMATES] > 0


def test_same_seed_same_file_and_a_checkpoint_resumes_bit_for_bit(small_packing, tmp_path):
    p = params(ADAPTIVE)
    whole = make_run(p, small_packing).execute()
    again = make_run(p, small_packing).execute()
    for r in (whole, again):
        r.packing_source = "test"
    assert_same_data(run_dataset(whole), run_dataset(again))
    ck = tmp_path / "c.ckpt"
    calls = [0]

    def save_once(run):
        calls[0] += 1
        if calls[0] == 7:
            ckpt.save(run, ck, "k")

    make_run(p, small_packing).execute(checkpoint=save_once)
    resumed = make_run(p, small_packing)
    ckpt.restore(resumed, ckpt.load(ck, "k"))
    assert 0 < resumed.e.step < whole.e.step and resumed.e.step % TICKS_PER_DT == 0
    resumed.execute()
    resumed.packing_source = "test"
    assert_same_data(run_dataset(whole), run_dataset(resumed))


def test_fixed_steps_are_what_they_were(small_packing):
    """The default is fixed steps: one tick per dt, no estimates (the bit-identical files of the fixed mode are
    checked by the run and checkpoint tests)."""
    run = make_run(params(COMPLIANCE, run__exits=10, run__transient_exits=5), small_packing).execute()
    assert run.e.ticks_per_dt == 1 and run.e.stats[S_ESTIMATES] == 0 and run.e.dt == 0.1


@pytest.mark.parametrize("over, words", [
    ({"integrator.error_tol": 1e-4}, "integrator.error_tol = 0.0001: read only with integrator.step: adaptive"),
    ({"integrator.dt_max": 0.5}, "integrator.dt_max = 0.5: read only with integrator.step: adaptive"),
    ({"integrator.step": "adaptive", "integrator.dt_max": 0.05}, "integrator.dt_max = 0.05: must be >= integrator.dt"),
    ({"integrator.step": "adaptive", "integrator.error_tol": 0.0},
     "integrator.error_tol = 0.0: out of range: allowed in [1e-9, 1]"),
    ({"integrator.step": "adapt"}, "integrator.step"),
])
def test_bad_adaptive_settings_are_refused_by_name(over, words):
    with pytest.raises(ConfigError, match=re.escape(words)):
        params(None, **{k.replace(".", "__"): v for k, v in over.items()})
