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
