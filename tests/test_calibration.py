"""The calibration study (studies/calibration.py): the interval methods' measured miss rates."""

import numpy as np
import pytest
import yaml
from conftest import ROOT

from hopperflow.studies import calibration


def test_a_rank_correlations_sign_with_no_trend_by_the_permutation_null_and_the_ledgers_bootstrap_rule():
    spec = {"points": [7], "seeds": [8], "levels": [0.99], "ensembles": 300, "replicates": 4000}
    rows = {r.method: r for r in calibration.rank_rows(spec, np.random.default_rng(1))}
    assert rows["percentile bootstrap"].nominal == pytest.approx(0.005) and rows["permutation"].sided
    assert rows["permutation"].delivers
    # with too few replicates the ledger's Monte Carlo p-value, 2 (k + 1) / (R + 1), never reaches 0.998
    few = {r.method: r for r in calibration.rank_rows(dict(spec, levels=[0.998], replicates=300),
                                                     np.random.default_rng(1))}
    assert few["percentile bootstrap"].misses == 0


def test_the_exact_null_of_spearman_over_k_points():
    from hopperflow.analysis import rank_trend

    null = rank_trend.null_rhos(np.arange(4), np.arange(4))
    assert null.size == 24 and null.max() == pytest.approx(1.0) and null.min() == pytest.approx(-1.0)
    assert np.mean(null) == pytest.approx(0.0, abs=1e-12)
    # rho of rows against their index
    assert calibration._spearman_rows(np.array([[1.0, 2.0, 3.0], [3.0, 2.0, 1.0]])).tolist() == [1.0, -1.0]


def test_the_surrogate_ledger_erred_far_beyond_five_percent_with_its_bootstrap_and_delivers_as_it_is():
    """The small calibration CI runs: the ledger as it was (19 claims by the percentile bootstrap over 8 runs)
    fails its 95% family-wise; as it is (Student t, and permutation tests for its trends) it delivers."""
    spec = {"claims": 50, "bootstrap": 19, "trends": [9, 9, 6, 6, 6, 6, 7, 7, 6, 8, 7, 7], "seeds": 8,
            "level": 0.95, "ensembles": 300, "replicates": 4000}
    rows = {r.method: r for r in calibration.ledger_rows(spec, np.random.default_rng(3))}
    assert rows["as the ledger was"].nominal == pytest.approx(0.05)
    assert rows["as the ledger was"].exact_interval()[0] > 0.2  # measured 0.43 over 1000 surrogate ledgers
    assert rows["as the ledger is, skewness 0"].delivers and rows["Student t for every claim"].delivers
    assert "12 trends by permutation" in rows["as the ledger is, skewness 0"].shape


def test_alpha_rows_refit_every_resample_and_know_their_truth():
    spec = {"seeds": [4], "level": 0.9, "ensembles": 2, "replicates": 20,
            "shapes": [{"alpha": 2.0, "size": 200, "body": 0.5}]}
    rows = calibration.alpha_rows(spec, np.random.default_rng(0))
    assert [r.method for r in rows] == list(calibration.ALPHA_METHODS)
    assert all(r.ensembles == 2 and 0 <= r.misses <= 2 for r in rows)
    x = calibration._run_sample(np.random.default_rng(0), 2.0, 1000, 0.5)
    assert x.size == 1000 and (x < 1.0).sum() == 500 and x.min() > 0


def test_the_cli_writes_the_table_from_a_configs_section(tmp_path):
    from hopperflow import cli

    cfg = {"calibration": {"seed": 2,
                           "mean": {"seeds": [8], "skewness": [0.0], "levels": [0.95],
                                    "methods": ["Student t", "percentile bootstrap"], "ensembles": 200,
                                    "replicates": 100},
                           "rank": {"points": [4], "seeds": [3], "levels": [0.9], "ensembles": 50,
                                    "replicates": 20}}}
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(cfg))
    out, md = tmp_path / "cal.csv", tmp_path / "cal.md"
    assert cli.main(["study", "calibration", "--config", str(tmp_path / "c.yaml"), "-o", str(out),
                     "--markdown", str(md)]) == 0
    assert out.read_text().count("\n") == 1 + 2 + 2 and "| mean |" in md.read_text()
    first = out.read_text()
    assert cli.main(["study", "calibration", "--config", str(tmp_path / "c.yaml"), "-o", str(out)]) == 0
    assert out.read_text() == first  # one seed: the same table
    (tmp_path / "none.yaml").write_text("engine: {}\n")
    assert cli.main(["study", "calibration", "--config", str(tmp_path / "none.yaml"), "-o", str(out)]) == 2


def test_the_shipped_calibration_sections_pass_the_schema():
    from hopperflow.analysis.ensemble import RUN_REPLICATES
    from hopperflow.workflow_config import schema_errors

    for name in ("config/paper.yaml", "config/config.yaml"):
        cfg = yaml.safe_load((ROOT / name).read_text())
        assert cfg["calibration"]["ledger"]["replicates"] == RUN_REPLICATES  # the ledger's bootstrap size
        assert schema_errors(cfg, ROOT / "workflow/schemas/config.schema.yaml") == []
    bad = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    bad["calibration"]["mean"]["methods"] = ["a guess"]
    assert schema_errors(bad, ROOT / "workflow/schemas/config.schema.yaml")


def test_a_ratio_of_means_by_student_t_on_its_log_delivers_for_mildly_skewed_runs():
    spec = {"seeds": [8], "sigmas": [0.1], "levels": [0.95], "ensembles": 2000}
    (row,) = calibration.ratio_rows(spec, np.random.default_rng(1))
    assert row.method == "Student t on the log" and "skewness 0.30" in row.shape
    assert row.delivers and abs(row.rate - 0.05) < 0.02


def test_a_standard_deviations_chi_square_interval_delivers_for_normal_runs_and_claim_1b_uses_it():
    import xarray as xr

    from hopperflow.analysis import claims

    spec = {"seeds": [8], "skewness": [0.0], "levels": [0.95], "ensembles": 3000}
    (row,) = calibration.sd_rows(spec, np.random.default_rng(2))
    assert row.method == "chi-square" and row.delivers and abs(row.rate - 0.05) < 0.015
    ds = xr.Dataset({"exit_ratio_per_seed": (("run",), [1.0, 0.9, 1.1, 0.95, 1.05, 1.0, 0.92, 1.08])})
    m = claims.spread_of(ds, "exit_ratio")
    assert m.method == "chi-square" and m.value == pytest.approx(np.std(ds.exit_ratio_per_seed.values, ddof=1))
    lo, hi = m.interval(0.95)
    assert lo < m.value < hi


def test_the_surrogate_ledger_at_the_observed_skewness_reads_each_claims_runs_from_the_real_ledger(tmp_path):
    """Each claim's run_skewness comes from the ledger's CSV (tested claims, trends apart); the row draws each
    claim at its own skewness; symmetric runs deliver the family's 95%, and a study asking for it without the
    CSV is refused before any work."""
    from hopperflow import cli
    from hopperflow.analysis import claim_rules

    text = ("claim_id,ci_level,ci_method,run_skewness\n1a,0.999,Student t,0.4\n2a,0.99,Student t on the log,-0.2\n"
            "4a,0.99,permutation test,0.9\n5,nan,Student t,0.8\n6,0.99,Student t,nan\n")
    assert calibration.claims_skewness(text) == pytest.approx([0.4, -0.2, np.nan], nan_ok=True)
    with pytest.raises(ValueError, match="run_skewness"):
        calibration.claims_skewness("claim_id,ci_level,ci_method\n1a,0.99,Student t\n")
    spec = {"claims": 2, "trends": [7, 6], "seeds": 8, "level": 0.95, "ensembles": 400}
    row = calibration.observed_ledger_row(spec, [0.0] * 38)
    assert row.delivers and row.nominal == pytest.approx(0.05) and "40 claims" in row.shape
    assert row == calibration.observed_ledger_row(spec, [0.0] * 38)  # its own stream: the same row
    skewed = calibration.observed_ledger_row(spec, [0.9] * 38)
    assert "median 0.90" in skewed.shape and skewed.misses != row.misses
    # the bias-corrected sample skewness the ledger records, as scipy's
    from scipy import stats

    x = np.random.default_rng(0).gamma(2.0, size=8)
    assert claim_rules.run_skewness(x) == pytest.approx(stats.skew(x, bias=False))
    assert np.isnan(claim_rules.run_skewness([1.0, 1.0, 1.0])) and np.isnan(claim_rules.run_skewness([1.0, 2.0]))
    assert claim_rules.most_skewed([0.2, np.nan, -0.5]) == -0.5
    cfg = {"calibration": {"mean": {"seeds": [8], "skewness": [0.0], "levels": [0.95], "methods": ["Student t"],
                                    "ensembles": 20, "replicates": 20},
                           "rank": {"points": [4], "seeds": [3], "levels": [0.9], "ensembles": 20, "replicates": 20},
                           "ledger": dict(spec, observed=True, ensembles=20)}}
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(cfg))
    out = tmp_path / "cal.csv"
    assert cli.main(["study", "calibration", "--config", str(tmp_path / "c.yaml"), "-o", str(out)]) == 2
    assert not out.exists()
    (tmp_path / "claims.csv").write_text(text)
    assert cli.main(["study", "calibration", "--config", str(tmp_path / "c.yaml"), "-o", str(out),
                     "--claims", str(tmp_path / "claims.csv")]) == 0
    assert "skewness as observed" in out.read_text().splitlines()[-1]


def test_the_permutation_test_with_points_of_unequal_spread_fails_and_the_ledgers_gated_rule_delivers():
    """No trend in the means, the runs' spread rising across the points: the ranks are no longer exchangeable.
    At 100-fold over 9 points the test alone decides "rho < 0" about twice as often as 0.95 allows (0.054
    against 0.025 in 10,000 ensembles); the ledger's rule, deciding only where the observed standard errors
    differ at most 5-fold, delivers there and at 3-fold."""
    spec = {"seed": 3, "points": [9], "seeds": [8], "levels": [0.95], "ensembles": 6000, "spread": [3, 100]}
    rows = calibration.rank_spread_rows(spec)
    assert [r.method for r in rows] == ["permutation", "permutation, decided within 5-fold"] * 2
    assert all(r.nominal == pytest.approx(0.025) for r in rows)
    even_gated, wide, wide_gated = rows[1], rows[2], rows[3]
    assert "100-fold" in wide.shape and not wide.delivers and wide.rate > 1.5 * wide.nominal
    assert even_gated.delivers and wide_gated.delivers and wide_gated.misses < wide.misses
    assert calibration.rank_spread_rows(spec) == rows  # its own stream


def test_the_pooled_rate_test_delivers_for_poisson_clogs_and_not_for_clogs_in_bursts():
    """Claim 15's test at its band's edge (0.01 clogs per droplet, 8 runs of 300): for Poisson counts the
    exact test with the runs' t misses below nominal (it is conservative); with counts over-dispersed 4-fold
    it decides far too often (about 0.047 at 0.99 in 10,000 ensembles)."""
    spec = {"seed": 2, "seeds": 8, "trials": 300, "rate": 0.01, "levels": [0.99], "ensembles": 3000,
            "dispersion": [1, 4]}
    poisson, bursts = calibration.poisson_rows(spec)
    assert "Poisson counts" in poisson.shape and poisson.delivers
    assert "4-fold" in bursts.shape and not bursts.delivers and bursts.rate > 2 * bursts.nominal


def test_the_paper_configs_pooled_rate_rows_are_shaped_as_claim_15_reads_its_runs():
    """The rows measure claim 15 as the paper config has it: its band's edge, the fastest rate's runs (seeds,
    steady exits each)."""
    from hopperflow.analysis import claims

    cfg = yaml.safe_load((ROOT / "config" / "paper.yaml").read_text())
    spec = cfg["calibration"]["poisson"]
    assert spec["rate"] == claims.NEVER_CLOGS
    assert spec["seeds"] == len(cfg["seeds"]) and spec["trials"] == cfg["compliance"]["exits"]
    assert 1 in spec["dispersion"] and 1 in cfg["calibration"]["rank"]["spread"]
