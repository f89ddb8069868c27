"""Contact and wall forces, the viscous solve, neighbour lists: against exact results."""

import math

import numpy as np
import pytest
from conftest import free_engine, params, random_dense
from scipy import integrate

from hopperflow.driving import cap_area
from hopperflow.forces import contact_and_driving_forces, contact_pairs
from hopperflow.hopper import Hopper, wall_distance, wall_force
from hopperflow.neighbours import all_pairs_overlaps, build_neighbours, listed_pairs
from hopperflow.state import C_SKIN, M_WALL, S_REBUILDS
from hopperflow.viscous import exact_velocities, lagged_velocities, residual_norm


def _build(e):
    nb = e.nb
    m, nw = build_neighbours(e.pos, e.rad, e.n, e.ctrl[C_SKIN], e.geom, nb.start, nb.idx, nb.inv, nb.ref, nb.wall)
    assert m >= 0
    return m, nw


def _contacts(e, g=0.0, nw=None, lag=False, v_prev=None):
    """Forces and contacts with the engine's current neighbour list: (m, width)."""
    nb, b = e.nb, e.work
    nw = nb.meta[M_WALL] if nw is None else nw
    v_prev = e.vel if v_prev is None else v_prev
    return contact_and_driving_forces(e.pos, e.rad, e.n, g, nb.start, nb.idx, nb.inv, nb.wall, nw,
                                      e.geom, b.F, b.nc, b.ell, lag, v_prev, b.S)


def _forces(e, g=0.0):
    """Forces and contacts of an engine's droplets with a fresh neighbour list: (m, width)."""
    _, nw = _build(e)
    return _contacts(e, g, nw)


def _pairs(e):
    return set(contact_pairs(e.n, e.work.nc, e.work.ell))


@pytest.mark.parametrize("x", [-1.3, -1.0, -0.6, -0.2, 0.0, 0.35, 0.9, 1.0, 1.4])
def test_circular_segment_area_matches_quadrature(x):
    R = 1.0
    # area of the disk beyond X = 0: integrate the chord length over X in (0, x + R)
    hi = x + R
    lo = max(0.0, x - R)
    ref = integrate.quad(lambda X: 2 * math.sqrt(max(R * R - (X - x) ** 2, 0.0)), lo, hi, epsabs=1e-13)[0] if hi > lo else 0.0
    assert cap_area(x, R) == pytest.approx(ref, abs=1e-10)


def test_contact_forces_sum_to_zero_without_walls():
    rng = np.random.default_rng(3)
    pos, rad = random_dense(rng, 300, phi=1.0)
    e = free_engine(pos, rad)
    m, _ = _forces(e)
    assert m > 300  # dense: many contacts
    F = e.work.F[: e.n]
    scale = np.abs(F).max()
    assert np.abs(F.sum(0)).max() < 1e-12 * scale * e.n
    # and every force is bounded by F0 per contact
    assert (np.hypot(*F.T) <= e.work.nc[: e.n] + 1e-12).all()


def test_contact_force_law_is_repulsive_and_linear_in_overlap():
    e = free_engine([[0.0, 0.0], [1.5, 0.0]], [1.0, 0.8])
    _forces(e)
    F = e.work.F[:2]
    expect = 1.0 - 1.5 / 1.8  # F0 (1 - d/(R1+R2))
    assert F[0, 0] == pytest.approx(-expect, rel=1e-14) and F[1, 0] == pytest.approx(expect, rel=1e-14)


@pytest.mark.parametrize("n,phi", [(200, 0.85), (400, 1.05), (800, 1.2)])
def test_neighbour_list_matches_all_pairs_on_dense_configurations(n, phi):
    rng = np.random.default_rng(n)
    pos, rad = random_dense(rng, n, phi=phi)
    e = free_engine(pos, rad)
    b = e.nb
    skin = e.ctrl[C_SKIN]
    _build(e)
    listed = listed_pairs(b.start, b.idx, n)
    # exactly the pairs within R_i + R_j + skin, each once, sorted
    d = np.hypot(*(e.pos[:n, None, :] - e.pos[None, :n, :]).transpose(2, 0, 1))
    within = {(i, j) for i, j in zip(*np.nonzero(np.triu(d < rad[:, None] + rad[None, :] + skin, 1)))}
    assert listed == {(int(i), int(j)) for i, j in within}
    for i in range(n):
        row = b.idx[b.start[i] : b.start[i + 1]]
        assert (np.diff(row) > 0).all()
    assert all_pairs_overlaps(e.pos[:n], rad) <= listed
    q = b.start[n]
    assert np.allclose(b.inv[:q], 1 / (rad[np.repeat(np.arange(n), np.diff(b.start[: n + 1]))] + rad[b.idx[:q]]))


def test_neighbour_list_never_misses_an_overlap_during_a_run():
    """Many steps of a flowing hopper: the kernel's contacts equal an all-pairs search."""
    p = params({"droplets": {"n": 150}, "hopper": {"channel_width": 8.0}, "driving": {"mode": "fixed", "g": 0.05},
                "integrator": {"viscous": "lagged", "skin": 0.2}, "packing": {"max_time": 500.0}})
    from hopperflow.run import make_run

    run = make_run(p)
    e = run.e
    for _ in range(12):
        e.advance(250)
        # contacts found by the kernel with the list as it stands (no rebuild)
        _contacts(e, 0.05)
        assert _pairs(e) == all_pairs_overlaps(e.pos[: e.n], e.rad[: e.n])
    assert e.stats[S_REBUILDS] > 1  # the list was rebuilt along the way


def test_pair_separation_follows_the_analytic_solution():
    """Two overlapping droplets: u = R1 + R2 - d decays as exp(-lambda t),
    lambda = (R1^2 + R2^2) / ((R1 + R2) D), D = (b_p R1^2 + b)(b_p R2^2 + b) - b^2."""
    R1, R2, d0 = 1.0, 0.8, 1.2
    s = R1 + R2
    D = (R1**2 + 1) * (R2**2 + 1) - 1
    lam = (R1**2 + R2**2) / (s * D)
    # tight solver tolerance: the default 1e-8 alone gives relative errors ~1e-9
    e = free_engine([[0.0, 0.0], [d0, 0.0]], [R1, R2], integrator__dt=0.01, integrator__tol=1e-13)
    e.advance(500)
    d = e.pos[1, 0] - e.pos[0, 0]
    u = (s - d0) * math.exp(-lam * e.time)
    assert s - d == pytest.approx(u, rel=1e-9)
    assert abs(e.pos[0, 1]) < 1e-15 and abs(e.pos[1, 1]) < 1e-15
    # the plate drags: the weighted centre R1^2 x1 + R2^2 x2 does not move
    c = R1**2 * (e.pos[0, 0] + 1000) + R2**2 * (e.pos[1, 0] + 1000)
    assert c == pytest.approx(R2**2 * d0, abs=1e-10)


def test_isolated_droplet_moves_at_speed_g():
    for R in (0.7, 1.0, 1.3):
        e = free_engine([[0.0, 0.0]], [R], driving__g=0.037)
        e.advance(1000)
        # 1000 additions at |x| ~ 1000 (ulp 1.1e-13) round to at most ~1e-10
        assert e.pos[0, 0] - (-1000.0) == pytest.approx(0.037 * e.time, abs=1e-10)
        assert e.vel[0, 0] == pytest.approx(0.037, rel=1e-12)


def _pair_error(method, dt, T=4.0):
    R1, R2, d0 = 1.0, 0.8, 1.0
    s = R1 + R2
    lam = (R1**2 + R2**2) / (s * ((R1**2 + 1) * (R2**2 + 1) - 1))
    e = free_engine([[0.0, 0.0], [d0, 0.0]], [R1, R2], integrator__dt=dt, integrator__method=method,
                    integrator__tol=1e-14)
    e.advance(int(round(T / dt)))
    return abs((s - (e.pos[1, 0] - e.pos[0, 0])) - (s - d0) * math.exp(-lam * T))


@pytest.mark.parametrize("method,order", [("rk4", 4), ("rk2", 2), ("euler", 1)])
def test_convergence_order_on_pair_relaxation(method, order):
    e1, e2 = _pair_error(method, 0.4), _pair_error(method, 0.2)
    assert e1 / e2 == pytest.approx(2**order, rel=0.12)


@pytest.mark.parametrize("method,order", [("rk4", 4), ("rk2", 2), ("euler", 1)])
def test_convergence_order_with_time_dependent_compliance_drive(method, order):
    """An isolated droplet far from the exit under g(t) = ln(1 + c t), c = s r a0
    (nothing flows out): x(T) - x(0) = ((1 + cT) ln(1 + cT) - cT) / c."""
    def err(dt):
        p = params({"hopper": {"channel_width": 400.0}, "driving": {"rate": 1.0, "stiffness": 0.1},
                    "integrator": {"dt": dt, "method": method}})
        from hopperflow.engine import Engine

        e = Engine(p, np.array([[-1000.0, 0.0]]), np.array([1.0]), np.arange(1), np.random.default_rng(0))
        T = 8.0
        e.advance(int(round(T / dt)))
        c = p.driving.stiffness * p.driving.rate * p.a0
        exact = ((1 + c * T) * math.log1p(c * T) - c * T) / c
        return abs(e.pos[0, 0] + 1000.0 - exact)

    assert err(0.4) / err(0.2) == pytest.approx(2**order, rel=0.15)


def _jammed():
    from hopperflow.packing import make_packing

    p = params({"droplets": {"n": 200}, "hopper": {"channel_width": 10.0, "exit_blocked": True},
                "driving": {"mode": "fixed", "g": 0.01}, "packing": {"max_time": 2000.0}})
    pk = make_packing(p)
    return p, pk


@pytest.fixture(scope="module")
def jammed():
    return _jammed()


def test_exact_solver_meets_its_tolerance(jammed):
    from hopperflow.engine import Engine

    p, pk = jammed
    for tol in (1e-6, 1e-8, 1e-11):
        e = Engine(p.replace({"integrator.tol": tol}), pk["pos"], pk["rad"], pk["ids"], np.random.default_rng(0))
        m, w = _forces(e, g=0.01)
        b, n = e.work, e.n
        v = np.zeros((n + 1, 2))
        it = exact_velocities(b.F, e.rad, n, b.nc, b.ell, w, v, tol, 1000, *b.cg, b.dinv)
        assert it > 0
        assert residual_norm(b.F, e.rad, n, b.nc, b.ell, v, b.cg[3]) <= tol


def test_exact_velocities_match_a_direct_sparse_solve(jammed):
    from hopperflow import reference
    from hopperflow.engine import Engine

    p, pk = jammed
    e = Engine(p.replace({"integrator.tol": 1e-12}), pk["pos"], pk["rad"], pk["ids"], np.random.default_rng(0))
    m, w = _forces(e, g=0.01)
    b, n = e.work, e.n
    v = np.zeros((n + 1, 2))
    exact_velocities(b.F, e.rad, n, b.nc, b.ell, w, v, 1e-12, 1000, *b.cg, b.dinv)
    ref = reference.velocities(e.pos[:n], e.rad[:n], 0.01, e.hopper)
    assert np.abs(v[:n] - ref).max() < 1e-10 * np.abs(ref).max()


def test_numba_rk4_step_matches_numpy_reference(jammed):
    from hopperflow import reference
    from hopperflow.engine import Engine

    p, pk = jammed
    e = Engine(p.replace({"integrator.tol": 1e-13}), pk["pos"], pk["rad"], pk["ids"], np.random.default_rng(0))
    x0 = e.pos[: e.n].copy()
    e.advance(1)
    ref = reference.rk4_step(x0, e.rad[: e.n], 0.0, e.dt, p, e.hopper)
    assert np.abs(e.pos[: e.n] - ref).max() < 1e-12


def test_lagged_agrees_with_exact_on_a_jammed_packing(jammed):
    """Stated bound: over 200 time units of compaction under g = 0.01 the
    lagged scheme's positions stay within 2% of the distance droplets moved."""
    from hopperflow.engine import Engine

    p, pk = jammed
    runs = {}
    for visc in ("exact", "lagged"):
        e = Engine(p.replace({"integrator.viscous": visc}), pk["pos"], pk["rad"], pk["ids"], np.random.default_rng(0))
        e.advance(2000)
        runs[visc] = e.pos[: e.n].copy()
    moved = np.hypot(*(runs["exact"] - pk["pos"]).T).max()
    diff = np.hypot(*(runs["lagged"] - runs["exact"]).T).max()
    assert moved > 1e-2
    assert diff < 0.02 * moved


def test_lagged_is_one_jacobi_sweep():
    e = free_engine([[0.0, 0.0], [1.5, 0.0], [0.0, 1.7]], [1.0, 0.9, 1.1])
    prev = np.array([[0.1, 0.2], [0.3, -0.1], [0.0, 0.05]])
    _, nw = _build(e)
    pairs = (_contacts(e, 0.02, nw), _pairs(e))[1]
    _contacts(e, 0.02, nw, lag=True, v_prev=prev)
    b = e.work
    v = np.zeros((3, 2))
    lagged_velocities(b.F, b.S, e.rad, 3, b.nc, v)
    assert pairs == {(0, 1), (0, 2)}
    for i in range(3):
        nb = [j for a, j in pairs if a == i] + [a for a, j in pairs if j == i]
        expect = (b.F[i] + prev[nb].sum(0)) / (e.rad[i] ** 2 + len(nb))
        assert np.allclose(v[i], expect, rtol=1e-14, atol=0)


def test_wall_laws_push_inward_and_vanish_at_contact():
    hop = Hopper(half_exit=1.4, half_channel=20.0, theta=math.radians(56), wall_law="linear")
    g = hop.as_array()
    # a droplet near the upper channel wall, far back
    fx, fy, side = wall_force(-200.0, 19.5, 1.0, g)
    assert fx == 0.0 and fy == pytest.approx(-(1 - 0.5), rel=1e-14) and side == 1
    fx, fy, side = wall_force(-200.0, -19.0, 1.0, g)
    assert (fx, fy, side) == (0.0, 0.0, 0)  # exactly touching: no force
    # on the upper funnel wall: the push is along the inward normal (-sin, -cos)
    t, h = 3.0, 0.4
    s, c = math.sin(hop.theta), math.cos(hop.theta)
    x, y = -t * c - h * s, 1.4 + t * s - h * c
    fx, fy, side = wall_force(x, y, 1.0, g)
    assert (fx, fy) == pytest.approx((-s * 0.6, -c * 0.6), rel=1e-12) and side == 1
    # inverse law: F0 (1/h - 1/R)
    gi = Hopper(1.4, 20.0, math.radians(56), "inverse").as_array()
    fx, fy, _ = wall_force(-200.0, 19.5, 1.0, gi)
    assert fy == pytest.approx(-(1 / 0.5 - 1), rel=1e-14)
    # corner obstacle for a droplet past the exit line, away from the funnel wall
    fx, fy, side = wall_force(0.3, 1.4 + 0.4, 1.0, g)
    dist = math.hypot(0.3, 0.4)
    assert (fx, fy) == pytest.approx((0.3 / dist * (1 - dist), 0.4 / dist * (1 - dist)), rel=1e-12) and side == 1
    # nothing beyond the exit away from the corners
    assert wall_force(2.0, 0.0, 1.0, g) == (0.0, 0.0, 0)


def test_gate_force_is_continuous_across_the_exit_corners():
    """The closed exit's gate is the whole line x = 0.  Cut at |y| = w/2, its push (here
    F0 (1 - 0.82/0.975) = 0.16) switched on and off under a droplet wedged in a corner
    pocket: at 500 droplets such a droplet chattered at ~g for 2e5 time units and the
    packing never settled."""
    hop = Hopper(half_exit=1.4, half_channel=20.0, theta=math.radians(56), wall_law="linear", blocked=True)
    g = hop.as_array()
    x, R = -0.82, 0.975
    ys = np.linspace(1.4 - 0.05, 1.4 + 0.05, 201)
    fx = np.array([wall_force(x, y, R, g)[0] for y in ys])
    fy = np.array([wall_force(x, y, R, g)[1] for y in ys])
    # Lipschitz: the linear law's forces change by at most |dy|/R per unit force direction
    step = ys[1] - ys[0]
    assert np.abs(np.diff(fx)).max() < 2 * step / R and np.abs(np.diff(fy)).max() < 2 * step / R
    # the gate's own share is F0 (1 - h/R) wherever the droplet is, at the exit or in a pocket
    open_g = Hopper(1.4, 20.0, math.radians(56), "linear").as_array()
    for y in (0.0, 1.4 + 0.03):
        gate = wall_force(x, y, R, g)[0] - wall_force(x, y, R, open_g)[0]
        assert gate == pytest.approx(-(1 - 0.82 / R), rel=1e-12)
    # and the distance used to pick wall candidates never exceeds the gate's
    assert wall_distance(x, 1.4 + 0.03, g) <= 0.82 + 1e-15


def test_exit_region_area_matches_a_polygon():
    hop = Hopper(half_exit=1.4, half_channel=10.0, theta=math.radians(56), wall_law="linear")
    for depth in (1.0, 4.0, -hop.x_meet, 12.0):
        xs = np.linspace(-depth, 0.0, 20001)
        half = np.minimum(hop.half_exit + (-xs) * math.tan(hop.theta), hop.half_channel)
        assert hop.region_area(depth) == pytest.approx(np.trapezoid(2 * half, xs), rel=1e-6)
