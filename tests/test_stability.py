"""dt limits (stability.py): a dt above the bound is refused with it, runs at and just below it, the measured
lone-droplet limit equals the analytic one, and just above it a droplet parks wrongly without blowing up."""

import numpy as np
import pytest
import xarray as xr
from conftest import SMALL, _run, params

from hopperflow.engine import Engine
from hopperflow.params import ConfigError


@pytest.mark.parametrize("method,law", [("rk4", "linear"), ("rk2", "linear"), ("euler", "inverse")])
def test_dt_above_the_stability_limit_is_refused_with_the_bound(small_packing, method, law):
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

    R, g = 0.7, 0.05
    bound = dt_limit("rk4", R, "linear")
    assert lone_droplet_ok(R, "linear", "rk4", 0.98 * bound)
    assert not lone_droplet_ok(R, "linear", "rk4", 1.05 * bound)
    p = params({"hopper": {"exit_blocked": True}, "driving": {"mode": "fixed", "g": g}, "droplets": {"n": 1},
                "integrator": {"dt": 1.05 * bound, "allow_unstable_dt": True},
                "run": {"max_time": 1e9, "sample_dt": 1e6}})
    e = Engine(p, np.array([[-R, 0.0]]), np.array([R]), np.arange(1), np.random.default_rng(0), blocked=True)
    e.advance(3000)  # no SimulationError: bounded
    rest = -R * (1 - g * R * R)
    assert np.isfinite(e.pos[0]).all() and abs(e.pos[0, 0] - rest) > 1e-3 * R
