"""Verlet neighbour lists (neighbours.py): exactly the pairs within reach, and no overlap missed during a run."""

import numpy as np
import pytest
from conftest import _build, _contacts, _pairs, free_engine, params, random_dense

from hopperflow.neighbours import all_pairs_overlaps, listed_pairs
from hopperflow.state import C_SKIN, S_REBUILDS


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
