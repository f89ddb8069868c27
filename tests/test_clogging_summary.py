"""The clogging scene's summary (summaries_clogging.py) on run files whose clogs are drawn from a known law."""

import math

import numpy as np
import pytest
import xarray as xr
import yaml

from hopperflow.analysis import clogging_laws as cl
from hopperflow.analysis import observables as obs
from hopperflow.summaries_clogging import summarize_clogging

GS = (0.005, 0.01, 0.02)
WIDTHS = (1.2, 1.4, 1.6, 1.8, 2.0)
SEEDS = (1, 2, 3, 4)


def ln_mean(w, g):
    """A Thomas-Durian law whose constant C grows with g (a larger force clogs less)."""
    return math.log(2.0) + 40.0 * g * (w**2 - 1.0)


def _run_file(path, rng, w, g, seed, droplets=3000, arch=lambda rng, w, n: rng.integers(2, 5, n), mean=None,
              draw=None):
    """A fixed-g run file as the engine writes its clog record: geometric sizes between clogs (mean ``mean``,
    else exp(ln_mean(w, g))), or ``draw(rng, n)``'s, until ``droplets`` have passed (the last stretch censored),
    an arch of ``arch(rng, w, clogs)`` droplets at each clog (2 to 4)."""
    p = 1.0 / (1.0 + (math.exp(ln_mean(w, g)) if mean is None else mean))
    sizes = []
    while sum(sizes) < droplets:
        chunk = draw(rng, 256) if draw is not None else rng.geometric(p, 256) - 1
        sizes.extend(int(x) for x in chunk)
    cum = np.cumsum(sizes)
    sizes = sizes[:int(np.searchsorted(cum, droplets, side="left"))]  # the clogs before `droplets` have passed
    cfg = {"driving": {"mode": "fixed", "g": g}, "hopper": {"exit_width": w}, "run": {"seed": seed}}
    ds = xr.Dataset({"exit_time": ("exit", np.arange(droplets, dtype=float)),
                     "clog_exits": ("clog", np.array(sizes, np.int64)),
                     "arch_size": ("clog", np.asarray(arch(rng, w, len(sizes))).astype(np.int64))},
                    attrs={"config": yaml.safe_dump(cfg), "stop_reason": "exits"})
    ds.to_netcdf(path)
    return path


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    d = tmp_path_factory.mktemp("clogging")
    rng = np.random.default_rng(9)
    return [_run_file(d / f"w{w}_g{g}_seed{k}.nc", rng, w, g, k) for g in GS for w in WIDTHS for k in SEEDS]


def test_the_summary_reads_every_point_from_the_observables(runs):
    s = summarize_clogging([str(p) for p in runs], laws_bootstrap=20)
    assert list(s.g.values) == list(GS) and list(s.exit_width.values) == list(WIDTHS)
    assert np.allclose(s.deformation.values, GS)  # g R^2 / F0 at R = 1
    for i, g in enumerate(GS):
        for j, w in enumerate(WIDTHS):
            mine = [str(p) for p in runs if f"w{w}_g{g}_" in str(p)]
            counts = [obs.clog_counts(xr.load_dataset(f)) for f in mine]
            k, t = sum(c for c, _ in counts), sum(d for _, d in counts)
            assert s.mean_avalanche.values[i, j] == pytest.approx(t / k)
            assert s.p_clog.values[i, j] == pytest.approx(k / t)
            assert 2.0 <= s.arch_size.values[i, j] <= 4.0
            sizes = np.concatenate([obs.avalanche_sizes(xr.load_dataset(f))[0] for f in mine])
            # P(S >= 1) = 1 - P(S = 0): every avalanche is at risk at size 0, the censored ones too
            assert s.avalanche_survival.values[i, j, 0] == pytest.approx(1.0 - np.mean(sizes == 0))
    # geometric sizes: the tail is called exponential nearly everywhere (5% tests, 15 points)
    assert (s.tail_form.values == "exponential").sum() >= 12


def test_the_laws_are_fitted_per_g_as_clogging_laws_fits_them(runs):
    s = summarize_clogging([str(p) for p in runs], laws_bootstrap=20)
    for i, g in enumerate(GS):
        pts = {w: [obs.clog_counts(xr.load_dataset(str(p))) for p in runs if f"w{w}_g{g}_" in str(p)]
               for w in WIDTHS}
        want = cl.fit("thomas_durian_a2", pts)
        assert s.law_thomas_durian_a2_C.values[i] == pytest.approx(want["C"])
        assert s.law_thomas_durian_a2_C.values[i] == pytest.approx(40.0 * g, rel=0.25)
        lo, hi = s.law_thomas_durian_a2_C_ci_low.values[i], s.law_thomas_durian_a2_C_ci_high.values[i]
        assert lo <= want["C"] <= hi
        assert np.isfinite(s.law_thomas_durian_a2_delta_aic.values[i])
    curve = s.law_mean_avalanche.sel(law="thomas_durian_a2").values
    assert np.all(np.diff(curve, axis=1) > 0)  # <s> rises with the width along each fitted curve
    # w*, where the a = 2 fit reaches <s> = 100, and its interval from each resample's own fit
    from hopperflow.summaries_clogging import w_star

    for i, g in enumerate(GS):
        want = math.sqrt(1.0 + (math.log(100.0) - math.log(2.0)) / (40.0 * g))
        assert s.law_w_star.values[i] == pytest.approx(float(w_star(s.law_thomas_durian_a2_ln_s1.values[i],
                                                                     s.law_thomas_durian_a2_C.values[i])))
        assert s.law_w_star.values[i] == pytest.approx(want, rel=0.1)
        assert s.law_w_star_ci_low.values[i] <= s.law_w_star.values[i] <= s.law_w_star_ci_high.values[i]


def test_one_run_per_width_leaves_the_laws_intervals_undefined(tmp_path):
    rng = np.random.default_rng(4)
    one = [str(_run_file(tmp_path / f"w{w}.nc", rng, w, 0.01, 1)) for w in WIDTHS]
    s = summarize_clogging(one, laws_bootstrap=10)
    assert np.isfinite(s.law_thomas_durian_a2_C.values).all()
    assert np.isnan(s.law_thomas_durian_a2_C_ci_low.values).all() and np.isnan(s.law_w_star_ci_low.values).all()


def test_compliance_runs_are_refused(tmp_path, runs):
    ds = xr.load_dataset(runs[0])
    ds.attrs["config"] = yaml.safe_dump({"driving": {"mode": "compliance", "rate": 1e-3, "stiffness": 1e-4}})
    ds.to_netcdf(tmp_path / "c.nc")
    with pytest.raises(ValueError, match="fixed-g runs only"):
        summarize_clogging([str(tmp_path / "c.nc")])


@pytest.mark.parametrize("name", ["clogsurvival", "clogmean", "clogcollapse", "clogarch"])
def test_the_scenes_figures_draw_their_fits_readably(runs, name):
    from test_figures_readable import unreadable

    from hopperflow.figures import draw

    s = summarize_clogging([str(p) for p in runs], laws_bootstrap=20)
    fig = draw(name, s)
    assert sum(len(ax.lines) + len(ax.collections) for ax in fig.axes) > 0
    assert unreadable(fig) == []


def test_the_beyond_the_paper_family_judges_its_trends_within_itself(tmp_path):
    """Six widths at three g, eight runs each, <s> rising with w/d and with g, arches growing with w/d: B1 and B3
    agree at every g, and B2 at each width and pair of neighbouring g (P_clog's ratio below 1); the sizes
    are geometric, so B4 agrees (the exponential beats the power law at every point) and B4s finds no departure;
    B5, one row per g, is judged by Vuong's test over the runs (its interval that of the AIC difference)."""
    from hopperflow.analysis import claims_beyond

    rng = np.random.default_rng(6)
    widths = (1.2, 1.3, 1.4, 1.5, 1.6, 1.7)
    files = [str(_run_file(tmp_path / f"w{w}_g{g}_seed{k}.nc", rng, w, g, k, droplets=4000,
                           arch=lambda rng, w, n: 1 + rng.poisson(4 * (w - 1.0), n)))
             for g in GS for w in widths for k in range(1, 9)]
    summary = summarize_clogging(files)
    claims = claims_beyond.clogging_claims(summary)
    verdict = {c.claim_id: c.verdict for c in claims}
    assert {k for k in verdict if k.startswith(("B1", "B3"))} == {f"B{n}-g{g:g}" for n in (1, 3) for g in GS}
    assert all(verdict[f"B1-g{g:g}"] == "agrees" for g in GS), verdict
    assert all(verdict[f"B3-g{g:g}"] == "agrees" for g in GS), verdict
    b2 = {k: v for k, v in verdict.items() if k.startswith("B2")}
    assert set(b2) == {f"B2-w{w:g}-g{lo:g}-{hi:g}" for w in widths for lo, hi in zip(GS, GS[1:])}
    assert set(b2.values()) == {"agrees"}, b2
    assert verdict["B4"] == "agrees" and verdict["B4s"] == "unresolved"
    b5 = [c for c in claims if c.claim_id.startswith("B5")]
    assert [c.claim_id for c in b5] == [f"B5-g{g:g}" for g in GS] and len(verdict) == 6 + 12 + 2 + 3
    for c, g in zip(b5, GS):  # the estimate is the AIC difference of the two fits, inside its own interval
        counts = {w: list(zip(*(summary[v].sel(g=g, exit_width=w).values.tolist()
                                for v in ("n_clogs_per_seed", "n_droplets_per_seed")))) for w in widths}
        f = cl.compare(counts, ("thomas_durian", "critical"))
        assert c.measured.value == pytest.approx(f["delta_aic"]["thomas_durian"], abs=1e-6)
        assert c.ci_low < c.measured.value < c.ci_high

    # the command line writes the family's rows and its own section; the paper's ledger is not asked for
    from hopperflow import cli

    path = tmp_path / "clogging.nc"
    summary.to_netcdf(path)
    assert cli.main(["claims", str(path), "-o", str(tmp_path / "c.csv"), "--markdown", str(tmp_path / "c.md")]) == 0
    rows = (tmp_path / "c.csv").read_text().splitlines()
    assert len(rows) == 1 + 23 and all(r.startswith("B") for r in rows[1:])
    page = (tmp_path / "c.md").read_text()
    assert "## Beyond the paper" in page and "Holm's correction over them alone" in page
    assert cli.main(["claims", str(path), str(path), "-o", str(tmp_path / "d.csv")]) == 2  # two of one summary
    # the ledger's figure is the paper's: refused for the family alone, before anything is written
    assert cli.main(["claims", str(path), "--figure", str(tmp_path / "c.pdf")]) == 2
    assert not (tmp_path / "c.pdf").exists()


LAW_WIDTHS = (1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7)


@pytest.mark.parametrize(("law", "params", "verdict"), [
    ("critical", {"ln_A": 0.0, "w_c": 2.0, "gamma": 3.0}, "disagrees"),
    ("thomas_durian", {"ln_s1": 0.3, "C": 1.5, "a": 2.0}, "agrees")])
def test_b5_names_the_law_the_sizes_were_drawn_from_when_the_runs_are_long(tmp_path, law, params, verdict):
    """<s>(w/d) from one law at eight widths, eight runs of 1e5 droplets (thousands of clogs a point, far more
    than the scene's 20 a run, where the calibration study finds B5 without power): B5 prefers the true law,
    Thomas & Durian's (agrees) or the critical divergence (disagrees), and B4 agrees, the sizes geometric."""
    from hopperflow.analysis import claims_beyond

    means = cl.mean_at(law, params, LAW_WIDTHS)
    rng = np.random.default_rng(11)
    files = [str(_run_file(tmp_path / f"w{w}_seed{k}.nc", rng, w, 0.01, k, droplets=100_000, mean=mu))
             for w, mu in zip(LAW_WIDTHS, means) for k in range(1, 9)]
    verdicts = {c.claim_id: c for c in claims_beyond.clogging_claims(summarize_clogging(files, laws_bootstrap=4))}
    b5 = verdicts["B5-g0.01"]
    assert b5.verdict == verdict, (b5.measured.value, b5.p_values())
    assert (b5.measured.value > 0) == (verdict == "agrees")  # the AIC difference's sign names the preferred law
    assert verdicts["B4"].verdict == "agrees"


def test_b5_is_unresolved_where_the_law_ahead_does_not_fit(tmp_path):
    """The critical law's <s> with one width's <s> five times its law's (long runs, as above): AIC still ranks
    the two laws and Vuong's test decides between them, but the one ahead fails its lack-of-fit test, so B5
    names neither; the summary stores each law's lack-of-fit p."""
    from hopperflow.analysis import claims_beyond

    means = cl.mean_at("critical", {"ln_A": 0.0, "w_c": 2.0, "gamma": 3.0}, LAW_WIDTHS)
    means[4] *= 5.0
    rng = np.random.default_rng(13)
    files = [str(_run_file(tmp_path / f"w{w}_seed{k}.nc", rng, w, 0.01, k, droplets=100_000, mean=mu))
             for w, mu in zip(LAW_WIDTHS, means) for k in range(1, 9)]
    s = summarize_clogging(files, laws_bootstrap=0)
    assert float(s["law_critical_lack_of_fit_p"].sel(g=0.01)) < 1e-6
    assert float(s["law_thomas_durian_lack_of_fit_p"].sel(g=0.01)) < 1e-6
    b5 = next(c for c in claims_beyond.clogging_claims(s) if c.claim_id == "B5-g0.01")
    assert b5.measured.dist.z != 0 and b5.p_values() == (1.0, 1.0)
    assert b5.verdict == "unresolved"


def test_b4_disagrees_where_one_points_sizes_follow_a_power_law(tmp_path):
    """Six widths at one g, eight runs of 4000 droplets; at w/d 1.4 the sizes follow size_tails' power law
    (mean 5): B4 disagrees (the power law better there, Bonferroni over the points), where with that point
    geometric it agrees."""
    from hopperflow.analysis import claims_beyond
    from hopperflow.analysis.clogging_tests import power_law_sizes

    widths = (1.2, 1.3, 1.4, 1.5, 1.6, 1.7)
    rng = np.random.default_rng(12)
    verdict = {}
    for odd in (None, 1.4):
        files = [str(_run_file(tmp_path / f"{odd}_w{w}_seed{k}.nc", rng, w, 0.01, k, droplets=4000, mean=5.0,
                               draw=power_law_sizes(5.0) if w == odd else None))
                 for w in widths for k in range(1, 9)]
        claims = claims_beyond.clogging_claims(summarize_clogging(files, laws_bootstrap=4))
        verdict[odd] = next(c.verdict for c in claims if c.claim_id == "B4")
    assert verdict == {None: "agrees", 1.4: "disagrees"}
