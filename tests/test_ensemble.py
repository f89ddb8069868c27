"""The ensemble estimator: means over runs with their standard error, pooled tail fits with a bootstrap over
whole runs, and the rule that too few runs give no interval."""

import math

import numpy as np
import pytest
from scipy import stats

from hopperflow.analysis import ensemble
from hopperflow.analysis.tails import power_law_sample


def test_standard_error_of_a_mean_over_runs_is_s_over_root_n():
    e = ensemble.mean_over_runs([1.0, 2.0, 3.0, 4.0, 5.0])
    assert e.estimate == 3.0 and e.n == 5
    assert e.se == pytest.approx(math.sqrt(2.5 / 5), rel=1e-12)  # sample variance 2.5
    # the bootstrap over runs spreads as the plug-in standard error, s sqrt((n - 1)/n) / sqrt(n)
    assert e.replicates.std() == pytest.approx(math.sqrt(2.0 / 5), rel=0.08)


def test_standard_error_of_normal_runs_matches_the_known_sigma_over_root_n():
    rng = np.random.default_rng(1)
    sigma, n = 2.0, 8
    ses = [ensemble.mean_over_runs(rng.normal(5.0, sigma, n), replicates=10).se for _ in range(2000)]
    assert np.mean(np.square(ses)) == pytest.approx(sigma**2 / n, rel=0.05)  # E[s^2/n] = sigma^2/n


def test_runs_without_a_value_keep_their_place_but_do_not_count():
    e = ensemble.mean_over_runs([1.0, math.nan, 3.0])
    assert e.n == 2 and e.estimate == 2.0 and np.isnan(e.per_run[1]) and e.per_run.size == 3


@pytest.mark.parametrize("n", [1, 2, 3])
def test_fewer_runs_than_the_stated_minimum_give_no_bootstrap(n):
    assert n < ensemble.MIN_RUNS_BOOTSTRAP
    e = ensemble.mean_over_runs(np.arange(n, dtype=float))
    assert e.n == n and np.isnan(e.replicates).all()
    assert all(math.isnan(x) for x in ensemble.percentile_interval(e.replicates))
    assert all(math.isnan(x) for x in ensemble.pooled_broad_lr([np.arange(1.0, 50.0)] * n).interval())
    # a mean's t interval needs only a standard error (2 runs)
    defined = [math.isfinite(x) for x in e.interval()]
    assert defined == [n >= ensemble.MIN_RUNS_SE] * 2
    assert math.isnan(e.se) if n < ensemble.MIN_RUNS_SE else math.isfinite(e.se)


def test_a_mean_over_runs_has_the_t_interval():
    e = ensemble.mean_over_runs([1.0, 2.0, 3.0, 4.0])
    t = stats.t.ppf(0.975, 3)
    assert e.method == "Student t over runs" and e.t_dof == 3
    assert e.interval() == pytest.approx((2.5 - t * e.se, 2.5 + t * e.se), rel=1e-12)


def _misses(rng, n, confidence, trials, interval):
    """How often the interval of a mean of n normal runs misses the true mean, with its binomial sd."""
    miss = 0
    for _ in range(trials):
        lo, hi = interval(rng.normal(3.0, 2.0, n), confidence)
        miss += not lo <= 3.0 <= hi
    nominal = 1.0 - confidence
    return miss / trials, math.sqrt(nominal * (1 - nominal) / trials)


@pytest.mark.parametrize("n", [4, 8])
@pytest.mark.parametrize("confidence", [0.95, 1.0 - 0.05 / 4])  # alone, and at a Holm step of four
def test_the_t_interval_of_a_mean_covers_at_its_nominal_level(n, confidence):
    rng = np.random.default_rng(100 + n)
    miss, sd = _misses(rng, n, confidence, 3000,
                       lambda v, c: ensemble.mean_over_runs(v, replicates=1, rng=rng).interval(c))
    assert abs(miss - (1.0 - confidence)) < 3.5 * sd, miss


def test_the_percentile_bootstrap_of_a_mean_over_four_runs_does_not():
    """The defect the t interval fixes: 4 runs, 95% percentile bootstrap of the mean misses far more than 5%."""
    rng = np.random.default_rng(7)

    def boot(v, c):
        return ensemble.percentile_interval(ensemble.mean_over_runs(v, replicates=400, rng=rng).replicates, c)

    assert _misses(rng, 4, 0.95, 400, boot)[0] > 0.10


def test_what_a_bootstrap_over_n_runs_can_resolve():
    assert ensemble.one_run_resample(4) == pytest.approx(4.0**-3)  # 4 * 4**-4 = 1.6%
    assert ensemble.bootstrap_resolves(4, 0.95) and not ensemble.bootstrap_resolves(3, 0.95)
    assert not ensemble.bootstrap_resolves(4, 1 - 0.05 / 3)  # tail 0.83% < 1.6%
    assert ensemble.min_runs_bootstrap(0.95) == ensemble.MIN_RUNS_BOOTSTRAP == 4
    assert ensemble.min_runs_bootstrap(1 - 0.05 / 10) == 5 and ensemble.min_runs_bootstrap(1 - 0.05 / 32) == 6


def test_the_delta_method_of_a_ratio_and_a_sum_of_means():
    a, b = ensemble.StudentT(2.0, 0.1, 3.0), ensemble.StudentT(4.0, 0.2, 7.0)
    s = ensemble.delta_t(lambda x, y: x + y, [a, b])
    assert s.loc == 6.0 and s.scale == pytest.approx(math.sqrt(0.05), rel=1e-6)
    assert s.dof == pytest.approx(0.05**2 / (0.01**2 / 3 + 0.04**2 / 7), rel=1e-6)  # Welch-Satterthwaite
    r = ensemble.delta_t(lambda x, y: x / y, [a, b])
    assert r.loc == 0.5 and r.scale == pytest.approx(math.hypot(0.1 / 4, 2 * 0.2 / 16), rel=1e-6)
    assert ensemble.delta_t(lambda x, y: math.nan * x, [a, b]) is None


def test_the_chi_square_interval_of_a_spread_covers_at_its_nominal_level():
    rng = np.random.default_rng(8)
    miss, trials = 0, 2000
    for _ in range(trials):
        x = rng.normal(0, 3.0, 5)
        lo, hi = ensemble.dist_interval(ensemble.SdChi2(float(x.std(ddof=1)), 4), 0.95)
        miss += not lo <= 3.0 <= hi
    assert abs(miss / trials - 0.05) < 3.5 * math.sqrt(0.05 * 0.95 / trials)
    d = ensemble.SdChi2(2.0, 7)
    assert d.cdf(-1.0) == d.cdf(0.0) == 0.0 and d.cdf(math.inf) == pytest.approx(1.0)
    assert d.ppf(0.025) < 2.0 < d.ppf(0.975)


def _runs(rng, alpha, n_runs, size):
    return [power_law_sample(rng, alpha, 1.0, size) for _ in range(n_runs)]


def test_the_bootstrap_over_runs_recovers_alpha_within_its_interval():
    rng = np.random.default_rng(3)
    fit, alpha = ensemble.pooled_alpha(_runs(rng, 2.0, 8, 400), rng=rng)
    lo, hi = alpha.interval()
    assert lo < 2.0 < hi and hi - lo < 0.3
    assert alpha.estimate == fit["alpha"] and alpha.n == 8 and np.isfinite(alpha.per_run).all()
    assert alpha.replicates.size == ensemble.RUN_REPLICATES and np.isfinite(alpha.replicates).all()


def test_the_interval_over_runs_covers_alpha_about_as_often_as_it_says():
    rng = np.random.default_rng(4)
    inside = 0
    trials = 30
    for _ in range(trials):
        _, alpha = ensemble.pooled_alpha(_runs(rng, 1.8, 6, 200), replicates=200, rng=rng)
        lo, hi = alpha.interval()
        inside += lo <= 1.8 <= hi
    assert inside >= 0.8 * trials  # nominal 95%; a percentile bootstrap over 6 runs covers a little less


def test_the_bootstrap_sees_runs_that_differ_where_pooled_intervals_do_not():
    """Runs with different exponents: the interval over runs is wider than the one run's own error says."""
    rng = np.random.default_rng(5)
    runs = [power_law_sample(rng, a, 1.0, 500) for a in (1.6, 2.4, 1.6, 2.4, 1.6, 2.4)]
    fit, alpha = ensemble.pooled_alpha(runs, rng=rng)
    lo, hi = alpha.interval()
    assert hi - lo > 2 * 1.96 * fit["alpha_err"]
    assert np.ptp(alpha.per_run) > 0.5


def test_the_broad_likelihood_ratio_tells_a_power_law_from_an_exponential():
    rng = np.random.default_rng(6)
    assert ensemble.broad_lr(power_law_sample(rng, 1.8, 1.0, 2000)) > 0
    assert ensemble.broad_lr(rng.exponential(1.0, 2000)) < 0
    e = ensemble.pooled_broad_lr([rng.exponential(1.0, 300) for _ in range(5)], rng=rng)
    assert e.n == 5 and e.interval()[1] < 0


def test_a_grid_of_ensembles_becomes_padded_arrays():
    grid = np.full((2,), None, object)
    grid[0] = ensemble.mean_over_runs([1.0, 2.0, 3.0, 4.0])
    arr = ensemble.grid_arrays(grid, width=5)
    assert arr["per_run"].shape == (2, 5) and np.isnan(arr["per_run"][0, 4]) and np.isnan(arr["per_run"][1]).all()
    assert arr["estimate"][0] == 2.5 and np.isnan(arr["estimate"][1]) and arr["n"][0] == 4
    assert arr["replicates"].shape == (2, ensemble.RUN_REPLICATES)
    assert arr["ci_low"][0] < 2.5 < arr["ci_high"][0]


def test_a_ratio_of_means_on_the_log_never_reaches_below_zero_and_matches_the_delta_method_when_tight():
    # wide: the delta method on the ratio itself reaches below 0, on its log never
    a, b = ensemble.StudentT(2.0, 0.3, 7.0), ensemble.StudentT(1.0, 0.6, 7.0)
    lin = ensemble.delta_t(lambda x, y: x / y, [a, b])
    log = ensemble.log_ratio_t(a, b)
    assert lin.ppf(0.025) < 0 < log.ppf(0.025) < 2.0 < log.ppf(0.975)
    assert log.ppf(0.5) == pytest.approx(2.0) and float(log.cdf(2.0)) == pytest.approx(0.5)
    assert float(log.cdf(0.0)) == 0.0 and float(log.cdf(-1.0)) == 0.0 and float(log.cdf(math.inf)) == 1.0
    # symmetric in the factor: the interval's ends are 2 x and 2 / x
    lo, hi = ensemble.dist_interval(log, 0.9)
    assert lo * hi == pytest.approx(4.0)
    # tight: the two agree to first order (relative errors 0.5% and 0.5%)
    a, b = ensemble.StudentT(2.0, 0.01, 20.0), ensemble.StudentT(1.0, 0.005, 20.0)
    lin, log = ensemble.delta_t(lambda x, y: x / y, [a, b]), ensemble.log_ratio_t(a, b)
    assert ensemble.dist_interval(log, 0.95) == pytest.approx(ensemble.dist_interval(lin, 0.95), rel=1e-3)
    assert ensemble.log_ratio_t(ensemble.StudentT(-1.0, 0.1, 5.0), b) is None  # a negative mean: no log


def test_a_grid_names_the_method_of_the_points_that_have_an_interval():
    grid = np.array([ensemble.mean_over_runs([1.0]), ensemble.mean_over_runs([1.0, 2.0, 3.0])], object)
    assert grid[0].method == "bootstrap over runs" and np.isnan(grid[0].interval()[0])  # one run: no interval
    assert ensemble.grid_method(grid) == "Student t over runs"
