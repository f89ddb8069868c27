"""Parameter extremes: every run either ends bounded with sane output or is refused clearly.

Each case is bounded in simulated time (so in steps).  Sane means: finite
g, A_excess and A_out; A_out equal to the removed area plus the straddling
segments; no pair of droplets overlapping by more than MAX_OVERLAP of their
radii sum; the stop reason is one the run documents (conftest._sane).
"""

import numpy as np
import pytest
from conftest import _run

from hopperflow.engine import SimulationError
from hopperflow.params import ConfigError


@pytest.mark.parametrize("s", [1e-7, 1e-5, 2e-3, 1.0, 1e3])
def test_stiffness_extremes(s):
    try:
        run = _run(driving__stiffness=s, driving__rate=1e-2)
    except ConfigError as exc:  # one droplet of excess area would drive g far past F0: refused (s a0 <= 10)
        assert "s a0" in str(exc) and s > 3
        return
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
