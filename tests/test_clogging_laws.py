"""The published laws of <s>(w) fitted by likelihood on clog counts (analysis/clogging_laws.py)."""

import math

import numpy as np
import pytest

from hopperflow.analysis import clogging_laws as cl

WIDTHS = (1.3, 1.5, 1.7, 1.9, 2.1, 2.3)


def _points(rng, log_mean, runs=8, droplets=4000, widths=WIDTHS):
    """Each width's runs of ``droplets`` passed: clogs ~ negative binomial, the failures before ``droplets``
    passes when each droplet's turn clogs with p = 1/(1 + <s>) (Bernoulli clogging per droplet)."""
    return {w: [(int(rng.negative_binomial(droplets, 1.0 - 1.0 / (1.0 + math.exp(log_mean(w))))), droplets)
                for _ in range(runs)] for w in widths}


def td(w, s1=2.0, c=0.8, a=2.0):
    return math.log(s1) + c * (w**a - 1.0)


def critical(w, a=3.0, wc=2.8, gamma=1.5):
    return math.log(a) - gamma * math.log(wc - w)


def test_the_counts_likelihood_is_the_censored_likelihood_of_the_geometric_sizes():
    """Sizes between clogs, the last stretch censored: the sum of ln P(size) and ln P(size >= c) under a
    geometric law with clog probability p per droplet's turn equals k ln p + T ln(1 - p) (droplets T, clogs k)."""
    rng = np.random.default_rng(3)
    p, sizes = 0.03, []
    while sum(sizes) < 500:
        sizes.append(int(rng.geometric(p)) - 1)  # droplets passed before the clog
    done, tail = sizes[:-1], 500 - sum(sizes[:-1])
    direct = sum(math.log(p) + s * math.log(1 - p) for s in done) + tail * math.log(1 - p)
    mean = (1 - p) / p
    assert cl.log_likelihood([math.log(mean)], np.array([len(done)]), np.array([500.0])) == pytest.approx(direct)


@pytest.mark.parametrize("truth, law, want", [
    (td, "thomas_durian", {"C": 0.8, "a": 2.0}),
    (td, "thomas_durian_a2", {"C": 0.8}),
    (critical, "critical", {"w_c": 2.8, "gamma": 1.5}),
])
def test_each_law_recovers_its_constants(truth, law, want):
    rng = np.random.default_rng(7)
    f = cl.fit(law, _points(rng, truth, runs=16, droplets=20000))
    assert f["converged"]
    for k, v in want.items():
        assert f[k] == pytest.approx(v, rel=0.12), (k, f)


@pytest.mark.parametrize("truth, favoured", [(td, "thomas_durian_a2"), (critical, "critical")])
def test_aic_prefers_the_law_the_clogs_came_from(truth, favoured):
    rng = np.random.default_rng(1)
    c = cl.compare(_points(rng, truth, runs=16, droplets=20000))
    if favoured == "critical":
        assert c["delta_aic"]["thomas_durian_a2"] < -10, c["delta_aic"]
    else:
        assert c["delta_aic"]["thomas_durian_a2"] > 10, c["delta_aic"]


def test_widths_without_a_clog_count_and_the_bootstrap_resamples_runs():
    rng = np.random.default_rng(2)
    pts = _points(rng, td, runs=8, droplets=3000, widths=WIDTHS + (4.0,))
    assert sum(c for c, _ in pts[4.0]) == 0  # <s> ~ 3e5: 0.07 clogs expected in its 24,000 droplets
    f = cl.fit("thomas_durian_a2", pts)
    assert f["C"] == pytest.approx(0.8, rel=0.2)
    b = cl.bootstrap(pts, 40, np.random.default_rng(0), laws=("thomas_durian_a2", "critical"))
    assert b["params"]["thomas_durian_a2"]["C"].shape == (40,) and np.isfinite(b["delta_aic"]["thomas_durian_a2"]).all()
    lo, hi = np.percentile(b["params"]["thomas_durian_a2"]["C"], [2.5, 97.5])
    assert lo < 0.8 < hi


def test_lack_of_fit_sums_the_deviance_and_the_runs_pearson_scatter_by_hand():
    """Two widths of two runs and a law fit with one <s> for both: the deviance against one <s> per width and
    the Pearson scatter of the runs about their width's hazard, written out."""
    pts = {1.0: [(4, 40), (6, 60)], 2.0: [(1, 100), (3, 100)]}
    f = {"law": "thomas_durian_a2", "mean": np.array([12.0, 12.0])}  # two constants: one degree of freedom short
    assert math.isnan(cl.lack_of_fit(f, pts)["p"]) and cl.lack_of_fit(f, pts)["dof"] == 0

    def ll(k, t, s):
        p = 1.0 / (1.0 + s)
        return k * math.log(p) + t * math.log(1.0 - p)

    pts3 = {**pts, 3.0: [(2, 300), (0, 200)]}
    f3 = {"law": "thomas_durian_a2", "mean": np.array([8.0, 40.0, 300.0])}
    got = cl.lack_of_fit(f3, pts3)
    sat = sum(ll(k, t, t / k) for k, t in ((10, 100), (4, 200), (2, 500)))
    law = ll(10, 100, 8.0) + ll(4, 200, 40.0) + ll(2, 500, 300.0)
    assert got["deviance"] == pytest.approx(2 * (sat - law))
    pearson = sum((k - t * h) ** 2 / (t * h) for runs, h in ((pts3[1.0], 0.1), (pts3[2.0], 0.02), (pts3[3.0], 0.004))
                  for k, t in runs)
    assert got["dof"] == 1 and got["dof_runs"] == 3
    assert got["dispersion"] == pytest.approx(pearson / 3)
    assert got["F"] == pytest.approx(2 * (sat - law) / (pearson / 3))


def test_lack_of_fit_passes_the_law_the_clogs_came_from_and_rejects_a_law_they_contradict():
    """Runs from the a = 2 law at six widths: its lack-of-fit p is spread over (0, 1) (rejected at 0.05 in
    about 5% of sweeps; 40 sweeps, at most 7 rejections, the binomial's 0.995 quantile at 5% being 6); the same
    law fitted to runs whose <s> dips at one width, by a factor 3 (hundreds of clogs a width), is rejected."""
    rng = np.random.default_rng(21)
    ps = [cl.lack_of_fit(cl.fit("thomas_durian_a2", p), p)["p"]
          for p in (_points(rng, td, runs=8, droplets=3000) for _ in range(40))]
    assert sum(p <= 0.05 for p in ps) <= 7 and 0.2 < float(np.median(ps)) < 0.8, ps
    dip = _points(rng, lambda w: td(w) - (math.log(3.0) if w == 1.7 else 0.0), runs=8, droplets=3000)
    assert cl.lack_of_fit(cl.fit("thomas_durian_a2", dip), dip)["p"] < 1e-4


def test_lack_of_fit_scales_by_the_runs_scatter_so_packings_that_differ_do_not_fail_a_true_law():
    """Each run's own <s> scattered 40% (lognormal) about the law's, as packings that clog more or less than
    each other: the deviance alone (a chi-square on widths - constants) rejects the true law in most sweeps,
    the F test over the runs' scatter in about its level's share."""
    from scipy import stats

    rng = np.random.default_rng(22)
    f_rej = chi_rej = 0
    for _ in range(30):
        pts = {w: [(int(rng.negative_binomial(20000, 1.0 - 1.0 / (1.0 + math.exp(td(w) + 0.4 * rng.standard_normal()))
                                              )), 20000) for _ in range(8)] for w in WIDTHS}
        lof = cl.lack_of_fit(cl.fit("thomas_durian_a2", pts), pts)
        f_rej += lof["p"] <= 0.05
        chi_rej += stats.chi2.sf(lof["deviance"], lof["dof"]) <= 0.05
        assert lof["dispersion"] > 3  # the scatter is seen
    assert chi_rej >= 20 and f_rej <= 5, (chi_rej, f_rej)
