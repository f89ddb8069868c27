"""Parameter extremes: every run either ends bounded with sane output or is refused clearly.

Each case is bounded in simulated time (so in steps).  Sane means: finite
g, A_excess and A_out; A_out equal to the removed area plus the straddling
segments; no pair of droplets overlapping by more than MAX_OVERLAP of their
radii sum; the stop reason is one the run documents.
"""

import math
from fractions import Fraction

import numpy as np
import pytest
from conftest import params

from hopperflow.driving import D_A0, D_AREMOVED, D_RATE, D_SIZE, D_STIFF, cap_area, driving_state
from hopperflow.params import ConfigError
from hopperflow.engine import SimulationError, neumaier_add
from hopperflow.run import make_run

BASE = {
    "droplets": {"n": 30},
    "hopper": {"exit_width": 1.4, "channel_width": 5.0},
    "integrator": {"viscous": "lagged"},
    "packing": {"max_time": 300.0},
    "run": {"max_time": 300.0, "exits": 1000, "transient_exits": 0, "sample_dt": 10.0},
}
MAX_OVERLAP = 0.5  # of R_i + R_j: no centre inside another droplet, even under the strongest driving here
STOPS = {"exits", "clogs", "max_time", "empty", "clogged", "stalled"}


def _sane(run):
    e, r = run.e, run.rec
    assert run.stop_reason in STOPS
    for name in ("sample_g", "sample_excess", "sample_out"):
        assert np.isfinite(getattr(r, name)).all(), name
    # A_out bookkeeping at the end: removed areas + segments
    g, a_exc, a_out = e.driving()
    segs = math.fsum(cap_area(x, R) for x, R in zip(e.pos[: e.n, 0], e.rad[: e.n]))
    removed = e.a_removed[0] + e.a_removed[1]
    if not e.hopper.blocked:
        assert a_out == pytest.approx(removed + segs, rel=1e-12, abs=1e-12)
    n = e.n
    if n > 1:
        d = np.hypot(*(e.pos[:n, None, :] - e.pos[None, :n, :]).transpose(2, 0, 1))
        s = e.rad[:n, None] + e.rad[None, :n]
        iu = np.triu_indices(n, 1)
        assert ((s - d)[iu] / s[iu]).max() < MAX_OVERLAP
    assert np.isfinite(e.pos[:n]).all()
    return run


def _run(**dotted):
    return _sane(make_run(params(BASE, **dotted)).execute())


@pytest.mark.parametrize("s", [1e-7, 1e-5, 2e-3, 1.0, 1e3])
def test_stiffness_extremes(s):
    try:
        run = _run(driving__stiffness=s, driving__rate=1e-2)
    except SimulationError as exc:  # far more out than pumped in: log of a non-positive number
        assert "1 + s A_excess" in str(exc) and "undefined" in str(exc)
        assert s >= 1.0
        return
    if s <= 1e-5:  # g = ln(1 + s r a0 t) stays tiny: nothing much leaves
        assert max(run.rec.sample_g) < 0.01


@pytest.mark.parametrize("r", [1e-5, 1e-4, 1e-1, 1.0])
def test_rate_extremes(r):
    try:
        _run(driving__rate=r, driving__stiffness=1e-3)
    except SimulationError as exc:
        assert "t = " in str(exc) and "step" in str(exc)
        assert r >= 1e-1


@pytest.mark.parametrize("g", [0.0, 1e-6, 1.0])
def test_fixed_g_extremes(g):
    run = _run(driving__mode="fixed", driving__g=g, run__clogs=3)
    if g == 0.0:
        assert len(run.rec.exit_time) <= 5  # only what the released packing pushes out


@pytest.mark.parametrize("w", [0.5, 1.0, 1.4, 4.0, 8.0])
def test_exit_width_extremes(w):
    ch = max(5.0, w + 2.0)
    run = _run(hopper__exit_width=w, hopper__channel_width=ch, driving__mode="fixed", driving__g=0.05)
    if w >= 4.0:
        assert len(run.rec.exit_time) > 10  # wide exits flow


@pytest.mark.parametrize("poly", [0.0, 0.3])
def test_polydispersity_extremes(poly):
    if poly == 0.3:
        # R_min = 0.1: the RK4 limit on a linear wall is 2.785 R^3 = 0.0028; dt = 0.1 is refused
        with pytest.raises(ConfigError, match="stability limit"):
            _run(droplets__polydispersity=poly)
        _run(droplets__polydispersity=poly, integrator__dt=0.0025, run__max_time=20.0, packing__max_time=20.0)
    else:
        run = _run(droplets__polydispersity=poly)
        assert np.ptp(run.e.rad[: run.e.n]) == 0.0


@pytest.mark.parametrize("n", [1, 2, 50, 2000])
def test_droplet_count_extremes(n):
    extra = {"run__max_time": 50.0, "packing__max_time": 100.0} if n == 2000 else {}
    run = _run(droplets__n=n, hopper__channel_width=20.0 if n == 2000 else 5.0,
               driving__mode="fixed", driving__g=0.05, **extra)
    assert run.e.n == n  # replacement keeps N


@pytest.mark.parametrize("factor", [0.99, 1.0])
def test_dt_at_and_just_below_the_stability_limit_runs(factor):
    from hopperflow.stability import dt_limit

    limit = dt_limit("rk4", 0.7, "linear")
    _run(integrator__dt=factor * limit, driving__mode="fixed", driving__g=0.02, run__max_time=200.0,
         run__sample_dt=10.0)


def test_dt_just_above_the_stability_limit_is_refused():
    from hopperflow.stability import dt_limit

    limit = dt_limit("rk4", 0.7, "linear")
    with pytest.raises(ConfigError, match=f"{limit:.4g}"):
        _run(integrator__dt=1.01 * limit)


def test_outflow_bookkeeping_is_exact_over_ten_million_time_units():
    """Time is step x dt (one rounding), removed areas a compensated sum:
    over 1e7 time units A_excess = r a0 t - A_out keeps its last digits."""
    rng = np.random.default_rng(0)
    dt, steps = 0.1, 10**8
    r, a0 = 1e-3, math.pi * 1.01
    radii = rng.normal(1.0, 0.1, int(r * dt * steps))  # one removal per 1/r time units
    total = (0.0, 0.0)
    naive = 0.0
    for R in radii:
        total = neumaier_add(*total, math.pi * R * R)
        naive += math.pi * R * R
    exact_removed = math.fsum(math.pi * R * R for R in radii)
    assert total[0] + total[1] == exact_removed
    t = steps * dt
    assert Fraction(t) - Fraction(steps) * Fraction(dt) <= Fraction(t) * Fraction(2**-53)
    drift_t = 0.0
    for _ in range(10**6):  # accumulating t += dt drifts; step x dt does not
        drift_t += dt
    assert abs(drift_t - 10**6 * dt) > 1e-9
    drive = np.zeros(D_SIZE)  # compliance, exit open, no warm start
    drive[D_RATE], drive[D_STIFF], drive[D_A0], drive[D_AREMOVED] = r, 1e-4, a0, total[0] + total[1]
    g, a_exc, a_out = driving_state(np.zeros((0, 2)), np.zeros(0), 0, t, drive)
    exact = Fraction(r) * Fraction(a0) * Fraction(t) - sum(Fraction(math.pi * R * R) for R in radii)
    # A_excess is O(10) while r a0 t is O(3e4): its error stays at the rounding of r a0 t
    assert abs(Fraction(a_exc) - exact) < 4 * Fraction(r * a0 * t) * Fraction(2**-53)
    assert a_exc == pytest.approx(float(exact), abs=1e-10)


@pytest.mark.parametrize("method", ["rk4", "rk2", "euler"])
def test_measured_lone_droplet_limit_matches_the_analytic_bound(method):
    from hopperflow.stability import dt_limit
    from hopperflow.studies.stability import largest_stable, lone_droplet_ok

    R = 0.7
    bound = dt_limit(method, R, "linear")
    measured = largest_stable(lambda dt: lone_droplet_ok(R, "linear", method, dt), 0.05 * bound, 4 * bound)
    assert measured == pytest.approx(bound, rel=0.01)


def test_above_the_limit_a_droplet_parks_wrongly_without_blowing_up():
    """Just above the limit nothing is NaN: the droplet is simply not where it should rest."""
    from hopperflow.stability import dt_limit
    from hopperflow.studies.stability import lone_droplet_ok

    from hopperflow.engine import Engine

    R, g = 0.7, 0.05
    bound = dt_limit("rk4", R, "linear")
    assert lone_droplet_ok(R, "linear", "rk4", 0.98 * bound)
    assert not lone_droplet_ok(R, "linear", "rk4", 1.05 * bound)
    p = params({"hopper": {"exit_blocked": True}, "driving": {"mode": "fixed", "g": g}, "droplets": {"n": 1},
                "integrator": {"dt": 1.05 * bound, "allow_unstable_dt": True}, "run": {"max_time": 1e9, "sample_dt": 1e6}})
    e = Engine(p, np.array([[-R, 0.0]]), np.array([R]), np.arange(1), np.random.default_rng(0), blocked=True)
    e.advance(3000)  # no SimulationError: bounded
    rest = -R * (1 - g * R * R)
    assert np.isfinite(e.pos[0]).all() and abs(e.pos[0, 0] - rest) > 1e-3 * R
