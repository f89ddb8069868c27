"""The speed/accuracy study: candidate grid, Pareto front, comparison tests, the smoke study and its table."""

import csv
import io
import math

import numpy as np
import pytest
import xarray as xr
import yaml
from conftest import ROOT, copy_workflow
from test_workflow import snakemake

from hopperflow.analysis.comparison import ks_distance, pareto_front, two_sample_p
from hopperflow.params import ConfigError
from hopperflow.stability import dt_limit
from hopperflow.studies import accuracy


def _cfg(**acc):
    cfg = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    cfg["accuracy"].update(acc)
    return cfg


def test_candidates_stop_at_each_methods_stability_bound():
    cfg = _cfg()
    cands = accuracy.candidates(cfg)
    assert accuracy.candidate_name(cands[0]) == "rk4_dt0.05_exact_tol1e-10"
    rmin = accuracy.smallest_radius(cfg["engine"])  # 0.7 at polydispersity 0.1
    assert rmin == pytest.approx(0.7)
    for c in cands:
        assert c["dt"] <= dt_limit(c["method"], rmin, "linear")
    dts = {m: {c["dt"] for c in cands if c["method"] == m} for m in ("rk4", "rk2", "euler")}
    assert max(dts["rk4"]) == 0.8  # 0.8 < 2.785 x 0.7^3 = 0.955
    assert max(dts["euler"]) == 0.4 and max(dts["rk2"]) == 0.4  # 0.8 > 2 x 0.7^3 = 0.686
    names = [accuracy.candidate_name(c) for c in cands]
    assert len(names) == len(set(names)) and "rk4_dt0.1_lagged_ff" in names
    # exact comes with every tolerance, lagged without
    assert {"rk4_dt0.1_exact_tol1e-06", "rk4_dt0.1_exact_tol1e-08", "rk4_dt0.1_lagged"} <= set(names)


def test_adaptive_candidates_are_named_by_tolerance_and_run_adaptive_steps():
    cfg = _cfg(adaptive=[{"viscous": "lagged", "error_tol": 1e-3}, {"viscous": "exact", "error_tol": 1e-5}],
               fastforward=["rk4_dt0.1_lagged", "rk4_adaptive0.001_lagged"])
    names = accuracy.by_name(cfg)
    assert {"rk4_adaptive0.001_lagged", "rk4_adaptive1e-05_exact_tol1e-08", "rk4_adaptive0.001_lagged_ff"} <= set(names)
    eng = accuracy.run_config(cfg, "g0.005", "rk4_adaptive0.001_lagged_ff", 1)
    assert eng["integrator"]["step"] == "adaptive" and eng["integrator"]["error_tol"] == 1e-3
    assert eng["fastforward"]["enabled"] is True
    accuracy.validate(cfg)


def test_unknown_statistical_candidate_is_refused_with_the_known_ones():
    with pytest.raises(ConfigError, match=r"accuracy.statistical: 'rk5_dt0.1_lagged' is not a candidate .*rk4_dt0.1"):
        accuracy.validate(_cfg(statistical=["rk5_dt0.1_lagged"]))


def test_pareto_front_keeps_only_undominated_points():
    cost = [1.0, 2.0, 3.0, 4.0, 5.0, np.nan]
    err = [5.0, 6.0, 2.0, 2.0, 1.0, 0.1]
    assert pareto_front(cost, err).tolist() == [0, 2, 4]


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    d = copy_workflow(tmp_path_factory.mktemp("acc"))
    snakemake(d, "study_accuracy", "--cores", "2", "--configfile", "config/smoke.yaml")
    return d


def test_smoke_study_writes_table_figure_and_provenance(study):
    rows = list(csv.DictReader(io.StringIO((study / "results/smoke/studies/accuracy.csv").read_text())))
    cfg = yaml.safe_load((study / "config/smoke.yaml").read_text())
    names = [accuracy.candidate_name(c) for c in accuracy.candidates(cfg)]
    for scene in accuracy.scenes(cfg):
        window = {r["candidate"]: r for r in rows if r["kind"] == "window" and r["scene"] == scene}
        assert set(window) == set(names)
        assert float(window[names[0]]["position_error"]) == 0.0  # the reference against itself
        runs = {r["candidate"]: r for r in rows if r["kind"] == "runs" and r["scene"] == scene}
        assert set(runs) == {names[0], *cfg["accuracy"]["statistical"]}
        assert all(float(r["cost_core_s"]) > 0 for r in runs.values())
    ds = xr.load_dataset(study / "results/smoke/studies/accuracy.nc")
    assert ds.attrs["git_commit"] and ds.attrs["hopperflow_version"]
    assert (study / "figures/smoke/accuracy.pdf").stat().st_size > 0 and (study / "figures/smoke/accuracy.png").exists()


def test_docs_table_states_its_command_config_and_every_candidate(study):
    """snakemake's accuracy table in docs/generated/: the command, the study's config, every candidate per scene."""
    cfg = ["--configfile", "config/smoke.yaml"]
    snakemake(study, "docs/generated/accuracy.md", "--cores", "1", *cfg)
    text = (study / "docs/generated/accuracy.md").read_text()
    assert "`snakemake docs --configfile config/smoke.yaml`" in text
    assert (study / "results/smoke/studies/accuracy/config.yaml").read_text().rstrip() in text
    smoke = yaml.safe_load((study / "config/smoke.yaml").read_text())
    names = [accuracy.candidate_name(c) for c in accuracy.candidates(smoke)]
    for scene in accuracy.scenes(smoke):
        window = text.split(f"### Scene {scene}: window")[1].split("###")[0]
        assert all(f"`{n}`" in window for n in names)
    assert f"`{names[0]}` (reference)" in text


def test_window_error_of_euler_is_first_order_in_dt(study):
    """Forward Euler's error over a fixed window doubles with dt (exact solve: the tolerance is far below it)."""
    ds = xr.load_dataset(study / "results/smoke/studies/accuracy.nc")
    for scene in ds.scene.values:
        e = ds.window_position_error.sel(scene=scene)
        ratio = float(e.sel(candidate="euler_dt0.2_exact_tol1e-06") / e.sel(candidate="euler_dt0.1_exact_tol1e-06"))
        assert 1.6 < ratio < 2.5, (scene, ratio)
        # and RK4 at the same dt is far closer to the reference than Euler
        rk4, euler = (float(e.sel(candidate=f"{m}_dt0.1_exact_tol1e-06")) for m in ("rk4", "euler"))
        assert rk4 < 0.1 * euler


def test_run_permutation_test_is_uniform_under_the_null_and_detects_a_shift():
    """Same distribution: p rarely small; a shift of half a standard deviation with 4 runs of 40 a side: p near its
    floor 2/C(8, 4) (the observed split and its mirror); runs correlated within themselves (a random offset per
    run) make the textbook KS test reject almost always, and this test at its nominal rate."""
    from scipy import stats

    rng = np.random.default_rng(3)

    def runs(mu=0.0, spread=0.0, sd=1.0):
        return [rng.normal(mu + rng.normal(0, spread) if spread else mu, sd, size=40) for _ in range(4)]

    same = [two_sample_p(runs(), runs()) for _ in range(20)]
    assert np.mean(np.array(same) <= 0.1) <= 0.3
    assert two_sample_p(runs(), runs(0.5)) <= 4 / 70
    naive, ours = [], []
    for _ in range(20):
        a, b = runs(spread=2.0, sd=0.1), runs(spread=2.0, sd=0.1)
        naive.append(stats.ks_2samp(np.concatenate(a), np.concatenate(b)).pvalue)
        ours.append(two_sample_p(a, b))
    assert np.mean(np.array(naive) < 0.05) > 0.8
    assert np.mean(np.array(ours) < 0.05) <= 0.3


def test_ks_distance_is_scipys_statistic():
    from scipy import stats

    rng = np.random.default_rng(2)
    for n, m in ((3, 4), (40, 25), (600, 900)):
        a, b = rng.normal(size=n), np.round(rng.normal(0.3, size=m), 1)  # ties included
        assert ks_distance(a, b) == pytest.approx(stats.ks_2samp(a, b).statistic, abs=1e-12)


def test_permutation_test_samples_splits_when_there_are_too_many():
    """Many seeds: a fixed-seed sample of the splits estimates the exact p (binomial error) reproducibly."""
    rng = np.random.default_rng(5)
    a = [rng.normal(0.0, 1.0, 30) for _ in range(5)]
    b = [rng.normal(0.4, 1.0, 30) for _ in range(5)]
    exact = two_sample_p(a, b)  # C(10, 5) = 252 splits, enumerated
    est = two_sample_p(a, b, max_splits=200)  # fewer than 252: sampled
    assert est != exact and abs(est - exact) <= 4 * math.sqrt(exact * (1 - exact) / 200) + 1 / 200
    assert est == two_sample_p(a, b, max_splits=200)  # reproducible
    # 16 + 16 runs (6e8 splits) finish: the default draws 20000
    many = [rng.normal(0.0, 1.0, 10) for _ in range(32)]
    assert 0.0 < two_sample_p(many[:16], many[16:], max_splits=300) <= 1.0


def test_window_samples_fall_on_whole_steps_of_every_candidate():
    cands = accuracy.candidates(_cfg())
    assert accuracy.sample_spacing(cands) == 4.0  # 0.8 x 5; 0.025 x 160
    with pytest.raises(ValueError, match="accuracy.dts"):
        accuracy.sample_spacing([{"dt": 0.3}, {"dt": 0.7e-3 * np.pi}])
