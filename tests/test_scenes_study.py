"""The per-scene fidelity study (studies/scenes.py): the equivalence rule, probes, run configs, validation."""

import copy
import math

import numpy as np
import pytest
import yaml
from conftest import stacked_config

from hopperflow import sweeps
from hopperflow.figures.registry import scene_reads
from hopperflow.params import ConfigError, load_params
from hopperflow.studies import scenes

SMOKE = yaml.safe_load(open("config/smoke.yaml"))


def test_equivalence_passes_only_when_the_whole_interval_is_inside_the_margin():
    rng = np.random.default_rng(0)
    full = 1.0 + 0.01 * rng.standard_normal(8)
    same = 1.0 + 0.01 * rng.standard_normal(8)
    assert scenes.equivalence(full, same, 0.05)["passes"]  # equal within a small noise: inside 5%
    shifted = same + 0.2
    eq = scenes.equivalence(full, shifted, 0.05)
    assert not eq["passes"] and eq["ci_low"] > 0.05  # a real difference
    noisy = 1.0 + 0.5 * rng.standard_normal(8)  # centred, but too noisy to show equivalence
    eq = scenes.equivalence(full, noisy, 0.05)
    assert not eq["passes"] and eq["ci_low"] < 0 < eq["ci_high"]
    assert not scenes.equivalence(full, same[:1], 0.05)["passes"]  # one run: never


def test_a_noisier_model_does_not_pass_more_easily():
    rng = np.random.default_rng(1)
    full = 1.0 + 0.02 * rng.standard_normal(6)
    z = rng.standard_normal(6)
    widths = [scenes.equivalence(full, 1.0 + s * z, 1.0)["ci_high"] - scenes.equivalence(full, 1.0 + s * z, 1.0)[
        "ci_low"] for s in (0.01, 0.05, 0.2)]
    assert widths == sorted(widths)


def test_probe_runs_use_the_full_model_then_the_candidate_then_the_point():
    cfg = SMOKE
    st = cfg["scenes_study"]
    scene = scenes.study_scenes(cfg)[0]
    label = next(iter(scenes.probes(cfg, scene)))
    full_name, model = scenes.models(cfg)[:2]
    run = scenes.run_label(cfg, scene, label)
    full = load_params(scenes.run_config(cfg, full_name, run, 1))
    cand = load_params(scenes.run_config(cfg, model, run, 1))
    assert full.digest() != cand.digest()
    for sec, keys in st["models"][1]["engine"].items():
        for k, v in keys.items():
            assert getattr(getattr(cand, sec), k) == v
    for sec, keys in st["models"][0]["engine"].items():  # the full model's keys the candidate leaves alone
        for k, v in keys.items():
            if k not in st["models"][1]["engine"].get(sec, {}):
                assert getattr(getattr(cand, sec), k) == v
    assert len(scenes.run_stems(cfg)) == len(scenes.models(cfg)) * len(st["seeds"]) * len(st["probes"])
    scenes.validate(cfg)


def test_scenes_probing_one_point_share_its_runs_and_models_share_packings():
    cfg = yaml.safe_load(open("config/paper.yaml"))
    st = cfg["scenes_study"]
    runs = scenes.study_runs(cfg)
    points = {scenes.probe_label(p) for p in st["probes"]}
    assert set(runs) == points and len(runs) < len(st["probes"])  # gravity, alpha and simpdf share r = 1e-3
    n_seeds = sum(len(sweeps.study_model_seeds(cfg, m)) for m in scenes.models(cfg))
    extra = sum(len(s) for p in st["probes"] for s in (p.get("seeds") or {}).values())  # the probes' own seeds
    assert len(scenes.run_stems(cfg)) == len(runs) * n_seeds + extra
    # the study's own stop rules, the same for every model
    run = load_params(scenes.run_config(cfg, "quick", "r0.001_s3e-05_w1.4", 2))
    assert (run.run.exits, run.run.transient_exits, run.run.seed) == (300, 100, 2)
    # a scene with stop rules of its own gets a run of its own
    cfg2 = copy.deepcopy(cfg)
    cfg2["scenes"]["simpic"]["compliance"] = {"max_time": 1.0e+6}  # a key the study does not set itself
    label = scenes.run_label(cfg2, "simpic", "r0.001_s3e-05_w1.4")
    assert label.startswith("r0.001_s3e-05_w1.4_x")
    assert label != scenes.run_label(cfg2, "gravtime", "r0.001_s3e-05_w1.4")
    assert len(scenes.study_runs(cfg2)) == len(runs) + 1
    # models with the top level's droplets and hopper (the outlet aside) start from its packings
    packs = {m: scenes.run_packing(cfg, m, "g0.005_w1.4", 3) for m in scenes.models(cfg)}
    assert packs["full"] == packs["lagged"] == packs["adaptive"] == "w1.4_seed3"
    assert packs["quick"].startswith("w1.4_seed3_p")
    assert set(packs.values()) <= set(sweeps.packings(cfg))
    pack = load_params(sweeps.packing_config(cfg, *sweeps.packings(cfg)[packs["quick"]]))
    assert (pack.droplets.n, pack.hopper.channel_width) == (150, 10.0)


def test_validation_names_the_problem():
    cfg = copy.deepcopy(SMOKE)
    cfg["scenes_study"]["probes"].append({"scene": "chamber", "exit_width": 1.4, "g": 0.01})
    cfg["scenes_study"]["probes"].append({"scene": "alpha", "exit_width": 1.4, "g": 0.01})
    cfg["scenes_study"]["margins"].pop("mean_g", None)
    cfg["scenes_study"]["models"].append(dict(cfg["scenes_study"]["models"][1]))
    with pytest.raises(ConfigError) as err:
        scenes.validate(cfg)
    msg = str(err.value)
    assert "scenes_study.probes[2].scene = 'chamber'" in msg and "no margin for mean_g" in msg
    assert "the alpha figure reads no fixed runs" in msg and "names repeat" in msg


def test_study_scenes_runs_on_the_smoke_config(tmp_path):
    """snakemake study_scenes end to end: runs, table (NetCDF, CSV), figure, Markdown table."""
    import subprocess
    import sys

    import xarray as xr
    from conftest import copy_workflow

    d = copy_workflow(tmp_path)
    out = subprocess.run([sys.executable, "-m", "snakemake", "study_scenes", "--cores", "2", "--configfile",
                          "config/smoke.yaml"], cwd=d, capture_output=True, text=True, timeout=900)
    assert out.returncode == 0, out.stderr[-3000:]
    ds = xr.load_dataset(d / "results/smoke/studies/scenes.nc")
    study = SMOKE["scenes_study"]
    n_obs = sum(len(scenes.OBSERVABLES[p["scene"]]["fixed" if "g" in p else "compliance"]) for p in study["probes"])
    assert ds.sizes["row"] == n_obs * (len(study["models"]) - 1)
    assert ds.attrs["chosen_gravity"] in scenes.models(SMOKE)
    assert ds.attrs["git_commit"] and ds.attrs["hopperflow_version"]  # the table's provenance
    measured = ds.observable.values != "p_clog"  # no clog in the smoke runs: P_clog has no value
    assert (ds.n_full.values[measured] == len(study["seeds"])).all() and np.isfinite(ds.cost_ratio.values).all()
    assert (d / "figures/smoke/scenes.pdf").exists()
    assert (d / "results/smoke/studies/scenes.csv").read_text().count("\n") > 1
    md = tmp_path / "scenes.md"
    nc = str(d / "results/smoke/studies/scenes.nc")
    subprocess.run(["hopperflow", "table", "scenes", nc, "-o", str(md)], check=True)
    assert "### Scene gravity: chosen" in md.read_text()


def test_an_undefined_run_counts_against_the_model_and_p_is_the_tost_p():
    rng = np.random.default_rng(2)
    full = 1.0 + 0.01 * rng.standard_normal(6)
    cand = 1.0 + 0.01 * rng.standard_normal(6)
    ok = scenes.equivalence(full, cand, 0.05)
    assert ok["passes"] and 0.0 <= ok["p_equivalence"] < 0.05  # inside the margin: TOST rejects non-equivalence
    cand[2] = np.nan  # one candidate run without a value (a failed fit)
    assert not scenes.equivalence(full, cand, 0.05)["passes"]
    far = scenes.equivalence(full, full + 0.2, 0.05)
    assert far["p_equivalence"] > 0.5
    # undefined in every run of both (no clog seen at a high g): nothing to compare, it passes as such
    none = scenes.equivalence(np.full(4, np.nan), np.full(8, np.nan), math.nan)
    assert none["undefined"] and none["passes"]
    assert not scenes.equivalence(np.full(4, np.nan), cand[:3], math.nan)["passes"]  # clogs in one only


def test_no_clog_on_either_side_is_no_difference():
    """P_clog with no clog in any run of either model: 0 on both, no standard error; no difference detected."""
    from hopperflow.analysis import ensemble

    def no_clog(n):
        return ensemble.Ensemble(0.0, np.zeros(n), np.full(10, np.nan), n, math.nan, n - 1.0)

    row = scenes.equivalence(no_clog(8), no_clog(8), 0.0)
    assert row["passes"] and row["diff"] == 0.0 and not row["resolvable"] and not row["undefined"]
    clogs = ensemble.Ensemble(0.01, np.full(8, 0.01), np.full(10, np.nan), 8, 0.002, 7.0)
    assert not scenes.equivalence(no_clog(8), clogs, 0.0)["passes"]  # clogs on one side only: not this case


def test_a_row_the_full_models_noise_cannot_resolve_passes_only_without_a_detected_difference():
    rng = np.random.default_rng(3)
    z = rng.standard_normal(4)
    full = 1.0 + 0.5 * rng.standard_normal(4)  # far noisier than the 5% margin allows at 4 runs
    centred = scenes.equivalence(full, full.mean() + 0.5 * z, 0.05)
    assert not centred["resolvable"] and not centred["equivalent"] and not centred["different"]
    assert centred["passes"]  # no difference detected: the weaker statement the table names
    shifted = scenes.equivalence(full, full.mean() + 5.0 + 0.5 * z, 0.05)
    assert shifted["different"] and not shifted["passes"]
    # resolvability is the full model's alone: a noisier candidate cannot make a row unresolvable
    tight = 1.0 + 0.01 * rng.standard_normal(4)
    for s in (0.001, 0.01, 1.0):
        eq = scenes.equivalence(tight, 1.0 + s * z, 0.05)
        assert eq["resolvable"]
        assert eq["passes"] == eq["equivalent"]
    assert not scenes.equivalence(tight, 1.0 + 1.0 * z, 0.05)["passes"]  # too noisy to show equivalence


def test_models_may_have_seeds_of_their_own():
    cfg = yaml.safe_load(open("config/paper.yaml"))
    st = cfg["scenes_study"]
    n_runs = len(scenes.study_runs(cfg))
    per_model = {m: len(sweeps.study_model_seeds(cfg, m)) for m in scenes.models(cfg)}
    assert per_model["full"] == 8 and per_model["quick"] == len(st["seeds"])
    extra = sum(len(s) for p in st["probes"] for s in (p.get("seeds") or {}).values())  # the probes' own seeds
    assert len(scenes.run_stems(cfg)) == n_runs * sum(per_model.values()) + extra
    bad = copy.deepcopy(cfg)
    bad["scenes_study"]["models"][1]["seeds"] = [1]
    pooled = r"scenes_study.models\[1\].seeds: at least 4 \(alpha, g_p10, g_p90 are pooled"
    with pytest.raises(ConfigError, match=pooled):
        scenes.validate(bad)


def test_the_override_a_scene_needs_to_run_a_model_gives_that_models_engine():
    cfg = yaml.safe_load(open("config/paper.yaml"))
    assert scenes.scene_override(cfg, "lagged") == {}  # the paper config's own engine
    for model in scenes.models(cfg):
        over = scenes.scene_override(cfg, model)
        cfg2 = copy.deepcopy(cfg)
        cfg2["scenes"]["gravity"]["engine"] = over
        assert sweeps.normal_engine(sweeps.scene_engine(cfg2, "gravity")) == sweeps.normal_engine(
            sweeps.study_model_engines(cfg)[model])


def test_a_probe_may_ask_more_seeds_of_some_models_and_probes_sharing_a_run_share_them():
    cfg = copy.deepcopy(SMOKE)
    st = cfg["scenes_study"]
    p = st["probes"][0]
    full, cand = scenes.models(cfg)[:2]
    p["seeds"] = {full: [7, 9]}
    label = scenes.run_label(cfg, p["scene"], scenes.probe_label(p))
    assert scenes.run_seeds(cfg, full, label) == sorted({*sweeps.study_model_seeds(cfg, full), 7, 9})
    assert scenes.run_seeds(cfg, cand, label) == sweeps.study_model_seeds(cfg, cand)
    assert f"{full}/{label}_seed9" in scenes.run_stems(cfg)
    v = sweeps.engine_packing_variant(cfg, sweeps.study_model_engines(cfg)[full])
    assert sweeps.packing_name(float(p["exit_width"]), 9, v) in sweeps.packings(cfg)
    p["seeds"] = {"nosuchmodel": [9]}
    with pytest.raises(ConfigError, match=r"probes\[0\].seeds.nosuchmodel"):
        scenes.validate(cfg)


def test_a_scene_probed_under_both_drivings_gets_a_model_per_driving():
    """gravity's fixed-g runs take scenes.gravity.fixed.engine over the scene's engine; its chamber runs do not;
    the override the study writes for the fixed-g unit, merged over the scene's chosen model, is the model."""
    cfg = yaml.safe_load(open("config/paper.yaml"))
    assert [(u, k) for u, s, k in scenes.judged_units(cfg) if s == "gravity"] == [("gravity", "compliance"),
                                                                                  ("gravity.fixed", "fixed")]
    cfg2 = copy.deepcopy(cfg)
    models = sweeps.study_model_engines(cfg)
    cfg2["scenes"]["gravity"]["engine"] = scenes.scene_override(cfg, "full")
    cfg2["scenes"]["gravity"]["fixed"] = {"engine": scenes.scene_override(cfg, "adaptive_outlet", over="full"),
                                         "clogs": 7}
    assert sweeps.normal_engine(sweeps.scene_engine(cfg2, "gravity", "fixed")) == sweeps.normal_engine(
        models["adaptive_outlet"])
    assert sweeps.normal_engine(sweeps.scene_engine(cfg2, "gravity", "compliance")) == sweeps.normal_engine(
        models["full"])
    assert sweeps.scene_stops(cfg2, "gravity", "fixed")["clogs"] == 7  # the stop rules without the engine
    assert "engine" not in sweeps.scene_stops(cfg2, "gravity", "fixed")
    fixed = [p for p in sweeps.scene_points(cfg2, "gravity") if p.kind == "fixed"]
    chamber = [p for p in sweeps.scene_points(cfg2, "gravity") if p.kind == "compliance"]
    assert len({p.variant for p in fixed}) == 1 and {p.variant for p in fixed} != {p.variant for p in chamber}
    run = sweeps.engine_config(cfg2, fixed[0])
    assert run["integrator"]["step"] == "adaptive" and run["run"]["clogs"] == 7
    bad = copy.deepcopy(cfg2)
    bad["scenes"]["gravity"]["fixed"]["engine"] = {"integrator": {"dt": -1.0}}
    with pytest.raises(ConfigError, match="scenes.gravity.fixed.engine"):
        sweeps.validate_points(bad, scene_reads())


def _study_page(path="docs/generated/scenes.md") -> dict[str, tuple[str, set[str]]]:
    """The committed study page: scene -> (chosen model, the models that pass it)."""
    import re

    out, scene = {}, None
    for line in open(path):
        m = re.match(r"### Scene ([\w.]+): chosen (\S+)", line)
        if m:
            scene = m.group(1)
            out[scene] = (m.group(2), set())
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if scene and len(cells) >= 6 and cells[4] == "yes" and cells[0] in scenes.models(SMOKE) + [
                m["name"] for m in yaml.safe_load(open("config/paper.yaml"))["scenes_study"]["models"]]:
            out[scene][1].add(cells[0])
    return out


def test_the_paper_config_runs_each_studied_scene_with_a_model_the_study_passed():
    """config/paper.yaml's scene engines against the committed study page (docs/generated/scenes.md): each
    scene the study probed runs the chosen model, or another that passes every row there (one a second
    scene already runs at the same points, so that they share runs), or the full model."""
    cfg = yaml.safe_load(open("config/paper.yaml"))
    page = _study_page()
    units = {unit: (scene, kind) for unit, scene, kind in scenes.judged_units(cfg)}
    assert set(page) == set(units)
    engines = {m: sweeps.normal_engine(e) for m, e in sweeps.study_model_engines(cfg).items()}
    for unit, (chosen, passing) in page.items():
        mine = sweeps.normal_engine(sweeps.scene_engine(cfg, *units[unit]))
        runs = [m for m, e in engines.items() if e == mine]
        assert runs, f"scenes.{unit}.engine is none of the study's models"
        assert runs[0] in passing | {chosen, scenes.models(cfg)[0]}, (unit, runs[0], chosen, passing)


def _clogging_study_config() -> dict:
    """config/studies/clogging_fidelity.yaml over config/clogging.yaml over the default config, as Snakemake
    stacks them."""
    return stacked_config("config/clogging.yaml", "config/studies/clogging_fidelity.yaml")


def test_the_clogging_scenes_fidelity_overlay_is_valid_over_its_config():
    """config/studies/clogging_fidelity.yaml over config/clogging.yaml: the clogging scene has observables
    (P_clog, the mean arch size) with margins, and every run's engine config loads (scenes.validate)."""
    cfg = _clogging_study_config()
    scenes.validate(cfg)
    assert scenes.OBSERVABLES["clogging"] == {"fixed": ("p_clog", "arch_size")}
    assert len(scenes.run_stems(cfg)) == 5 * 2 * 8


def test_the_clogging_config_runs_the_model_its_fidelity_study_chose():
    """config/clogging.yaml's scene engine is the model docs/generated/scenes_clogging.md chose (the study of
    config/studies/clogging_fidelity.yaml over it)."""
    import re

    cfg = _clogging_study_config()
    chosen = re.search(r"### Scene clogging: chosen (\S+)", open("docs/generated/scenes_clogging.md").read())[1]
    engines = {m: sweeps.normal_engine(e) for m, e in sweeps.study_model_engines(cfg).items()}
    (unit, scene, kind), = [u for u in scenes.judged_units(cfg) if u[1] == "clogging"]
    assert engines[chosen] == sweeps.normal_engine(sweeps.scene_engine(cfg, scene, kind)), (unit, chosen)
