"""Measured coverage of the intervals over runs (analysis.coverage): the percentile bootstrap over 8 runs misses
far more often than its level, Student's t does not."""

import numpy as np
import pytest
from scipy import stats

from hopperflow.analysis import coverage as cv


def _normal(rng, m, n):
    return rng.normal(size=(m, n))


def test_the_percentile_bootstrap_over_8_runs_misses_too_often_and_t_does_not():
    """At 0.99, 2000 ensembles of 8 normal runs: the percentile bootstrap misses about 6% (5 times nominal,
    far beyond the Monte Carlo error of 0.22%), Student's t its nominal 1%."""
    got = {m: cv.miss_rate(m, _normal, 0.0, 8, 0.99, 2000, np.random.default_rng(7), replicates=1000)
           for m in ("Student t", "percentile bootstrap")}
    assert got["Student t"].delivers and not got["percentile bootstrap"].delivers
    assert got["percentile bootstrap"].rate > 3 * got["percentile bootstrap"].nominal
    assert got["Student t"].mc_se == pytest.approx(np.sqrt(0.01 * 0.99 / 2000))


def test_student_t_over_8_runs_delivers_on_mild_skew_and_not_on_strong_skew():
    """Skewed per-run values bend t's coverage too (95%, 4000 ensembles of 8): skewness 0.5 about 5.2%, within
    Monte Carlo error; 0.95 about 7%, beyond it. Which holds for the real runs is the calibration's to measure."""
    def rate(skew):
        return cv.miss_rate("Student t", cv.skew_normal(1.0, 0.3, skew), 1.0, 8, 0.95, 4000,
                            np.random.default_rng(3))
    assert rate(0.5).delivers and not rate(0.95).delivers


def test_the_jackknife_of_a_mean_is_students_t():
    x = np.random.default_rng(0).lognormal(size=(50, 8))
    for a, b in zip(cv.jackknife_interval(x, 0.99), cv.t_interval(x, 0.99)):
        np.testing.assert_allclose(a, b, rtol=1e-12)


def test_skew_normal_has_the_moments_asked_for():
    x = cv.skew_normal(2.0, 0.5, -0.6)(np.random.default_rng(1), 1, 400_000)[0]
    assert x.mean() == pytest.approx(2.0, abs=0.005) and x.std() == pytest.approx(0.5, rel=0.01)
    assert stats.skew(x) == pytest.approx(-0.6, abs=0.03)


def test_a_method_delivers_when_the_exact_interval_of_its_miss_rate_reaches_the_nominal():
    at = cv.Coverage("m", 8, 0.99, 10_000, 100)      # exactly nominal
    above = cv.Coverage("m", 8, 0.99, 10_000, 140)   # 4 Monte Carlo SE above
    assert at.delivers and not above.delivers
    lo, hi = above.exact_interval()
    assert lo > 0.01 and hi > above.rate > lo


def test_every_method_brackets_the_mean_of_a_wide_ensemble():
    x = np.random.default_rng(2).normal(5.0, 1.0, (20, 8))
    rng = np.random.default_rng(0)
    for name, fn in cv.METHODS.items():
        lo, hi = fn(x, 0.9, rng=rng, replicates=400)
        m = x.mean(1)
        assert (lo < m).all() and (m < hi).all(), name
