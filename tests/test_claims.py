"""The claims ledger: verdicts on synthetic summaries (a true trend agrees, a reversed one disagrees, noise is
unresolved), tolerance bands, one seed, Holm's order; the `hopperflow claims` command and `snakemake claims`."""

import csv
import io
import itertools
import math
from dataclasses import replace

import numpy as np
import pytest
import xarray as xr
from conftest import snakemake
from scipy import stats

from hopperflow import cli
from hopperflow.analysis import claim_rules, claims, ensemble, rank_trend
from hopperflow.analysis import ledger as ledger_file
from hopperflow.analysis.claims import AGREES, DISAGREES, UNRESOLVED, Band, Claim, Measured

RATES = np.array([1e-4, 3e-4, 1e-3, 3e-3, 1e-2])
STIFFNESSES = np.array([3e-5, 1e-4, 3e-4, 1e-3, 2e-3])


def _ensemble_of(rng, mean, noise, n_runs):
    """Per-seed values around ``mean`` and their bootstrap replicates over runs, as a summary stores them."""
    per = rng.normal(mean, noise, n_runs)
    return per, ensemble.mean_over_runs(per, rng=rng)


def _alpha_summary(rate_means, noise=0.05, n_runs=8, seed=0, rate_noise=None, fit_err=None) -> xr.Dataset:
    """A synthetic alpha summary (one exit width): alpha against r as given (spread over seeds ``rate_noise``
    per rate, else ``noise``), against s rising to 4; one-run fit errors against r as given (else 0.1)."""
    rng = np.random.default_rng(seed)
    data = {}
    for name, axis, means, noises in (("alpha_vs_rate", "rate", rate_means, rate_noise),
                                      ("alpha_vs_stiffness", "stiffness", [1.7, 2.0, 2.2, 4.0, 4.5], None),
                                      ("exit_ratio_alpha_vs_rate", "rate", [1.0] * RATES.size, None),
                                      ("alpha_vs_rate_fit_err", "rate",
                                       [0.1] * RATES.size if fit_err is None else fit_err, None)):
        per, est, reps, n = [], [], [], []
        for m, sd in zip(means, [noise] * len(means) if noises is None else noises, strict=True):
            p, e = _ensemble_of(rng, m, sd, n_runs)
            per.append(p)
            est.append(e.estimate)
            reps.append(e.replicates)
            n.append(e.n)
        dims = ("exit_width", axis)
        data[name] = (dims, [est])
        data[f"{name}_per_seed"] = (dims + ("run",), [per])
        data[f"{name}_replicates"] = (dims + ("replicate",), [reps])
        data[f"{name}_n_runs"] = (dims, [n])
    return xr.Dataset(data, coords={"exit_width": [1.4], "rate": RATES, "stiffness": STIFFNESSES},
                      attrs={"fixed_stiffness": 1e-4, "fixed_rate": 1e-3})


def _verdict(ds, claim_id):
    """The verdict of one claim of the alpha ledger, judged alone."""
    c = next(c for c in claims.alpha_claims({"alpha": ds}) if c.claim_id == claim_id)
    return claims.holm([c])[0]


def test_a_true_trend_agrees():
    c = _verdict(_alpha_summary(np.linspace(1.5, 3.5, RATES.size)), "7a-w1.4")
    assert c.verdict == AGREES and c.measured.value == 1.0 and c.measured.n == 8
    # the exact permutation test over 5 points: the observed ordering is 1 of 120
    assert c.measured.method == "permutation test" and c.p_values() == pytest.approx((2 / 120, 1.0))
    assert math.isnan(c.ci_low)  # a permutation test has no interval for rho


def test_a_reversed_trend_disagrees():
    c = _verdict(_alpha_summary(np.linspace(3.5, 1.5, RATES.size)), "7a-w1.4")
    assert c.verdict == DISAGREES and c.measured.value == -1.0


def test_pure_noise_is_unresolved():
    c = _verdict(_alpha_summary(np.full(RATES.size, 2.0), noise=0.5), "7a-w1.4")
    assert c.verdict == UNRESOLVED and min(c.p_values()) > 0.05


def test_a_trend_whose_points_errors_differ_beyond_the_calibrated_spread_is_not_decided():
    """The permutation test is exact for exchangeable points only; the ledger decides a trend where its points'
    standard errors differ at most TREND_SPREAD_LIMIT-fold (5), the rule the calibration study measured
    delivering; beyond, rho is shown and the claim is undecided."""
    def part(value, se):
        return Measured(value, np.full(R, np.nan), 8, ensemble.StudentT(value, se, 7.0))

    x = np.arange(6.0)
    even = [part(v, 0.1) for v in np.linspace(1.0, 2.0, 6)]
    assert claim_rules.point_spread(even) == pytest.approx(1.0)
    proportional = [part(v, 0.05 * v) for v in (1.0, 3.0, 10.0, 30.0, 100.0, 300.0)]  # even on the log scale
    assert claim_rules.point_spread(proportional, log=True) == pytest.approx(1.0)
    assert claim_rules.point_spread(proportional) == pytest.approx(300.0)  # the scale is the claim's, not the data's
    assert math.isnan(claim_rules.point_spread([part(-1.0, 0.1), part(1.0, 0.1), part(2.0, 0.1)], log=True))
    # an unknown error (a pooled fit over too few runs: no replicates) leaves the trend undecided
    unknown = [part(1.0, 0.1), part(2.0, 0.1), Measured(3.0, np.full(R, np.nan), 3)]
    assert math.isnan(claim_rules.point_spread(unknown)) and claims.spearman(x[:3], unknown).dist is None
    loose = [part(v, se) for v, se in zip(np.linspace(-1.0, 1.0, 6), (0.1, 0.2, 0.3, 0.5, 0.8, 1.0), strict=True)]
    assert claim_rules.point_spread(loose) == pytest.approx(10.0)
    # a point with no spread (P_clog 0 with no clog) ties with its like and sets no ratio
    assert claim_rules.point_spread([part(0.0, 0.0), part(1.0, 0.1), part(2.0, 0.2)], log=True) == pytest.approx(1.0)
    decided, undecided = claims.spearman(x, even), claims.spearman(x, loose)
    assert decided.dist is not None and decided.point_spread == pytest.approx(1.0)
    assert undecided.value == 1.0 and undecided.dist is None and undecided.method == "permutation test"
    c = Claim("t", "", "", "", "", "", "", claims.POSITIVE, undecided)
    assert claims.holm([c])[0].verdict == UNRESOLVED
    assert claims.holm([replace(c, measured=decided)])[0].verdict == AGREES
    assert c.row()["point_spread"] == pytest.approx(10.0)


def test_a_trend_over_four_points_can_never_be_decided():
    """2/4! = 0.083 > 0.05: the smallest two-sided p-value of a permutation test over 4 points."""
    trend = rank_trend.rank_trend([1, 2, 3, 4], [1.0, 2.0, 3.0, 4.0])
    assert trend.p_values(0.0, math.inf) == pytest.approx((2 / 24, 1.0))
    c = Claim("t", "", "", "", "", "", "", claims.POSITIVE, Measured(1.0, np.full(R, np.nan), 8, trend))
    assert claims.holm([c])[0].verdict == UNRESOLVED


def test_ties_are_kept_in_the_permutation_null():
    """P_clog = 0 at the three largest g: the null is of the observed values' own ranks."""
    trend = rank_trend.rank_trend([1, 2, 3, 4, 5, 6], [0.3, 0.2, 0.1, 0.0, 0.0, 0.0])
    brute = [rank_trend.spearman_rho([1, 2, 3, 4, 5, 6], np.array([0.3, 0.2, 0.1, 0.0, 0.0, 0.0])[list(p)])
             for p in itertools.permutations(range(6))]
    assert trend.tail("-") == pytest.approx(np.mean(np.array(brute) <= trend.rho + 1e-12))
    assert trend.tail("-") > 1 / 720  # the tied orderings count: not the untied 1/720


def test_no_trend_claim_only_disagrees():
    """9c's band, no trend: a detected trend disagrees; no permutation test can show that there is none."""
    trend = rank_trend.rank_trend(np.arange(7), np.arange(7.0))
    c = Claim("n", "", "", "", "", "", "", claims.NO_TREND, Measured(1.0, np.full(R, np.nan), 8, trend))
    assert c.p_values() == pytest.approx((1.0, 2 / 5040))
    assert claims.holm([c])[0].verdict == DISAGREES
    flat = rank_trend.rank_trend(np.arange(7), np.array([3.0, 1.0, 4.0, 1.5, 5.0, 9.0, 2.0]))
    assert claims.holm([replace(c, measured=Measured(flat.rho, np.full(R, np.nan), 8, flat))])[0].verdict == UNRESOLVED


def test_alpha_rising_with_stiffness_to_exponential_agrees():
    ds = _alpha_summary(np.linspace(1.5, 3.5, RATES.size))
    assert _verdict(ds, "8a-w1.4").verdict == AGREES
    assert _verdict(ds, "8b-w1.4").verdict == AGREES  # alpha = 4 > 3 at s = 1e-3
    rise = _verdict(ds, "8c-w1.4")  # alpha at the largest s minus at the smallest, Welch t
    assert rise.verdict == AGREES and rise.measured.value == pytest.approx(4.5 - 1.7, abs=0.1)


def test_the_rise_end_to_end_is_judged_by_its_size_not_by_the_order_of_the_points():
    """7c: alpha at the largest r minus at the smallest, Welch t; it agrees for a sweep that rises overall
    even with a fall inside (which 7a's rank correlation weighs instead), and not for one that ends where it
    starts."""
    ds = _alpha_summary(np.array([2.0, 1.6, 2.4, 2.8, 3.5]))
    assert _verdict(ds, "7c-w1.4").verdict == AGREES and _verdict(ds, "7c-w1.4").measured.method == "Student t"
    flat = _alpha_summary(np.array([2.0, 1.6, 2.4, 2.8, 2.0]))
    assert _verdict(flat, "7c-w1.4").verdict == UNRESOLVED


def _quantity(centre, se, n=8):
    """A mean over n runs at ``centre`` with standard error ``se`` (Student t at n - 1)."""
    return Measured(centre, np.full(R, np.nan), n, ensemble.StudentT(centre, se, n - 1.0), "Student t")


ALPHA_17 = Band(1.4, 2.0)
R = ensemble.RUN_REPLICATES


@pytest.mark.parametrize("centre, spread, verdict", [(1.7, 0.05, AGREES),      # inside |alpha - 1.7| <= 0.3
                                                     (2.6, 0.05, DISAGREES),   # wholly outside
                                                     (2.0, 0.2, UNRESOLVED),   # straddling the band's edge
                                                     (1.7, 1.0, UNRESOLVED)])  # wider than the band
def test_a_quantitative_claim_against_its_tolerance(centre, spread, verdict):
    c = Claim("q", "simpic", "", "alpha", "1.7", "|alpha - 1.7| <= 0.3", "", ALPHA_17, _quantity(centre, spread))
    got = claims.holm([c])[0]
    assert got.verdict == verdict
    assert got.ci_level == pytest.approx(0.95)
    if verdict == AGREES:
        assert 1.4 <= got.ci_low and got.ci_high <= 2.0
    if verdict == DISAGREES:
        assert got.ci_low > 2.0


def test_one_seed_is_always_unresolved():
    got = claims.holm([Claim("q", "simpic", "", "alpha", "1.7", "", "", ALPHA_17, _quantity(1.7, 0.001, n=1))])[0]
    assert got.verdict == UNRESOLVED


def test_nothing_agrees_by_default():
    c = Claim("q", "simpic", "", "alpha", "1.7", "", "", ALPHA_17)
    assert c.verdict == UNRESOLVED and math.isnan(c.p_values()[0])
    assert claims.holm([c])[0].verdict == UNRESOLVED
    assert _verdict(_alpha_summary(np.linspace(1.5, 3.5, RATES.size), n_runs=1), "7a-w1.4").verdict == UNRESOLVED


def test_a_claim_without_a_calibrated_method_is_never_tested():
    """Bootstrap replicates alone (no t, F or permutation distribution) decide nothing: the calibration study
    measured the percentile bootstrap over 8 runs missing several times its level."""
    c = Claim("b", "", "", "", "", "", "", Band(0.0, 1.0), Measured(0.5, np.full(R, 0.5), 8))
    assert math.isnan(c.p_values()[0]) and claims.holm([c])[0].verdict == UNRESOLVED
    assert c.measured.method == "none"


def _with_p(claim_id, p, n=8):
    """A mean inside [0, 1] whose p for agreement, 2 max(F(0), 1 - F(1)), is ``p``."""
    scale = 0.5 / stats.t.isf(p / 2, n - 1)
    return Claim(claim_id, "", "", "", "", "", "", Band(0.0, 1.0),
                 Measured(0.5, np.full(R, np.nan), n, ensemble.StudentT(0.5, scale, n - 1.0), "Student t"))


def test_holm_decides_in_order_of_p_and_stops_at_the_first_failure():
    # p = 0.01, 0.03, 0.034 against 0.05/3, 0.05/2, 0.05: the second fails, so the third (p < 0.05) is not decided
    got = claims.holm([_with_p("c", 0.034), _with_p("a", 0.01), _with_p("b", 0.03)])
    assert [c.claim_id for c in got] == ["c", "a", "b"]  # the ledger keeps its order
    assert {c.claim_id: c.verdict for c in got} == {"a": AGREES, "b": UNRESOLVED, "c": UNRESOLVED}
    levels = {c.claim_id: c.ci_level for c in got}
    assert levels["a"] == pytest.approx(1 - 0.05 / 3) and levels["b"] == levels["c"] == pytest.approx(1 - 0.05 / 2)
    assert claims.holm([_with_p("c", 0.034)])[0].verdict == AGREES  # alone it would pass
    assert [c.verdict for c in claims.holm([_with_p("a", 0.01), _with_p("b", 0.022)])] == [AGREES, AGREES]


def test_the_table_has_the_ledgers_columns_and_every_verdict():
    ledger = claims.holm([Claim("q", "simpic", "w/d = 1.4", "alpha", "1.7", "|alpha - 1.7| <= 0.3", "per run",
                                ALPHA_17, _quantity(1.7, 0.05)), _with_p("u", 0.8)])
    rows = list(csv.DictReader(io.StringIO(ledger_file.to_csv(ledger))))
    assert tuple(rows[0]) == claims.COLUMNS
    assert [r["verdict"] for r in rows] == [AGREES, UNRESOLVED] and rows[0]["n_seeds"] == "8"
    page = ledger_file.markdown(ledger, "snakemake claims --configfile c.yaml", ["s.nc"], "claims.png")
    assert "`snakemake claims --configfile c.yaml`" in page and "![the claims](claims.png)" in page
    assert "| q | simpic | w/d = 1.4 | alpha |" in page and "**agrees**" in page


def test_a_t_claim_has_no_bootstrap_floor():
    """Four runs far inside the band agree at any Holm step (a bootstrap over 4 runs could not)."""
    means = [_with_p(f"m{i}", 1e-6, n=4) for i in range(3)]
    assert {c.verdict for c in claims.holm(means)} == {AGREES} and means[0].measured.method == "Student t"


def test_means_in_the_ledger_get_t_intervals():
    ds = xr.Dataset({"x_per_seed": (("rate", "run"), [[1.0, 2.0, 3.0, 4.0], [2.0, 2.2, 2.4, 2.6]])},
                    coords={"rate": [1e-3, 1e-2]})
    m = claims.mean_of(ds, "x", rate=1e-3)
    assert m.method == "Student t" and m.interval(0.95) == pytest.approx(
        ensemble.mean_over_runs([1.0, 2.0, 3.0, 4.0]).interval(0.95))
    ratio = claims.ratio(m, claims.mean_of(ds, "x", rate=1e-2))
    assert ratio.method == "Student t on the log" and ratio.value == pytest.approx(2.5 / 2.3)
    lo, hi = ratio.interval(0.95)
    assert 0 < lo < ratio.value < hi and lo * hi == pytest.approx(ratio.value**2)  # symmetric in the factor


def _spread_claim(ds):
    return next(c for c in claims.alpha_claims({"alpha": ds}) if c.claim_id == "7b-w1.4")


def test_the_uncertainty_near_1e_2_is_the_fits_error_bar():
    """7b: a one-run fit's error bar near r = 1e-2 (the last rate here) over the lowest rate's, Student t on
    the log: four times larger agrees; the same does not; one run decides nothing."""
    larger = [0.1, 0.1, 0.1, 0.1, 0.4]
    c = claims.holm([_spread_claim(_alpha_summary(np.full(RATES.size, 2.0), fit_err=larger))])[0]
    assert c.measured.method == "Student t on the log" and c.verdict == AGREES
    assert 1.0 < c.ci_low < c.measured.value < c.ci_high and c.measured.value == pytest.approx(4.0, rel=0.25)
    same = claims.holm([_spread_claim(_alpha_summary(np.full(RATES.size, 2.0), n_runs=4, noise=0.05))])[0]
    assert same.verdict == UNRESOLVED and same.ci_low < 1 < same.ci_high
    one = claims.holm([_spread_claim(_alpha_summary(np.full(RATES.size, 2.0), n_runs=1, fit_err=larger))])[0]
    assert one.verdict == UNRESOLVED and one.measured.n == 1


def test_the_fixed_g_curve_is_interpolated_and_extended_below_its_lowest_flux_only():
    gs = np.array([0.001, 0.002, 0.005, 0.01])

    def flux(g):  # a power law: the log-log line is exact everywhere
        return 0.4 * g**1.5

    fluxes = [Measured(flux(g), np.full(50, flux(g)), n=8) for g in gs]
    for g in (0.0003, 0.0015, 0.007):  # below the lowest flux (extended), between measured points
        m = claims._fixed_g_at(flux(g), gs, fluxes)
        assert m.value == pytest.approx(g, rel=1e-12) and np.allclose(m.replicates, g, rtol=1e-12)
    assert math.isnan(claims._fixed_g_at(flux(0.02), gs, fluxes).value)  # no extrapolation above
    # replicate by replicate: a replicate whose two lowest fluxes are reversed or tied has no line to extend
    reps = np.array([flux(0.001), flux(0.002), flux(0.002)])
    low = [Measured(flux(g), r, n=8) for g, r in zip(gs, [reps] + [np.full(3, flux(g)) for g in gs[1:]], strict=True)]
    m = claims._fixed_g_at(flux(0.0003), gs, low)
    assert m.value == pytest.approx(0.0003, rel=1e-12) and m.replicates[0] == pytest.approx(0.0003, rel=1e-12)
    assert np.isnan(m.replicates[1:]).all()


# ---- the command and the workflow -----------------------------------------------------------
def test_snakemake_claims_on_the_smoke_run_leaves_every_claim_unresolved(smoke_dir):
    snakemake(smoke_dir, "claims", "--cores", "2", "--configfile", "config/smoke.yaml")
    rows = list(csv.DictReader(open(smoke_dir / "results/smoke/claims.csv")))
    ids = {r["claim_id"].split("-")[0] for r in rows}
    assert {"1a", "1b", "2a", "3a", "4a", "5", "6a", "6b", "7a", "8a", "9a", "9b", "10"} <= ids
    assert {r["verdict"] for r in rows} == {UNRESOLVED} and {r["n_seeds"] for r in rows} <= {"0", "1"}
    page = (smoke_dir / "figures/smoke/claims.md").read_text()
    assert "`snakemake claims --cores 2 --configfile config/smoke.yaml`" in page  # the command as typed
    assert (smoke_dir / "figures/smoke/claims.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    for name in ("gravtime", "simpdf", "gravity", "alpha"):  # the sweeps' summaries store each point's runs
        s = xr.load_dataset(smoke_dir / f"results/smoke/summaries/{name}.nc")
        assert any(v.endswith("_per_seed") for v in s.data_vars) and any(v.endswith("_ci_low") for v in s.data_vars)
        for v in s.data_vars:
            assert "units" in s[v].attrs and "long_name" in s[v].attrs, (name, v)
    out = snakemake(smoke_dir, "docs", "-n", "--configfile", "config/smoke.yaml", "--quiet", "rules")
    assert "docs_claims" in out.stdout


def _main(argv, capsys):
    code = cli.main(argv)
    return code, [ln for ln in capsys.readouterr().err.splitlines() if ln.strip()]


def test_claims_refuses_bad_inputs_in_one_line(smoke_dir, tmp_path, capsys):
    sums = [str(smoke_dir / f"results/smoke/summaries/{n}.nc") for n in claims.SUMMARIES]
    run = str(next((smoke_dir / "results/smoke/runs/compliance").glob("w*.nc")))
    out = str(tmp_path / "c.csv")
    for argv, message in (
        (["claims", *sums[:-1], "-o", out], "claims needs the alpha (results/<config>/summaries/alpha.nc) summary too"),
        (["claims", *sums, run, "-o", out], "is a run file, not a summary file"),
        (["claims", *sums, sums[0], "-o", out], "two simpic summaries"),
        (["claims", *sums, str(tmp_path / "none.nc"), "-o", out], "does not exist"),
        (["claims", *sums], "writes nothing without -o"),
        (["claims", *sums, "-o", str(tmp_path)], "is a directory"),
    ):
        code, err = _main(argv, capsys)
        assert code == 2 and len(err) == 1 and message in err[0], (argv, err)
    old = tmp_path / "alpha.nc"  # a summary written before the ensembles were stored
    ds = xr.load_dataset(sums[-1])
    ds.drop_vars([v for v in ds.data_vars if v.endswith(("_replicates", "_per_seed", "_n_runs"))]).to_netcdf(old)
    code, err = _main(["claims", *sums[:-1], str(old), "-o", out], capsys)
    assert code == 2 and len(err) == 1 and "predate the ensembles" in err[0], err
    assert not (tmp_path / "c.csv").exists()


def _gravity_summary(fixed_fluxes, lr_compliance=0.3, lr_fixed=-0.3, n_runs=8, seed=0) -> xr.Dataset:
    """A synthetic gravity summary (one exit width): compliance runs at RATES with <g> = 10 r, fixed-g runs
    at g = 10 f for each of ``fixed_fluxes`` f, and broad likelihood ratios per interval of each kind."""
    rng = np.random.default_rng(seed)
    gs = 10 * np.asarray(fixed_fluxes)
    data = {}

    def put(name, dim, means, noise, replicates=False):
        per, est, reps, n = [], [], [], []
        for m in means:
            p, e = _ensemble_of(rng, m, noise, n_runs)
            per.append(p), est.append(e.estimate), reps.append(e.replicates), n.append(e.n)
        dims = ("exit_width", dim)
        data[name], data[f"{name}_per_seed"], data[f"{name}_n_runs"] = (dims, [est]), (dims + ("run",), [per]), \
            (dims, [n])
        if replicates:
            data[f"{name}_replicates"] = (dims + ("replicate",), [reps])

    put("mean_g", "rate", 10 * RATES, 1e-6)
    for name in ("g_spread", "g_log_spread", "count_skewness"):
        put(name, "rate", np.full(RATES.size, 0.5), 0.01)
    put("lr_broad_compliance", "rate", np.full(RATES.size, lr_compliance), 0.01, replicates=True)
    put("fixed_flux", "g", fixed_fluxes, 1e-7)
    droplets = np.full((1, gs.size, n_runs), 1000.0)  # P_clog from 0.2 down to 0.01, per run
    data["n_droplets_per_seed"] = (("exit_width", "g", "run"), droplets)
    data["n_clogs_per_seed"] = (("exit_width", "g", "run"),
                                np.round(droplets * np.linspace(0.2, 0.01, gs.size)[None, :, None]
                                         + rng.integers(-3, 4, droplets.shape)))
    put("lr_broad_fixed", "g", np.full(gs.size, lr_fixed), 0.01, replicates=True)
    return xr.Dataset(data, coords={"exit_width": [1.4], "rate": RATES, "g": gs}, attrs={"stiffness": 1e-4})


def _claim(ds, claim_id):
    c = next(c for c in claims.gravity_claims({"gravity": ds}) if c.claim_id == claim_id)
    return claims.holm([c])[0]


def test_the_matched_flux_comparison_takes_the_nearest_fixed_g_within_a_factor_2():
    matched = _claim(_gravity_summary([1.5e-4, 1e-3, 1e-2]), "9a-w1.4")  # flux 1.5e-4 against r = 1e-4
    assert "g = 0.0015 (flux 0.00015)" in matched.scene and matched.verdict == AGREES
    assert matched.measured.value == pytest.approx(0.6, abs=0.02)  # compliance minus fixed g
    assert _claim(_gravity_summary([1.5e-4, 1e-3, 1e-2], lr_fixed=0.9), "9a-w1.4").verdict == DISAGREES
    far = _claim(_gravity_summary([3e-4, 1e-3, 1e-2]), "9a-w1.4")  # the nearest fixed-g flux 3x the rate
    assert "not within a factor 2" in far.scene and far.verdict == UNRESOLVED and math.isnan(far.measured.value)


def test_compliance_above_the_fixed_g_curve_at_low_rates_and_on_it_at_high_rates():
    # <g> = 10 r under compliance and g = 10 flux at fixed g: on the curve everywhere, so 4a (> 1.2) disagrees
    ds = _gravity_summary([5e-5, 1e-3, 1e-1])
    assert _claim(ds, "4a-w1.4").measured.value == pytest.approx(1.0, rel=1e-3)
    assert _claim(ds, "4a-w1.4").verdict == DISAGREES
    ds["mean_g_per_seed"][0, 0] *= 2  # compliance needs twice the g at the lowest rate
    assert _claim(ds, "4a-w1.4").verdict == AGREES


def test_the_matched_flux_skips_fixed_g_runs_too_short_for_a_likelihood_ratio():
    ds = _gravity_summary([1e-4, 1.5e-4, 1e-2])
    ds["lr_broad_fixed"][0, 0] = np.nan  # g = 0.001 (flux 1e-4): too few steady intervals
    assert "g = 0.0015 (flux 0.00015)" in _claim(ds, "9a-w1.4").scene
    ds["lr_broad_fixed"][0, 1] = np.nan
    assert "not within a factor 2" in _claim(ds, "9a-w1.4").scene  # 1e-2: the nearest left


def test_fixed_g_runs_without_a_likelihood_ratio_leave_the_class_trend_to_the_others():
    ds = _gravity_summary([1e-4, 1e-3, 1e-2, 1e-1])
    ds["lr_broad_fixed_per_seed"][0, 0] = np.nan  # not read by 9c; the pooled estimate is
    ds["lr_broad_fixed"][0, 0] = np.nan  # g = 0.001: too few steady intervals
    ds["lr_broad_fixed_replicates"][0, 0] = np.nan
    c = _claim(ds, "9c-w1.4")
    assert "g = 0.01 to 1 (those with a ratio)" in c.scene and np.isfinite(c.measured.value)


def _with_clogs(ds, unclog_factor=3.0, cv=0.4, fast_clogs=0, n_runs=8):
    """The compliance runs' clogs added to a _gravity_summary: g at each break ``unclog_factor`` times the
    fixed-g need (10 r), its spread over a run's clogs ``cv``, and ``fast_clogs`` clogs in each fastest run's
    300 steady exits."""
    rng = np.random.default_rng(1)
    per = (("exit_width", "rate", "run"))
    ds["g_unclog_per_seed"] = per, (unclog_factor * 10 * RATES)[None, :, None] * rng.normal(1, 0.01, (1, RATES.size,
                                                                                                     n_runs))
    ds["g_unclog_cv_per_seed"] = per, cv * rng.normal(1, 0.05, (1, RATES.size, n_runs))
    clogs = np.zeros((1, RATES.size, n_runs))
    clogs[0, -1] = fast_clogs
    ds["compliance_clogs_per_seed"], ds["compliance_exits_per_seed"] = (per, clogs), (per, np.full_like(clogs, 300))
    return ds


def test_the_clogs_break_above_the_need_with_a_varying_yield_point_and_none_clog_at_the_fastest_rate():
    """Claims 14, 14b, 15: read from the compliance runs' clogs; 15 by the exact Poisson test, which decides
    with no clog seen (where a t interval over runs has no spread)."""
    base = [5e-5, 1e-3, 1e-1]
    ok = _gravity_summary(base)
    _with_clogs(ok)
    for cid in ("14-w1.4", "14b-w1.4", "15-w1.4"):
        assert _claim(ok, cid).verdict == AGREES, cid
    assert _claim(ok, "14-w1.4").measured.value == pytest.approx(3.0, rel=0.02)
    c = _claim(ok, "15-w1.4")
    assert c.measured.value == 0 and c.measured.method == "exact Poisson and t" and c.ci_low == 0
    assert c.p_values()[0] == pytest.approx(2 * math.exp(-0.01 * 2400))  # P(no clog | 24 expected), two-sided
    bad = _with_clogs(_gravity_summary(base), unclog_factor=1.0, cv=0.02, fast_clogs=30)
    for cid in ("14-w1.4", "14b-w1.4", "15-w1.4"):
        assert _claim(bad, cid).verdict == DISAGREES, cid
    older = _claim(_gravity_summary(base), "15-w1.4")  # a summary without the clogs: there, unresolved
    assert older.verdict == UNRESOLVED and older.measured.method == "exact Poisson and t"


def test_the_exact_poisson_rate_matches_the_garwood_interval():
    from hopperflow.analysis import observables

    for k, t in ((0, 2400), (3, 2400), (40, 1000)):
        d = ensemble.PoissonRate(k, t)
        assert ensemble.dist_interval(d, 0.99) == pytest.approx(observables.poisson_interval(k, t, 0.99)) \
            if k else d.ppf(0.005) == 0 and d.ppf(0.995) == pytest.approx(stats.chi2.ppf(0.995, 2) / (2 * t))
    p_agree, p_dis = ensemble.PoissonRate(40, 1000).p_values(0.0, 0.01)
    assert p_agree == 1.0 and p_dis == pytest.approx(2 * stats.poisson.sf(39, 10.0))
    # with the runs' t: both must decide; bursty runs (all 40 clogs in one) leave the t unconvinced
    even = observables.pooled_rate([(4, 125), (6, 125)] * 4)
    bursty = observables.pooled_rate([(40, 125)] + [(0, 125)] * 7)
    assert even.rate == bursty.rate == pytest.approx(0.04) and even.runs is not None
    assert even.p_values(0.0, 0.01)[1] < 1e-4 and bursty.p_values(0.0, 0.01)[1] > 0.05


def test_an_alpha_claims_band_is_the_fit_systematic_measured_over_the_cuts():
    """1a: the paper's 1.7 within sys, the largest move of the runs' mean alpha between KS and the fixed cuts;
    its definition (digest) names the rule, not the numbers, which the scene shows."""
    rng = np.random.default_rng(5)
    data = {"pooled_alpha_per_seed": (("run",), rng.normal(1.8, 0.02, 8))}
    jitter = rng.normal(0.0, 0.03, 8)
    jitter -= jitter.mean()  # each run's move at a cut varies; their mean is the shift
    for q, shift in zip((50, 70, 90), (0.1, -0.25, 0.05), strict=True):
        data[f"pooled_alpha_cut{q}_per_seed"] = (("run",), data["pooled_alpha_per_seed"][1] + shift + jitter)
    ds = xr.Dataset(data, attrs={"exit_width_d": 1.4, "rate": 1e-3, "stiffness": 3e-5})
    c = claims._alpha_claim("1a", "simpic", "w/d = 1.4", "alpha", 1.7, "1.7", "per run", ds, "pooled_alpha")
    assert c.band.low == pytest.approx(1.7 - 0.25) and c.band.high == pytest.approx(1.7 + 0.25)
    assert "sys = 0.25" in c.scene and c.band.text() == "[1.7 - sys, 1.7 + sys]"
    # its own noise beside it: the standard error of the runs' paired moves at the cut that sets it
    se = np.std(jitter, ddof=1) / math.sqrt(8)
    assert f"± {se:.1g} (its standard error over runs)" in c.scene
    assert claims.holm([c])[0].verdict == AGREES  # 1.8 +- 0.007 inside [1.45, 1.95]
    ds2 = ds.assign(**{f"pooled_alpha_cut{q}_per_seed": ds.pooled_alpha_per_seed + 0.05 for q in (50, 70, 90)})
    c2 = claims._alpha_claim("1a", "simpic", "w/d = 1.4", "alpha", 1.7, "1.7", "per run", ds2, "pooled_alpha")
    assert claims.holm([c2])[0].verdict == DISAGREES  # a systematic of 0.05: 1.8 is outside [1.65, 1.75]
    from hopperflow.analysis import claim_digests

    assert claim_digests.definition(c) == claim_digests.definition(c2)  # the numbers are not the definition
