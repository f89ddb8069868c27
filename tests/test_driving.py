"""The driving law (driving.py): circular segments, A_out bookkeeping, the compliance ramp, the warm start."""

import math

import numpy as np
import pytest
from conftest import COMPLIANCE, SLOW, SMALL, params
from scipy import integrate

from hopperflow.driving import cap_area, excess_for_g
from hopperflow.run import make_run, simulate


@pytest.mark.parametrize("x", [-1.3, -1.0, -0.6, -0.2, 0.0, 0.35, 0.9, 1.0, 1.4])
def test_circular_segment_area_matches_quadrature(x):
    R = 1.0
    # area of the disk beyond X = 0: integrate the chord length over X in (0, x + R)
    hi = x + R
    lo = max(0.0, x - R)
    chord = lambda X: 2 * math.sqrt(max(R * R - (X - x) ** 2, 0.0))  # noqa: E731
    ref = integrate.quad(chord, lo, hi, epsabs=1e-13)[0] if hi > lo else 0.0
    assert cap_area(x, R) == pytest.approx(ref, abs=1e-10)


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
    t = ds.sample_time.values
    s, r, a0 = p.driving.stiffness, p.driving.rate, p.a0
    assert ds.sizes["exit"] == 0 and (ds.A_out.values == 0).all()
    # exact up to the last-bit difference between numba's and numpy's log1p
    np.testing.assert_allclose(ds.g.values, np.log1p(s * (r * a0 * t)), rtol=1e-15, atol=0)
    assert np.array_equal(ds.A_excess.values, r * a0 * t)
    assert ds.attrs["stop_reason"] == "max_time" and float(ds.final_time) == 3000.0


def test_warm_start_begins_at_g_start(small_packing):
    p = params(SLOW, driving__g_start=0.004)
    run = make_run(p, small_packing)
    g, a_exc, a_out = run.e.driving()
    assert a_exc == pytest.approx(excess_for_g(0.004, 1e-4) - a_out)
    assert g == pytest.approx(0.004, abs=1e-4 * a_out + 1e-12)
