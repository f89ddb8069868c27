"""Fast-forward through slow stretches (implicit.py): the backward-Euler map, bookkeeping, hand-back, resume."""

import math

import numpy as np
import pytest
from conftest import SMALL, assert_same_data, params

from hopperflow import implicit
from hopperflow.driving import excess_for_g
from hopperflow.output import run_dataset
from hopperflow.engine import Engine
from hopperflow.run import make_run
from hopperflow.state import S_STEPS

# a low-rate compliance run on the 60-droplet packing: long stretches with no exit
SLOW = {**SMALL, "driving": {"mode": "compliance", "rate": 1e-3, "stiffness": 1e-4},
        "run": {"exits": 15, "transient_exits": 5, "sample_dt": 10.0, "max_time": 4.0e4}}


def test_implicit_step_of_a_lone_droplet_is_the_exact_backward_euler_map():
    """A droplet pressed on the closed exit relaxes linearly: x' = -lam (x - x_eq), lam = F0/(b_plate R^3).

    Backward Euler maps x0 - x_eq to (x0 - x_eq)/(1 + lam h) exactly; at h = 50/lam (over 100 times the
    explicit RK4 limit) the step must land there and be stable.
    """
    R, g = 0.8, 0.05
    p = params({"hopper": {"exit_blocked": True}, "droplets": {"n": 1}, "driving": {"mode": "fixed", "g": g},
                "run": {"max_time": 1e9}})
    e = Engine(p, np.array([[-R, 0.3]]), np.array([R]), np.arange(1), np.random.default_rng(0), blocked=True)
    lam = 1.0 / R**3
    x_eq = -R * (1.0 - g * R * R)
    nsteps = int(round(50.0 / lam / e.dt))
    h = nsteps * e.dt
    code, err, _ = e.implicit_step(nsteps, p.fastforward)
    assert code == implicit.BE_CONVERGED
    x1 = e.iwork.x1[0]
    assert x1[0] - x_eq == pytest.approx((-R - x_eq) / (1.0 + lam * h), rel=1e-6)
    assert x1[1] == pytest.approx(0.3, abs=1e-12)  # no force across
    e.accept_implicit(nsteps)
    assert e.step == nsteps and e.time == nsteps * e.dt
    assert e.vel[0, 0] == pytest.approx((x1[0] + R) / h)
    assert err == pytest.approx(0.5 * h * abs(e.vel[0, 0]), rel=1e-12)  # v0 was 0


def test_a_rejected_step_leaves_the_state_untouched(small_packing):
    p = params(SLOW, fastforward__enabled=True, fastforward__max_newton=1, fastforward__max_cg=1)
    e = make_run(p, small_packing).e
    e.advance(500)
    st = e.state()
    code, err, _ = e.implicit_step(3000, p.fastforward)
    assert code != implicit.BE_CONVERGED and err == math.inf
    after = e.state()
    for k in ("pos", "vel", "step", "a_removed", "stages"):
        assert np.array_equal(np.asarray(st[k]), np.asarray(after[k])), k


def test_fast_forward_that_never_succeeds_changes_nothing(small_packing):
    """Every step rejected (an error tolerance no step can meet): the run is the plain run."""
    ref = make_run(params(SLOW), small_packing).execute()
    run = make_run(params(SLOW, fastforward__enabled=True, fastforward__xtol=1e-14), small_packing).execute()
    assert run.ff.stats["rejected"] > 0 and run.ff.stats["jumps"] == 0
    for r in (ref, run):
        r.packing_source = "test"
    assert_same_data(run_dataset(ref), run_dataset(run))


@pytest.fixture(scope="module")
def ff_run(small_packing):
    return make_run(params(SLOW, fastforward__enabled=True), small_packing).execute()


def test_fast_forward_jumps_and_keeps_the_bookkeeping_exact(ff_run):
    run = ff_run
    p, r = run.p, run.rec
    assert run.ff.stats["jumps"] > 0 and run.ff.stats["jumped_time"] > 0
    t = np.asarray(r.sample_time)
    # samples on the regular grid, jumps included
    assert np.allclose(t, np.arange(len(t)) * p.run.sample_dt, rtol=1e-13, atol=0)
    a_exc, a_out, g = (np.asarray(x) for x in (r.sample_excess, r.sample_out, r.sample_g))
    assert np.allclose(a_exc, p.driving.rate * p.a0 * t - a_out, rtol=0, atol=1e-9)
    assert np.allclose(g, np.log1p(p.driving.stiffness * a_exc), rtol=1e-12, atol=0)
    # A_out is continuous: it can fall back only by a small recoil of a straddling droplet
    # (chord <= 2R times a recoil of at most ~R/40 here), never by a whole droplet
    assert np.diff(a_out).min() > -0.05
    assert run.e.time == run.e.step * p.integrator.dt


def test_fast_forward_resumes_bit_for_bit(small_packing, ff_run, tmp_path):
    """A run stopped mid-way and restored from its checkpoint retraces the uninterrupted one."""
    from hopperflow import checkpoint as ckpt

    p = ff_run.p
    ck = tmp_path / "x.ckpt"

    def save_once(run):  # a checkpoint in the middle of a fast-forward stretch
        if run.ff.active and run.ff.stats["jumps"] >= 5 and not ck.exists():
            ckpt.save(run, ck, "k")

    make_run(p, small_packing).execute(checkpoint=save_once)
    assert ck.exists()
    resumed = make_run(p, small_packing)
    ckpt.restore(resumed, ckpt.load(ck, "k"))
    assert resumed.ff.active
    resumed.execute()
    assert resumed.ff.stats == ff_run.ff.stats
    for r in (resumed, ff_run):
        r.packing_source = "test"
    assert_same_data(run_dataset(ff_run), run_dataset(resumed))


def test_jump_length_follows_the_g_tolerance():
    ff = params({}).fastforward
    r, s, a0 = 1e-4, 1e-4, math.pi
    for a_exc in (0.0, 50.0, 1e4):
        T = implicit.jump_time(ff, r, s, a0, a_exc)
        dg = math.log1p(s * (a_exc + r * a0 * T)) - math.log1p(s * a_exc)
        assert dg <= ff.dg * (1 + 1e-12) and (T == ff.max_jump or dg > 0.99 * ff.dg)


def test_warm_start_begins_at_g_start(small_packing):
    p = params(SLOW, driving__g_start=0.004)
    run = make_run(p, small_packing)
    g, a_exc, a_out = run.e.driving()
    assert a_exc == pytest.approx(excess_for_g(0.004, 1e-4) - a_out)
    assert g == pytest.approx(0.004, abs=1e-4 * a_out + 1e-12)


def test_bench_exits_runs_and_reports_every_rate_and_mode(capsys):
    from hopperflow import bench_exits

    assert bench_exits.main(["--n", "30", "--exits", "3", "--rates", "3e-2", "1e-2", "--repeats", "1"]) == 0
    last = capsys.readouterr().out.strip().splitlines()[-1]
    assert last.startswith("bench_exits: ")
    assert {kv.split("=")[0] for kv in last.split()[1:]} == {"0.03:fixed", "0.03:ff", "0.01:fixed", "0.01:ff"}


def test_fixed_g_fast_forward_finds_the_same_clog_in_fewer_steps(small_packing):
    """At fixed g implicit steps cover the creep between a clog's last exit and its detection.

    Entered only in the deep creep (every speed below 0.1 g, which here comes after the last exit),
    the implicit steps end at rest under the same arch, so the recorded clog (its last exit, the
    exits before it, the arch) is the plain run's; only the detection takes fewer explicit steps.
    (With the default v_enter_g = 0.5 the steps begin while the last droplets still squeeze out,
    and the last exit moves by the steps' error: that is for the statistical study to judge.)
    """
    base = {**SMALL, "driving": {"mode": "fixed", "g": 0.003},
            "run": {"exits": 500, "clogs": 1, "transient_exits": 0, "max_time": 6e4}}
    ref = make_run(params(base), small_packing).execute()
    run = make_run(params(base, fastforward__enabled=True, fastforward__v_enter_g=0.1), small_packing).execute()
    assert ref.stop_reason == run.stop_reason == "clogs"
    assert run.ff.stats["jumps"] > 0 and run.ff.stats["jumped_time"] > 0
    assert run.rec.clog_time == ref.rec.clog_time and run.rec.clog_exits == ref.rec.clog_exits
    assert run.rec.arch_ids == ref.rec.arch_ids
    assert run.e.stats[S_STEPS] < ref.e.stats[S_STEPS]  # explicit steps
    # detection: every speed below v_max, quiet_time after the last exit (the step's mean speeds)
    assert run.rec.unclog_time[0] - run.rec.clog_time[0] >= run.p.clog.quiet_time
    # samples inside jumps record the fixed g, no excess, a continuous A_out
    t = np.asarray(run.rec.sample_time)
    assert np.allclose(t, np.arange(len(t)) * run.p.run.sample_dt, rtol=1e-13, atol=0)
    assert np.all(np.asarray(run.rec.sample_g) == 0.003) and not np.any(run.rec.sample_excess)


def test_fixed_g_fast_forward_waits_for_speeds_well_below_g():
    """Entry at fixed g: below v_enter and below v_enter_g x g (a contact-free droplet moves at g)."""
    from types import SimpleNamespace

    from hopperflow.fastforward import FastForward

    class E:  # the two attributes the rule reads
        time, n = 100.0, 10

        def __init__(self, v):
            self.v = v

        def max_speed(self):
            return self.v

    p = params({"driving": {"mode": "fixed", "g": 0.003}, "fastforward": {"enabled": True}})
    for v, start in ((2e-3, False), (1e-3, True)):  # threshold 0.5 x 0.003
        ff = FastForward(p)
        ff.check_quiescent(SimpleNamespace(fixed=True, e=E(v), last_event=0.0))
        assert ff.active == start, v
