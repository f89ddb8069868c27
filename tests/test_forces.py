"""Contact forces (forces.py): they cancel in pairs, and the law is repulsive and linear in the overlap."""

import numpy as np
import pytest
from conftest import _forces, free_engine, random_dense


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
