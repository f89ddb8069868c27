"""Fast-forward through clogs (quasistatic.py): equilibria, bookkeeping, hand-back, warm start."""

import math

import numpy as np
import pytest
from conftest import SMALL, assert_same_data, params

from hopperflow import quasistatic as qs
from hopperflow.driving import initial_excess
from hopperflow.forces import contact_and_driving_forces
from hopperflow.output import run_dataset
from hopperflow.run import make_run

# a low-rate compliance run on the 60-droplet packing: long stretches with no exit
SLOW = {**SMALL, "driving": {"mode": "compliance", "rate": 1e-3, "stiffness": 1e-4},
        "run": {"exits": 15, "transient_exits": 5, "sample_dt": 10.0, "max_time": 4.0e4}}


def _residual_forces(e, g):
    b = e.buf
    F = np.zeros((e.cap + 1, 2))
    zero = np.zeros((e.cap + 1, 2))
    contact_and_driving_forces(e.pos, e.rad, e.n, g, b.nb_start, b.nb_idx, b.nb_inv, b.wall_cand, b.nb_meta[1],
                               e.geom, F, b.nc, b.ell, True, zero, b.S)
    return np.hypot(F[: e.n, 0], F[: e.n, 1])


def test_jump_lands_on_a_force_balance_and_keeps_time_an_integer_count_of_steps(small_packing):
    p = params(SLOW, fastforward__enabled=True, driving__g_start=5e-4)
    e = make_run(p, small_packing).e
    e.advance(3000)  # the pile pressed against the exit at g ~ 5e-4 (at 1e-3 it squeezes through)
    step0 = e.step
    code, out = e.jump(300, p.fastforward)
    assert code == qs.QS_CONVERGED
    assert e.step == step0 + 300 and e.time == e.step * e.dt
    g, _, _ = e.driving()
    assert np.all(e.vel[: e.n] == 0.0)
    # the net force is what the search stopped at, and far below the driving force on a droplet
    f = _residual_forces(e, g)
    assert f.max() <= p.fastforward.ftol * (1 + 1e-9)
    assert f.max() < 1e-3 * g * e.rad[: e.n].min() ** 2
    # a second jump by zero steps finds the same balance at once, without moving anything
    before = e.pos[: e.n].copy()
    code, out = e.jump(0, p.fastforward)
    assert code == qs.QS_CONVERGED and out[0] == 1 and np.array_equal(before, e.pos[: e.n])


def test_a_rejected_jump_leaves_the_state_untouched(small_packing):
    p = params(SLOW, fastforward__enabled=True, fastforward__max_iter=10)
    e = make_run(p, small_packing).e
    e.advance(500)
    st = e.state()
    code, _ = e.jump(300, p.fastforward)
    assert code == qs.QS_NOCONV
    after = e.state()
    for k in ("pos", "vel", "step", "a_removed", "stages"):
        assert np.array_equal(np.asarray(st[k]), np.asarray(after[k])), k


def test_fast_forward_that_never_succeeds_changes_nothing(small_packing):
    """Every jump rejected (10 force evaluations cannot reach the balance): the run is the plain run."""
    ref = make_run(params(SLOW), small_packing).execute()
    run = make_run(params(SLOW, fastforward__enabled=True, fastforward__max_iter=10), small_packing).execute()
    assert run.ff_stats["rejected"] > 0 and run.ff_stats["jumps"] == 0
    for r in (ref, run):
        r.packing_source = "test"
    assert_same_data(run_dataset(ref), run_dataset(run))


@pytest.fixture(scope="module")
def ff_run(small_packing):
    return make_run(params(SLOW, fastforward__enabled=True), small_packing).execute()


def test_fast_forward_jumps_and_keeps_the_bookkeeping_exact(ff_run):
    run = ff_run
    p, r = run.p, run.rec
    assert run.ff_stats["jumps"] > 0 and run.ff_stats["jumped_time"] > 0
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
        if run.ff_active and run.ff_stats["jumps"] >= 5 and not ck.exists():
            ckpt.save(run, ck, "k")

    make_run(p, small_packing).execute(checkpoint=save_once)
    assert ck.exists()
    resumed = make_run(p, small_packing)
    ckpt.restore(resumed, ckpt.load(ck, "k"))
    assert resumed.ff_active
    resumed.execute()
    assert resumed.ff_stats == ff_run.ff_stats
    for r in (resumed, ff_run):
        r.packing_source = "test"
    assert_same_data(run_dataset(ff_run), run_dataset(resumed))


def test_jump_length_follows_the_g_tolerance():
    ff = params({}).fastforward
    r, s, a0 = 1e-4, 1e-4, math.pi
    for a_exc in (0.0, 50.0, 1e4):
        T = qs.jump_time(ff, r, s, a0, a_exc)
        dg = math.log1p(s * (a_exc + r * a0 * T)) - math.log1p(s * a_exc)
        assert dg <= ff.dg * (1 + 1e-12) and (T == ff.max_jump or dg > 0.99 * ff.dg)


def test_warm_start_begins_at_g_start(small_packing):
    p = params(SLOW, driving__g_start=0.004)
    run = make_run(p, small_packing)
    g, a_exc, a_out = run.e.driving()
    assert a_exc == pytest.approx(initial_excess(0.004, 1e-4) - a_out)
    assert g == pytest.approx(0.004, abs=1e-4 * a_out + 1e-12)
