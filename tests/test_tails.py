"""The x_min scan, the resampling and the fit report: exact against the original full scan, unfit data, schema."""

import io
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hopperflow.analysis import (
    SCHEMA_VERSION,
    bootstrap_alpha,
    classify,
    fit_intervals,
    fit_power_law,
    fit_report,
    fit_schema,
    gof_pvalue,
    power_law_sample,
    progress_bars,
)
from hopperflow.analysis.bench import same_result  # NaN equal to NaN, numbers exactly
from hopperflow.analysis.resampling import full_scan_bootstrap, full_scan_gof
from hopperflow.analysis.xmin import _candidates, _scan, distinct, exact_full_scan, pruned_scan, scan_weighted
from hopperflow.errors import ConfigError

ROOT = Path(__file__).resolve().parents[1]


def _data(seed: int) -> np.ndarray:
    """Varied samples: power laws with and without a body, exponentials, lognormals, heavily tied values."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(10, 600))
    kind = seed % 6
    if kind == 0:
        return power_law_sample(rng, rng.uniform(1.2, 5.0), 1.0, n)
    if kind == 1:
        return np.r_[power_law_sample(rng, 2.2, 1.0, n), rng.uniform(0.05, 1.0, n // 3)]
    if kind == 2:
        return rng.exponential(2.0, n)
    if kind == 3:
        return rng.lognormal(0.0, 1.5, n)
    if kind == 4:  # ties everywhere: few distinct values
        return rng.integers(1, int(rng.integers(2, 9)), n).astype(float)
    return np.round(power_law_sample(rng, 1.8, 1.0, n), 1)  # ties in the body, sparse far out


# ---- the pruned scan is the full scan ----------------------------------------------------------
@pytest.mark.parametrize("max_candidates", [2, 7, 50, 1000])
def test_pruned_scan_chooses_the_full_scans_x_min_and_alpha_on_many_data_sets(max_candidates):
    for seed in range(400):
        x = _data(seed)
        assert same_result(pruned_scan(x, max_candidates), exact_full_scan(x, max_candidates)), seed


def test_pruned_scan_keeps_the_first_candidate_when_several_have_the_smallest_distance():
    tied = 0
    for seed in range(3000):
        rng = np.random.default_rng(seed)
        x = rng.integers(1, int(rng.integers(2, 8)), int(rng.integers(10, 80))).astype(float)
        xs = np.sort(x)
        _, d = _scan(xs, np.log(xs), _candidates(xs, 1000))
        d = d[np.isfinite(d)]
        if d.size and (d == d.min()).sum() > 1:
            tied += 1
            assert same_result(pruned_scan(x), exact_full_scan(x)), seed
    assert tied >= 5  # the tie rule was exercised


@settings(max_examples=300, deadline=None)
@given(st.lists(st.one_of(st.sampled_from([0.5, 1.0, 1.5, 2.0, 3.0, 10.0]), st.floats(1e-3, 1e3)),
                min_size=0, max_size=80),
       st.integers(2, 40), st.floats(1e-3, 1e3))
def test_pruned_scan_matches_for_any_sample_and_any_starting_point(values, max_candidates, hint):
    x = np.array(values, float)
    ref = exact_full_scan(x, max_candidates)
    assert same_result(pruned_scan(x, max_candidates), ref)
    assert same_result(pruned_scan(x, max_candidates, hint=hint), ref)  # the start changes the speed only


def test_counts_over_distinct_values_give_the_scan_of_the_repeated_data():
    rng = np.random.default_rng(1)
    for _ in range(200):
        u = np.unique(power_law_sample(rng, 2.0, 1.0, int(rng.integers(1, 300))))
        w = rng.integers(0, 4, u.size)
        keep = w > 0
        ref = exact_full_scan(np.repeat(u, w))
        assert same_result(scan_weighted(u[keep], np.log(u[keep]), w[keep]), ref)


def test_fit_power_law_drops_non_positive_values_as_before():
    x = np.r_[np.zeros(5), -np.ones(3), power_law_sample(np.random.default_rng(2), 2.5, 1.0, 200)]
    assert same_result(fit_power_law(x), exact_full_scan(x))
    u, w = distinct(np.array([1.0, 1.0, 2.0, 5.0, 5.0, 5.0]))
    assert u.tolist() == [1.0, 2.0, 5.0] and w.tolist() == [2, 1, 3]


# ---- resampling: the same draws, so the same numbers as the original loops -----------------------
@pytest.mark.parametrize("seed", range(8))
def test_fit_with_bootstrap_and_gof_equals_the_original_full_scan_fit(seed):
    x = _data(seed + 100) * 3.0
    full = fit_intervals(x, rng=np.random.default_rng(seed), bootstrap=15, gof=15, method="full")
    fast = fit_intervals(x, rng=np.random.default_rng(seed), bootstrap=15, gof=15)
    assert same_result(fast, full)


def test_bootstrap_and_gof_match_the_originals_with_zeros_and_without_a_body():
    rng = np.random.default_rng(9)
    x = np.r_[np.zeros(20), power_law_sample(rng, 2.0, 1.0, 400)]
    ref = full_scan_bootstrap(x, np.random.default_rng(1), 20)
    assert same_result(bootstrap_alpha(x, np.random.default_rng(1), 20), ref)
    y = power_law_sample(rng, 2.0, 1.0, 300)
    f = fit_power_law(y, xmin=float(y.min()))  # x_min at the smallest value: no body to resample
    assert gof_pvalue(y, f, np.random.default_rng(2), 20) == full_scan_gof(y, f, np.random.default_rng(2), 20)


def test_progress_is_reported_per_resample_and_the_library_is_quiet_without_it(capsys):
    calls = []
    x = power_law_sample(np.random.default_rng(3), 2.0, 1.0, 500)
    fit_intervals(x, bootstrap=4, gof=3, progress=lambda *a: calls.append(a))
    assert calls == [("bootstrap", i, 4) for i in range(1, 5)] + [("gof", i, 3) for i in range(1, 4)]
    fit_intervals(x, bootstrap=4, gof=3)
    assert capsys.readouterr() == ("", "")
    buf = io.StringIO()
    with progress_bars(file=buf) as progress:
        fit_report(np.cumsum(x), bootstrap=3, gof=2, progress=progress)
    assert "bootstrap" in buf.getvalue() and "gof" in buf.getvalue()


# ---- data that cannot be fitted, options out of range -------------------------------------------
@pytest.mark.parametrize("times,needle", [
    ([], "0 positive intervals"),
    ([1.0, 2.0], "1 positive interval:"),
    (np.arange(12.0) * 0.5, "all 11 positive intervals are equal"),
    (np.cumsum(np.r_[1.0, 2.0, 3.0, 4.0]), "3 positive intervals"),
    (np.r_[np.zeros(30), 1.0, 2.0], "2 positive intervals"),  # simultaneous exits are no intervals
])
def test_unfit_data_are_class_unfit_with_a_reason(times, needle):
    r = fit_report(times, bootstrap=5, gof=5)
    assert r["class"] == "unfit" and r["alpha"] is None and needle in r["reason"]
    assert r["boot_count"] == 0 and r["gof_p"] is None
    json.dumps(r, allow_nan=False)


def test_no_class_but_unfit_without_a_finite_alpha():
    r = fit_intervals(np.random.default_rng(4).exponential(1.0, 500))
    for a in (math.nan, math.inf, None):
        assert classify({**r, "alpha": a}) == "unfit"
    assert fit_intervals(np.ones(50))["class"] == "unfit"


@pytest.mark.parametrize("option,value,flag", [
    ("bootstrap", -1, "--bootstrap"), ("gof", -5, "--gof"), ("max_candidates", 1, "--max-candidates"),
    ("seed", -1, "--seed"), ("bootstrap", 2.5, "--bootstrap"), ("gof", True, "--gof"),
])
def test_options_out_of_range_are_refused_naming_the_option(option, value, flag):
    opts = {"bootstrap": 0, "gof": 0, "max_candidates": 1000, "seed": 0, option: value}
    with pytest.raises(ConfigError) as err:
        fit_report(np.cumsum(np.ones(20)), **opts)
    msg = str(err.value)
    assert "\n" not in msg and option in msg and flag in msg and repr(value) in msg
    assert isinstance(err.value, ValueError)


# ---- the report and its schema -------------------------------------------------------------------
def _validator():
    jsonschema = pytest.importorskip("jsonschema")
    schema = fit_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


@pytest.mark.parametrize("kind,bootstrap,gof", [
    ("power law", 0, 0), ("power law", 20, 20), ("exponential", 20, 0), ("ties", 0, 10), ("unfit", 10, 10),
    ("tiny", 0, 0),
])
def test_fit_reports_validate_against_the_schema(kind, bootstrap, gof):
    rng = np.random.default_rng(5)
    dt = {"power law": power_law_sample(rng, 2.0, 1.0, 800), "exponential": rng.exponential(1.0, 800),
          "ties": np.round(rng.exponential(1.0, 800), 1), "unfit": np.full(40, 0.25), "tiny": np.ones(3)}[kind]
    about = {"file": "x.csv", "id": "x", "source": "experiment", "time_units": "s", "flux": 1.0, "phi": None}
    r = fit_report(np.r_[0.0, np.cumsum(dt)], bootstrap=bootstrap, gof=gof, seed=3, about=about)
    _validator().validate(json.loads(json.dumps(r, allow_nan=False)))
    assert r["schema_version"] == SCHEMA_VERSION and r["settings"]["gof"] == gof
    assert (r["boot_count"] > 0) == (bootstrap > 0 and kind != "unfit" and kind != "tiny")
    _validator().validate(fit_report(np.cumsum(dt), bootstrap=0, gof=0))  # without the input's description


def test_the_schema_refuses_an_unfit_class_with_an_alpha_and_unknown_keys():
    jsonschema = pytest.importorskip("jsonschema")
    r = fit_report(np.cumsum(power_law_sample(np.random.default_rng(6), 2.0, 1.0, 300)), bootstrap=0, gof=0)
    v = _validator()
    v.validate(r)
    for bad in ({**r, "class": "unfit"}, {**r, "alpha": None}, {**r, "extra": 1}, {**r, "schema_version": 2}):
        with pytest.raises(jsonschema.ValidationError):
            v.validate(bad)
    with pytest.raises(ValueError, match="unknown keys"):
        fit_report([1.0, 2.0], about={"colour": "red"})


def test_every_key_of_the_schema_is_documented():
    doc = (ROOT / "docs" / "analysis.md").read_text()
    props = fit_schema()["properties"]
    keys = set(props) | {k for p in props.values() for k in p.get("properties", {})}
    documented = set(re.findall(r"`([A-Za-z_]+)`", doc))
    assert keys <= documented, sorted(keys - documented)
