"""The tail form of censored avalanche sizes (analysis/size_tails.py): each model recovered from its own samples,
the censored fit unbiased, and the exponential verdict's false-alarm rate measured on geometric sizes."""

import math

import numpy as np
import pytest

from hopperflow.analysis import size_tails as st


def _continuous(rng, form, n, s_min, **par):
    """Continuous samples whose floor follows the discretised model exactly: P(floor(X) >= s) = S(s)."""
    u = rng.random(n)
    if form == "exponential":
        return s_min - np.log(u) / par["lam"]
    if form == "power law":
        return s_min * u ** (-1.0 / (par["alpha"] - 1.0))
    return (float(s_min) ** par["beta"] - np.log(u) / par["lam"]) ** (1.0 / par["beta"])


def runs_of(rng, form, droplets, runs, s_min=1, **par):
    """Avalanche sizes as runs record them: sizes drawn one after another until a run's droplets are spent,
    the last stretch censored at what is left (observed False)."""
    sizes, seen = [], []
    for _ in range(runs):
        left = droplets
        while True:
            s = int(np.floor(_continuous(rng, form, 1, s_min, **par)[0]))
            if s >= left:
                sizes.append(left)
                seen.append(False)
                break
            sizes.append(s)
            seen.append(True)
            left -= s
    return np.array(sizes), np.array(seen)


@pytest.mark.parametrize("form, par, key, want, tol", [
    ("exponential", {"lam": 0.01}, "lam", 0.01, 0.08),
    ("power law", {"alpha": 2.5}, "alpha", 2.5, 0.08),
    ("stretched exponential", {"lam": 0.3, "beta": 0.5}, "beta", 0.5, 0.1),
])
def test_each_form_is_told_from_its_own_censored_samples(form, par, key, want, tol):
    """One seed's ensemble per form (a 5% test misjudges the exponential in one seed in twenty: that rate is
    measured below, not here)."""
    rng = np.random.default_rng(12)
    sizes, seen = runs_of(rng, form, droplets=40_000, runs=8, **par)
    assert (~seen).sum() == 8 and seen.sum() > 300
    out = st.tail_form(sizes, seen)
    assert out["verdict"] == form, out
    assert abs(out[key] - want) < tol * want, out


def test_the_censored_exponential_fit_is_unbiased_where_dropping_the_censored_stretch_is_not():
    """Short runs, so the stretch after the last clog (the longest on average: the inspection paradox) is a
    large share: the censored maximum likelihood recovers lam; leaving those stretches out overestimates it."""
    rng = np.random.default_rng(5)
    lam, fits, naive = 0.02, [], []
    for _ in range(300):
        sizes, seen = runs_of(rng, "exponential", droplets=150, runs=8, lam=lam)
        fits.append(st.fit_exponential(sizes.astype(float), seen, 1)["lam"])
        done = sizes[seen].astype(float)
        naive.append(-math.log(np.sum(done - 1) / (np.sum(done - 1) + done.size)))
    assert abs(np.mean(fits) / lam - 1) < 0.03
    assert np.mean(naive) / lam > 1.1


def test_the_exponential_is_rejected_about_as_often_as_its_two_tests_allow():
    """Geometric sizes (the Poisson clogging law): the verdict is not 'exponential' in at most the two tests'
    0.05 each (0.0975 if independent); measured over 200 ensembles, its binomial 3-sigma above that bounds it."""
    rng = np.random.default_rng(2)
    wrong = sum(st.tail_form(*runs_of(rng, "exponential", droplets=2000, runs=8, lam=0.05))["verdict"]
                != "exponential" for _ in range(200))
    assert wrong / 200 <= 0.0975 + 3 * math.sqrt(0.0975 * 0.9025 / 200)


def test_too_few_avalanches_or_no_spread_leave_the_form_undecided():
    assert st.tail_form(np.array([3, 5, 8, 40]), np.array([True, True, True, False]))["verdict"] == "undecided"
    ones = st.tail_form(np.ones(30, int), np.ones(30, bool))
    assert ones["verdict"] == "undecided" and ones["lam"] == math.inf
    # sizes below s_min are not the tail
    rng = np.random.default_rng(4)
    sizes, seen = runs_of(rng, "exponential", droplets=5000, runs=4, lam=0.05)
    out = st.tail_form(sizes, seen, s_min=20)
    assert out["n_tail"] == int((sizes >= 20).sum()) and out["s_min"] == 20


def test_the_observable_pools_every_runs_sizes_with_their_censoring():
    from hopperflow.analysis import observables as obs

    rng = np.random.default_rng(8)
    runs = [runs_of(rng, "exponential", droplets=3000, runs=1, lam=0.02) for _ in range(4)]
    pooled = st.tail_form(np.concatenate([s for s, _ in runs]), np.concatenate([o for _, o in runs]))
    assert obs.avalanche_tail_form(runs) == pooled and pooled["n_tail"] == sum(s.size for s, _ in runs)
