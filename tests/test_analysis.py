"""Tail fits, model comparison, classification, counts, clogging and data input, against known answers."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy import integrate

from hopperflow.analysis import (
    classify,
    fit_intervals,
    fit_power_law,
    fit_truncated_power_law,
    gof_pvalue,
    power_law_sample,
    truncated_power_law_sample,
    windowed_counts,
)
from hopperflow.analysis.gamma import log_upper_gamma
from hopperflow.analysis.observables import poisson_interval
from hopperflow.experiments import DataError, load_directory, load_experiment

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples" / "experiments"


@pytest.mark.parametrize("alpha", [1.3, 1.6, 2.1, 3.5, 5.0, 6.5])
@pytest.mark.parametrize("n", [300, 1000, 10000])
def test_power_law_alpha_recovered_within_three_standard_errors(alpha, n):
    rng = np.random.default_rng(int(alpha * 1000) + n)
    hits = 0
    for _ in range(200):
        f = fit_power_law(power_law_sample(rng, alpha, 1.0, n))
        hits += abs(f["alpha"] - alpha) <= 3 * f["alpha_err"]
    assert hits >= 190  # at least 95% of 200 trials


@pytest.mark.parametrize("n", [300, 1000, 10000])
def test_exponential_samples_are_classified_exponential(n):
    rng = np.random.default_rng(n)
    classes = [fit_intervals(rng.exponential(2.0, n))["class"] for _ in range(40)]
    assert classes.count("exponential") >= 38


def test_heavy_power_laws_are_classified_power_law():
    rng = np.random.default_rng(5)
    classes = [fit_intervals(power_law_sample(rng, 2.0, 1.0, 1000))["class"] for _ in range(40)]
    assert classes.count("power law") >= 38


@pytest.mark.parametrize("alpha,lam", [(1.5, 0.01), (2.2, 0.05), (0.5, 0.2)])
def test_truncated_power_law_recovers_both_parameters(alpha, lam):
    rng = np.random.default_rng(int(alpha * 10))
    ok_a = ok_l = 0
    trials = 30
    for _ in range(trials):
        x = truncated_power_law_sample(rng, alpha, lam, 1.0, 5000)
        f = fit_truncated_power_law(x, 1.0)
        ok_a += abs(f["alpha"] - alpha) <= 3 * f["alpha_err"]
        ok_l += abs(f["rate"] - lam) <= 3 * f["rate_err"]
    assert ok_a >= 0.9 * trials and ok_l >= 0.9 * trials


def test_truncated_power_law_sampler_matches_its_density():
    rng = np.random.default_rng(0)
    a, lam, xmin = 1.7, 0.05, 1.0
    x = truncated_power_law_sample(rng, a, lam, xmin, 200000)
    z = math.exp(-((a - 1) * math.log(lam) + log_upper_gamma(1 - a, lam * xmin)))
    for q in (2.0, 10.0, 40.0):
        p = integrate.quad(lambda t: z * t**-a * math.exp(-lam * t), q, math.inf)[0]
        assert (x >= q).mean() == pytest.approx(p, abs=4 * math.sqrt(p * (1 - p) / x.size))


@pytest.mark.parametrize("s", [-5.5, -3.0, -2.0, -0.3, 0.0, 0.7, 3.0])
@pytest.mark.parametrize("x", [0.01, 0.5, 1.0, 1.5, 3.0, 30.0])
def test_upper_incomplete_gamma_matches_quadrature_for_negative_first_argument(s, x):
    ref = integrate.quad(lambda t: t ** (s - 1) * math.exp(-t), x, math.inf, epsabs=0, epsrel=1e-13, limit=500)[0]
    assert math.exp(log_upper_gamma(s, x)) == pytest.approx(ref, rel=1e-9)


def test_alpha_and_model_comparison_agree_with_the_powerlaw_package():
    powerlaw = pytest.importorskip("powerlaw")
    rng = np.random.default_rng(11)
    for alpha in (1.8, 2.5, 4.0):
        x = power_law_sample(rng, alpha, 1.0, 1500)
        x = np.concatenate([x, rng.uniform(0.2, 1.0, 300)])  # a body below the tail
        ours = fit_intervals(x)
        # wide parameter range: the package clamps alpha to at most 3 by default
        ref = powerlaw.Fit(x, parameter_ranges={"alpha": [1.0, 20.0]}, verbose=False)
        assert ours["xmin"] == pytest.approx(ref.xmin, rel=0.05)
        assert ours["alpha"] == pytest.approx(ref.power_law.alpha, abs=0.5 * ours["alpha_err"])
        R, p = ref.distribution_compare("power_law", "exponential")
        assert np.sign(R) == np.sign(ours["pl_vs_exp"]["R"])
        assert ours["pl_vs_exp"]["R"] == pytest.approx(R, rel=0.1)
        assert (p < 1e-3 and ours["pl_vs_exp"]["p"] < 1e-3) or ours["pl_vs_exp"]["p"] == pytest.approx(p, rel=0.5)


def test_goodness_of_fit_accepts_a_power_law_and_rejects_an_exponential():
    rng = np.random.default_rng(2)
    x = power_law_sample(rng, 2.5, 1.0, 2000)
    assert gof_pvalue(x, fit_power_law(x), rng, count=60) > 0.1
    y = rng.exponential(1.0, 5000)
    assert gof_pvalue(y, fit_power_law(y), rng, count=60) < 0.1


def test_bootstrap_spread_is_close_to_the_standard_error():
    rng = np.random.default_rng(3)
    x = power_law_sample(rng, 2.2, 1.0, 3000)
    r = fit_intervals(x, rng=rng, bootstrap=100)
    assert 0.5 * r["alpha_err"] < r["alpha_boot_std"] < 3 * r["alpha_err"]


def test_classification_thresholds_are_parameters():
    rng = np.random.default_rng(4)
    r = fit_intervals(power_law_sample(rng, 2.0, 1.0, 2000))
    assert r["class"] == "power law"
    assert classify(r, {"alpha_power_max": 1.5}) == "intermediate"


def test_windowed_counts_have_mean_ten_and_poisson_skewness():
    rng = np.random.default_rng(6)
    t = np.cumsum(rng.exponential(1.0, 200000))
    window, counts, skew = windowed_counts(t)
    assert counts.mean() == pytest.approx(10, rel=0.01)
    assert skew == pytest.approx(1 / math.sqrt(10), abs=0.03)  # Poisson: skewness 1/sqrt(mean)


def test_the_exact_poisson_interval_of_p_clog_covers_at_least_its_level():
    rng = np.random.default_rng(7)
    P, covered, trials = 0.02, 0, 1000
    for _ in range(trials):
        k = rng.binomial(500, P)  # clogs among 500 droplets
        lo, hi = poisson_interval(k, 500, 0.95)
        covered += lo <= P <= hi
    assert covered / trials >= 0.95 - 2 * math.sqrt(0.05 * 0.95 / trials)  # exact: conservative, never below


# ---- data input ------------------------------------------------------------
def _write(path, text):
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    "csv,sidecar,needle",
    [
        ("", None, "empty file"),
        ("exit_time\n", None, "header only"),
        ("exit_time\n1.0\n", None, "fewer than 2 exits"),
        ("exit_time\n1.0\n3.0\n2.0\n", None, "not in increasing order"),
        ("exit_time\n1.0\nnan\n3.0\n", None, "not a finite number"),
        ("exit_time\n1.0\nabc\n", None, "is not a number"),
        ("time\n1.0\n2.0\n", None, "missing column 'exit_time'"),
        ("exit_time\n1.0\n2.0\n", "time_units: ms\n", "must be in seconds"),
        ("frame,particle,x,y\n0,1,-1,0\n1,1,1,0\n", "id: t\n", "frame_rate"),
    ],
)
def test_bad_input_names_the_file_and_the_problem(tmp_path, csv, sidecar, needle):
    f = _write(tmp_path / "data.csv", csv)
    if sidecar:
        _write(tmp_path / "data.yaml", sidecar)
    with pytest.raises(DataError) as err:
        load_experiment(f)
    assert f.name in str(err.value) and needle in str(err.value)


def test_exit_times_from_trajectories_are_interpolated_crossings(tmp_path):
    """Particles moving at constant speed cross x = 5 at known times."""
    rows = ["frame,particle,x,y"]
    speeds = {1: 0.5, 2: 0.25, 3: 1.0}
    starts = {1: 0.0, 2: 2.0, 3: -10.0}
    for frame in range(40):
        for p, v in speeds.items():
            rows.append(f"{frame},{p},{starts[p] + v * frame:.6f},{p}")
    _write(tmp_path / "tracks.csv", "\n".join(rows) + "\n")
    _write(tmp_path / "tracks.yaml", "frame_rate: 2.0\nexit_line: {axis: x, position: 5.0, direction: 1}\n")
    ex = load_experiment(tmp_path / "tracks.csv")
    expect = sorted((5.0 - starts[p]) / v / 2.0 for p, v in speeds.items())
    assert np.allclose(ex.exit_times, expect, atol=1e-9)


def test_example_dataset_loads_and_is_labelled_simulation():
    exps = load_directory(EXAMPLES)
    assert {e.id for e in exps} == {"sim_smooth", "sim_intermediate", "sim_avalanche", "sim_tracks"}
    assert all(e.source == "simulation" for e in exps)
    by_id = {e.id: e for e in exps}
    assert by_id["sim_tracks"].meta["input"] == "trajectories" and by_id["sim_tracks"].exit_times.size > 20
    classes = {e.id: fit_intervals(np.diff(e.exit_times))["class"] for e in exps}
    assert classes["sim_avalanche"] == "power law" and classes["sim_smooth"] == "exponential"


def test_fit_cli_prints_json_for_csv_and_reports_bad_files(tmp_path):
    out = subprocess.run([sys.executable, "-m", "hopperflow", "fit", str(EXAMPLES / "sim_avalanche.csv"),
                          "--bootstrap", "10", "--gof", "10"], capture_output=True, text=True, check=True)
    d = json.loads(out.stdout)
    for k in ("alpha", "alpha_err", "xmin", "n_tail", "pl_vs_exp", "pl_vs_truncated", "class", "gof_p",
              "alpha_boot_std"):
        assert k in d
    bad = _write(tmp_path / "bad.csv", "exit_time\n")
    out = subprocess.run([sys.executable, "-m", "hopperflow", "fit", str(bad)], capture_output=True, text=True)
    assert out.returncode == 2 and str(bad) in out.stderr
