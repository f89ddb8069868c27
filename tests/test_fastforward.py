"""Fast-forward (fastforward.py): when to jump, exact bookkeeping across jumps, resume, the fixed-g clog in
fewer steps, and the benchmark against fixed steps."""

import numpy as np
import pytest
from conftest import SLOW, SMALL, assert_same_data, params

from hopperflow.output import run_dataset
from hopperflow.run import make_run
from hopperflow.state import S_STEPS


def test_fast_forward_that_never_succeeds_changes_nothing(small_packing):
    """Every step rejected (an error tolerance no step can meet): the run is the plain run."""
    ref = make_run(params(SLOW), small_packing).execute()
    run = make_run(params(SLOW, fastforward__enabled=True, fastforward__xtol=1e-14), small_packing).execute()
    assert run.ff.stats["rejected"] > 0 and run.ff.stats["jumps"] == 0
    for r in (ref, run):
        r.packing_source = "test"
    assert_same_data(run_dataset(ref), run_dataset(run))


# today's implicit solver, and the cheaper one: the incomplete factorization with the list kept between tries
SOLVERS = {"jacobi": {}, "ilu_reuse": {"fastforward__preconditioner": "ilu", "fastforward__reuse_list": True}}


@pytest.fixture(scope="module", params=sorted(SOLVERS))
def ff_run(small_packing, request):
    return make_run(params(SLOW, fastforward__enabled=True, **SOLVERS[request.param]), small_packing).execute()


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

    saved = {}

    def save_once(run):  # a checkpoint in the middle of a fast-forward stretch
        if run.ff.active and run.ff.stats["jumps"] >= 5 and not ck.exists():
            ckpt.save(run, ck, "k")
            e = run.e
            saved.update(ids=None if e.inb_ids is None else e.inb_ids.copy(), skin=e.inb_skin,
                         rows=None if e.inb is None else (e.inb.start[:e.n + 1].copy(), e.inb.idx.copy()))

    make_run(p, small_packing).execute(checkpoint=save_once)
    assert ck.exists()
    # the reusing run's checkpoint holds the list its next try reuses, rebuilt from it as it was
    assert (ckpt.load(ck, "k")["engine"]["implicit_list"] is not None) == p.fastforward.reuse_list
    resumed = make_run(p, small_packing)
    ckpt.restore(resumed, ckpt.load(ck, "k"))
    assert resumed.ff.active
    if p.fastforward.reuse_list:
        e = resumed.e
        assert np.array_equal(e.inb_ids, saved["ids"]) and e.inb_skin == saved["skin"]
        start, idx = saved["rows"]
        assert np.array_equal(e.inb.start[:e.n + 1], start)
        assert np.array_equal(e.inb.idx[:start[-1]], idx[:start[-1]])
    resumed.execute()
    assert resumed.ff.stats == ff_run.ff.stats
    for r in (resumed, ff_run):
        r.packing_source = "test"
    assert_same_data(run_dataset(ff_run), run_dataset(resumed))


def test_bench_exits_runs_and_reports_every_rate_and_mode(capsys):
    from hopperflow import bench_exits

    assert bench_exits.main(["--n", "30", "--exits", "3", "--rates", "3e-2", "1e-2", "--repeats", "1",
                             "--seeds", "2"]) == 0
    last = capsys.readouterr().out.strip().splitlines()[-1]
    assert last.startswith("bench_exits: ")
    assert {kv.split("=")[0] for kv in last.split()[1:]} == {"0.03:fixed", "0.03:ff", "0.01:fixed", "0.01:ff"}


def test_bench_exits_sets_fixed_against_adaptive_steps_side_by_side(capsys):
    from hopperflow import bench_exits

    assert bench_exits.main(["--n", "30", "--exits", "3", "--rates", "1e-2", "--g", "0.02", "--ff", "on",
                             "--steps", "fixed", "adaptive", "--solver", "jacobi", "ilu_reuse",
                             "--repeats", "1"]) == 0
    out = capsys.readouterr().out.strip().splitlines()
    assert {kv.split("=")[0] for kv in out[-1].split()[1:]} == {
        f"{s}:ff{m}" for s in ("0.01", "g0.02") for m in ("", ":ilu_reuse", ":adaptive", ":adaptive:ilu_reuse")}
    # every other setting against today's, per scene
    assert sum(ln.startswith(("0.01:ff: today's / ", "g0.02:ff: today's / ")) for ln in out) == 6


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

        def hopper_speed(self):
            return self.v

    p = params({"driving": {"mode": "fixed", "g": 0.003}, "fastforward": {"enabled": True}})
    for v, start in ((2e-3, False), (1e-3, True)):  # threshold 0.5 x 0.003
        ff = FastForward(p)
        ff.check_quiescent(SimpleNamespace(fixed=True, e=E(v), last_event=0.0))
        assert ff.active == start, v
