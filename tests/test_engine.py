"""The engine (engine.py): replacement without overlaps, a blow-up as SimulationError with its cause,
outflow bookkeeping exact over long runs (step x dt, a compensated sum of removed areas)."""

import math
from fractions import Fraction

import numpy as np
import pytest
from conftest import COMPLIANCE, SMALL, params

from hopperflow.driving import D_A0, D_AREMOVED, D_RATE, D_SIZE, D_STIFF, driving_state
from hopperflow.engine import Engine, SimulationError, neumaier_add
from hopperflow.placement import wall_limit_x
from hopperflow.run import make_run, simulate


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
    _g, a_exc, _a_out = driving_state(np.zeros((0, 2)), np.zeros(0), 0, t, drive)
    exact = Fraction(r) * Fraction(a0) * Fraction(t) - sum(Fraction(math.pi * R * R) for R in radii)
    # A_excess is O(10) while r a0 t is O(3e4): its error stays at the rounding of r a0 t
    assert abs(Fraction(a_exc) - exact) < 4 * Fraction(r * a0 * t) * Fraction(2**-53)
    assert a_exc == pytest.approx(float(exact), abs=1e-10)
