"""The clogging family's tail and law tests (analysis.clogging_tests) and the calibration rows that measure them."""

import math

import numpy as np
import pytest

from hopperflow.analysis import clogging_laws as cl
from hopperflow.analysis.clogging_tests import TailDeparture, VuongChoice, pooled_sizes, synthetic_runs


def test_synthetic_runs_follow_the_scenes_stop_rules():
    rng = np.random.default_rng(3)
    k, t, sizes = synthetic_runs(rng, 50.0, 8, 20, 600, ensembles=200)
    assert k.shape == t.shape == (200, 8) and sizes.shape == (200, 8, 21)
    assert (k <= 20).all() and (t <= 600).all()
    # every droplet that passed is in a size, the censored stretch included; a run stopped at its clogs has none
    assert np.allclose(np.nansum(sizes, axis=-1), t)
    assert (np.isnan(sizes[k == 20][:, -1])).all() and (k < 20).any() and (k == 20).any()
    # the censored maximum likelihood of <s> (droplets over clogs, all runs) recovers the truth: 200 x 8 runs of
    # about 12 clogs each, relative error about 1/sqrt(19000)
    assert t.sum() / k.sum() == pytest.approx(50.0, rel=0.03)
    s, o = pooled_sizes(sizes[0], k[0], 20)
    assert s.size == k[0].sum() + np.count_nonzero(k[0] < 20) and o.sum() == k[0].sum()


def test_a_runs_log_likelihoods_sum_to_the_fits():
    rng = np.random.default_rng(4)
    widths = [1.2, 1.4, 1.6, 1.8, 2.0]
    means = cl.mean_at("thomas_durian_a2", {"ln_s1": 1.0, "C": 1.2}, widths)
    k, t, _ = zip(*(synthetic_runs(rng, mu, 6, 20, 2000) for mu in means))
    pts = {w: list(zip(kk[0].tolist(), tt[0].tolist())) for w, kk, tt in zip(widths, k, t)}
    for law in ("thomas_durian", "thomas_durian_a2", "critical"):
        f = cl.fit(law, pts)
        ll = cl.run_logliks(f, pts)
        assert ll.size == 30 and ll.sum() == pytest.approx(f["loglik"], rel=1e-10)


@pytest.mark.parametrize("law, params", [("thomas_durian", {"ln_s1": 1.1, "C": 0.7, "a": 2.4}),
                                         ("critical", {"ln_A": 4.9, "w_c": 3.1, "gamma": 5.2})])
def test_mean_at_is_the_law_the_fit_recovers(law, params):
    """Counts at exactly the expected ratio, 1e4 trials a width: the fit returns the constants it was drawn
    from (Nelder-Mead to 1e-8 in the log-constants; the likelihood is flat to 1e-4 there)."""
    widths = [1.2, 1.4, 1.6, 1.8, 2.0, 2.2, 2.4]
    mean = cl.mean_at(law, params, widths)
    pts = {w: [(1e4 / (1 + m), 1e4 * m / (1 + m))] for w, m in zip(widths, mean)}
    f = cl.fit(law, pts)
    for name, v in params.items():
        assert f[name] == pytest.approx(v, rel=2e-3), name
    if law == "critical":  # no value at or past w_c
        with pytest.raises(ValueError, match="w_c = 2.0 must exceed every width"):
            cl.mean_at("critical", {**params, "w_c": 2.0}, widths)


def test_vuongs_choice_reads_the_sum_and_spread_of_the_runs_differences():
    d = np.array([1.0, 2.0, 3.0])
    v = VuongChoice(d)
    assert v.delta_aic == 12.0 and v.scale == pytest.approx(d.std() * math.sqrt(3))
    p1, p2 = v.p_values()
    assert p1 < 0.05 < p2 == 1.0
    assert v.ppf(0.5) == 12.0 and v.ppf(0.025) < 12.0 < v.ppf(0.975)
    # the AIC correction: a law 2 with two constants more must fit better by 2 to break even
    assert VuongChoice(d - 2.0, k_extra=2).delta_aic == pytest.approx(4.0)  # 2 (sum d + 2), sum d = 0
    assert not VuongChoice(np.zeros(5)).defined() and not VuongChoice(np.ones(1)).defined()


def test_vuongs_choice_never_prefers_a_law_that_fails_its_lack_of_fit_test():
    """The runs favour law 1 decisively (p ~ 1e-3): preferred while it fits; with its lack-of-fit p at or below
    FIT_LEVEL, or not checked (NaN), neither law can be called preferred, law 2 no more than before."""
    from hopperflow.analysis.clogging_tests import FIT_LEVEL

    d = np.array([1.0, 2.0, 3.0, 1.5, 2.5, 2.0])
    p1, p2 = VuongChoice(d).p_values()
    assert p1 < 1e-3 and p2 == 1.0
    assert VuongChoice(d, fit_p=(0.5, 1e-9)).p_values() == (p1, 1.0)  # law 2 failing changes nothing here
    for bad in (FIT_LEVEL, 1e-6, math.nan):
        assert VuongChoice(d, fit_p=(bad, 0.9)).p_values() == (1.0, 1.0), bad
    assert VuongChoice(-d, fit_p=(1e-6, 0.9)).p_values() == (1.0, p1)  # law 2 ahead and fitting: still preferred
    assert "lack-of-fit F test" in VuongChoice.method


def test_vuongs_choice_errs_at_its_level_when_the_runs_favour_neither():
    """Differences of mean 0: the law chosen at two-sided p <= 0.05 in close to 5% of 4000 sets of 56 runs (the
    normal approximation), each direction half of it."""
    rng = np.random.default_rng(5)
    p = np.array([VuongChoice(rng.standard_normal(56) * 3.0).p_values() for _ in range(4000)])
    for side in (0, 1):
        rate = np.mean(p[:, side] <= 0.05)
        assert abs(rate - 0.025) < 3 * math.sqrt(0.025 * 0.975 / 4000) + 0.005, (side, rate)


def test_tail_departure_is_intersection_union_for_agreement_and_bonferroni_for_departures():
    r = np.array([5.0, 3.0, 2.0])
    p_power = np.array([1e-6, 1e-3, 0.02])
    p_str = np.array([0.5, 0.01, 0.9])
    agree, dis = TailDeparture(r, p_power, p_str).p_values()
    assert agree == 0.02 and dis == 1.0  # the weakest point decides agreement; no point favours the power law
    agree, dis = TailDeparture(np.array([5.0, -3.0, 2.0]), p_power, p_str).p_values()
    assert agree == 1.0 and dis == pytest.approx(3e-3)
    agree, dis = TailDeparture(r, p_power, p_str, "stretched exponential").p_values()
    assert agree == 1.0 and dis == pytest.approx(0.03)
    assert math.isnan(TailDeparture(r, p_power, p_str).ppf(0.5))
    assert not TailDeparture(np.zeros(0), np.zeros(0), np.zeros(0)).defined()


def test_the_calibration_rows_of_the_clogging_tests_run_on_their_own_streams():
    from hopperflow.studies import calibration_clogging as cc

    tails = cc.tail_rows({"means": [3.0, 30.0], "seeds": 4, "clogs": 10, "exits": 500, "levels": [0.95],
                          "ensembles": 12})
    assert [r.statistic for r in tails] == ["tail form"] * 2 and [r.sided for r in tails] == [True, False]
    assert tails == cc.tail_rows({"means": [3.0, 30.0], "seeds": 4, "clogs": 10, "exits": 500, "levels": [0.95],
                                  "ensembles": 12})  # one seed, the same table
    case = {"law": "thomas_durian_a2", "params": {"ln_s1": 1.0, "C": 1.2}, "widths": [1.2, 1.4, 1.6, 1.8]}
    laws = cc.law_rows({"cases": [case], "seeds": 4, "clogs": 10, "exits": 500, "levels": [0.95, 0.99],
                        "ensembles": 10})
    assert len(laws) == 3 and all(r.statistic == "law choice" and r.sided for r in laws[:2])
    gate = laws[2]  # the gate's own error: the true law rejected by its lack-of-fit test, nominal FIT_LEVEL
    assert gate.statistic == "law fit" and not gate.sided and gate.nominal == pytest.approx(0.05)
    assert "thomas_durian_a2 law" in laws[0].shape
    stops = {"seeds": 4, "clogs": 10, "exits": 500, "levels": [0.95], "ensembles": 10}
    bad = [({"law": "critical", "params": {"ln_A": 1.0}, "widths": [1, 2, 3, 4]},
            r"calibration.laws.cases\[0\] \(critical\): params must be"),
           ({"law": "critical", "params": {"ln_A": 1.0, "w_c": 3.0, "gamma": 2.0}, "widths": [1, 2, 3, 4]},
            r"cases\[0\] \(critical\): critical law: w_c = 3"),
           ({"law": "crit", "params": {}, "widths": [1, 2, 3, 4]}, r"cases\[0\]\.law: one of thomas_durian"),
           ({**case, "widths": [1.2, 1.4, 1.6]}, r"at least 4 widths"),
           ({**case, "flux": [1e-3, 2e-3]}, r"cases\[0\] \(thomas_durian_a2\)\.flux: one value a point \(4\)")]
    for c, message in bad:
        with pytest.raises(ValueError, match=message):
            cc.check({"laws": {**stops, "cases": [c]}})
    with pytest.raises(ValueError, match=r"calibration.tails: needs exits"):
        cc.check({"tails": {"means": [3.0], "seeds": 4, "clogs": 10, "levels": [0.95], "ensembles": 10}})


def test_a_time_cap_ends_runs_as_the_scenes_do():
    """With the pilots' flux and time per clog at g = 1e-3, w/d 1.2 (6.4e-4 droplets per unit time, 3.4e4 time
    units a clog) and the 5e5 cap, a run sees about 5e5 / (4.6 / 6.4e-4 + 3.4e4) = 12 clogs, not 20."""
    rng = np.random.default_rng(8)
    k, t, sizes = synthetic_runs(rng, 4.6, 8, 20, 3100, 500, flux=6.4e-4, clog_time=3.4e4, max_time=5e5)
    assert 11.0 < k.mean() < 13.5 and (k < 20).all()
    assert np.allclose(np.nansum(sizes, axis=-1), t)  # the censored stretch holds what flowed before the cap


@pytest.mark.parametrize("mean", [1.3, 47.0])
def test_power_law_sizes_follow_the_law_size_tails_fits_with_the_mean_asked(mean):
    """Sizes >= 1 with P(S >= s) = s^(1 - alpha) (the discretised power law of size_tails), alpha from the mean:
    at 1.3 the tail is steep (alpha ~ 3.6) and its mean converges, so the sample mean is within 3 standard
    errors; at 47 the variance is infinite, so the law is checked through its survival at s = 2 and 10."""
    from scipy import optimize, special

    from hopperflow.analysis.clogging_tests import power_law_sizes

    s = power_law_sizes(mean)(np.random.default_rng(2), (200_000,))
    assert s.min() >= 1
    k = optimize.brentq(lambda k: special.zeta(k) - mean, 1 + 1e-9, 60)
    for x in (2, 10):  # binomial counts: 4 standard errors
        p = x ** -k
        assert abs((s >= x).mean() - p) < 4 * math.sqrt(p * (1 - p) / s.size)
    if mean < 2:
        assert abs(s.mean() - mean) < 3 * s.std() / math.sqrt(s.size)
    with pytest.raises(ValueError, match="mean above 1"):
        power_law_sizes(1.0)


def test_b4s_agreement_and_b2s_ratio_rows_measure_their_own_errors():
    """A power law at one point of <s> 3 (20 clogs a run): B4 never agrees at 0.95 in 48 sweeps (with that point
    geometric, the exponential beats the power law there, and B4 agrees, in 47 of 48); B2's two P_clog at
    equal <s> are called apart about as often as the level allows (one-sided 2.5% at 0.95: at most 7 of 96
    trials, 2.5% of 96 being 2.4; 2.1% in 2000 trials)."""
    from hopperflow.studies import calibration_clogging as cc

    spec = {"means": [3.0, 30.0], "seeds": 8, "clogs": 20, "exits": 2000, "levels": [0.95], "ensembles": 48,
            "power_points": [0], "ratio": True}
    rows = cc.tail_rows(spec)
    assert [r.statistic for r in rows] == ["tail form"] * 4 + ["ratio"]
    power, lomax = rows[2], rows[3]
    assert "size_tails' power law" in power.shape and "Lomax" in lomax.shape
    assert power.misses <= 2  # the exponential is not called better at a point whose tail is the power law
    ratio = rows[4]
    assert ratio.ensembles == 2 * 48 and ratio.misses <= 7 and "(B2)" in ratio.method
    with pytest.raises(ValueError, match=r"calibration.tails.power_points: indices into means \(0 to 1\)"):
        cc.check({"tails": {**spec, "power_points": [2]}})
