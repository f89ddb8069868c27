"""The Snakemake workflow: lint, DAGs for every target and config, a smoke run, partial reruns."""

import re
import subprocess
import sys
import zipfile

import numpy as np
import pytest
import xarray as xr
import yaml
from conftest import assert_same_data, copy_workflow, snakemake, stacked_config

from hopperflow.figures import registry

FIGURES = registry.figures_of("all")  # the figures of `snakemake all`
SUMMARY = {f: registry.FIGURES[f].reads.name for f in FIGURES}
CONFIGS = ["config/config.yaml", "config/paper.yaml", "config/smoke.yaml", "config/clogging.yaml"]
# the rule a dry run of each target must plan, where it is not a simulation
PLANS = {"fig_chamber": "pack", "fig_stability": "stability_table", "study_stability": "stability_table",
         "fig_accuracy": "accuracy_run", "study_accuracy": "accuracy_run", "fig_scenes": "scenes_run",
         "study_scenes": "scenes_run", "docs": "docs_table"}


def test_lint_is_clean(tmp_path):
    d = copy_workflow(tmp_path)
    out = snakemake(d, "--lint")
    assert "Lints for" not in out.stdout + out.stderr


def _merged(configfile: str) -> dict:
    """A shipped config as the workflow reads it (conftest.stacked_config)."""
    return stacked_config(configfile)


@pytest.mark.parametrize("configfile", CONFIGS)
def test_dry_run_builds_every_target(tmp_path, configfile):
    d = copy_workflow(tmp_path)
    cfg = _merged(configfile)
    targets = ["all", *(f"fig_{f.name}" for f in registry.configured_figures(cfg)),
               *(f"study_{s.name}" for s in registry.configured_studies(cfg)), "docs"]
    for t in targets:
        out = snakemake(d, t, "-n", "--configfile", configfile, "--quiet", "rules")
        assert PLANS.get(t, "simulate") in out.stdout, (t, out.stdout[-2000:])
    # the claims: the ledger with the paper's five scenes, the family beyond the paper alone with the clogging one
    from hopperflow.analysis.claims import SUMMARIES as LEDGER

    ledger = all(registry.SUMMARIES[s].configured(cfg) for s in LEDGER)
    if ledger or "clogging" in cfg["scenes"]:
        out = snakemake(d, "claims", "-n", "--configfile", configfile).stdout
        claims_job = out[out.index("rule claims:"):]
        claims_job = claims_job[:claims_job.index("\n\n")]
        reads = set(re.findall(r"summaries/(\w+)\.nc", claims_job))
        assert reads == (set(LEDGER) if ledger else set()) | ({"clogging"} if "clogging" in cfg["scenes"] else set()), \
            claims_job
    # the calibration study (no figure): a target where the config has its section
    if yaml.safe_load((d / configfile).read_text()).get("calibration"):
        out = snakemake(d, "study_calibration", "-n", "--configfile", configfile, "--quiet", "rules")
        assert "study_calibration" in out.stdout


def _choices(command: str) -> set[str]:
    """The {a,b,...} choices of a subcommand's one positional with choices, from its --help."""
    out = subprocess.run([sys.executable, "-m", "hopperflow", command, "--help"], capture_output=True, text=True,
                         check=True).stdout
    return set(re.search(r"\{([^}]*)\}", out).group(1).split(","))


def test_registry_cli_and_workflow_name_the_same_figures(tmp_path):
    """Every registry figure is a `hopperflow figure` choice and a fig_ rule; studies' only where configured."""
    d = copy_workflow(tmp_path)
    rules = set(snakemake(d, "--list-rules").stdout.split())
    default = {f.name for f in registry.configured_figures(_merged("config/config.yaml"))}
    assert {r for r in rules if r.startswith("fig_")} == {f"fig_{f}" for f in default}
    # every figure of the registry is some shipped config's
    assert set().union(*({f.name for f in registry.configured_figures(_merged(c))} for c in CONFIGS)) == set(
        registry.FIGURES)
    # the studies with figures, and the calibration study (tables only, hopperflow.studies.calibration)
    assert {r for r in rules if r.startswith("study_")} == {f"study_{s}" for s in registry.STUDIES} | {
        "study_calibration"}
    assert _choices("figure") == set(registry.FIGURES)
    assert _choices("summarize") == set(registry.SUMMARIES)
    # a config without the accuracy and scenes studies: no such figure, target or table
    cfg = yaml.safe_load((d / "config/config.yaml").read_text())
    del cfg["accuracy"], cfg["scenes_study"]
    (d / "config/config.yaml").write_text(yaml.safe_dump(cfg))
    rules = set(snakemake(d, "--list-rules").stdout.split())
    assert "fig_accuracy" not in rules and "study_accuracy" not in rules and "fig_stability" in rules
    assert "fig_scenes" not in rules and "study_scenes" not in rules
    jobs = _planned(snakemake(d, "docs", "-n").stdout)
    assert sorted(o for r, o in jobs if r == "docs_table") == ["docs/generated/stability.md"]


def test_the_default_profile_is_read_and_lets_the_scheduler_rest_while_the_cores_are_busy(tmp_path):
    """profiles/default beside the Snakefile: Snakemake reads it without being asked, and it spaces the
    scheduler's rescans (its max-jobs-per-timespan) to 10 s."""
    d = copy_workflow(tmp_path)
    prof = yaml.safe_load((d / "profiles/default/config.yaml").read_text())
    assert prof["max-jobs-per-timespan"] == "1000/10s"
    out = snakemake(d, "-n", "fig_chamber", "--configfile", "config/smoke.yaml")
    assert "Using workflow specific profile profiles/default" in out.stdout + out.stderr


def test_bad_config_stops_before_any_job(tmp_path):
    d = copy_workflow(tmp_path)
    cfg = yaml.safe_load((d / "config/smoke.yaml").read_text())
    cfg["scenes"]["gravity"]["sweeps"]["chamber"]["rate"] = [-1.0]
    (d / "config/bad.yaml").write_text(yaml.safe_dump(cfg))
    out = snakemake(d, "-n", "--configfile", "config/bad.yaml", check=False)
    assert out.returncode != 0 and "scenes.gravity.sweeps.chamber.rate[0]" in out.stdout + out.stderr
    cfg = yaml.safe_load((d / "config/smoke.yaml").read_text())
    cfg["engine"]["integrator"]["dt"] = 0.0
    (d / "config/bad.yaml").write_text(yaml.safe_dump(cfg))
    out = snakemake(d, "-n", "--configfile", "config/bad.yaml", check=False)
    assert out.returncode != 0 and "integrator.dt = 0.0" in out.stdout + out.stderr
    (d / "config/unstable.yaml").write_text("engine: {integrator: {dt: 5.0}}\n")  # an overlay above the limit
    out = snakemake(d, "-n", "--configfile", "config/smoke.yaml", "config/unstable.yaml", check=False)
    assert out.returncode != 0 and "integrator.dt = 5 is above the rk4 stability limit" in out.stdout + out.stderr
    assert not (d / "results").exists()


def test_a_config_of_some_scenes_plans_only_theirs(tmp_path):
    """An overlay that drops every scene but gravity (a scene set to null) and adds one of its own: their runs,
    the gravity and experimental figures, no other scene's runs or figures, and no claims target (the ledger
    reads five scenes)."""
    d = copy_workflow(tmp_path)
    scenes = {s: None for s in ("chamber", "simpic", "intervala", "gravtime", "simpdf", "alpha", "clogging")}
    scenes["mine"] = {"sweeps": {"grid": {"driving": "fixed", "exit_width": [1.4, 1.6], "g": 0.1}},
                      "fixed": {"clogs": 1}}
    (d / "config/some.yaml").write_text(yaml.safe_dump({"scenes": scenes}))
    jobs = _planned(snakemake(d, "-n", "--configfile", "config/smoke.yaml", "config/some.yaml").stdout)
    sims = sorted(o for r, o in jobs if r == "simulate")
    mine = [o for o in sims if "_g0.1_" in o]
    assert len(sims) == 2 * (2 + 2) + 2 and len(mine) == 2, sims  # gravity: 2 w x (2 r + 2 g); mine 2 w
    assert all(re.search(r"w1\.[46]_g0\.1_seed1_v[0-9a-f]{8}\.nc$", o) for o in mine), mine  # its own stop rule
    assert all(o.startswith("results/smoke+some/") for o in sims)
    figs = sorted(r for r, _ in jobs if r.startswith("fig_"))
    assert figs == ["fig_ava", "fig_gravity", "fig_intervalfitting", "fig_intervalhist", "fig_phase"], figs
    only = _planned(snakemake(d, "-n", "scene_mine", "--configfile", "config/smoke.yaml", "config/some.yaml").stdout)
    assert sorted(o for r, o in only if r == "simulate") == sorted(mine)  # one scene's runs and nothing else
    out = snakemake(d, "-n", "claims", "--configfile", "config/smoke.yaml", "config/some.yaml", check=False)
    assert out.returncode != 0 and "No rule to produce claims" in out.stdout + out.stderr
    assert not (d / "results").exists()


def test_workflow_config_reads_numbers_refuses_repeats_and_names_the_key_in_one_line(tmp_path):
    d = copy_workflow(tmp_path)
    (d / "config/numbers.yaml").write_text("compliance: {exits: 25, transient_exits: 10, max_time: 2e4}\n"
                                           "scenes:\n  simpic: {sweeps: {run: {rate: 1e-2, stiffness: 1E-3}}}\n")
    out = snakemake(d, "-n", "--configfile", "config/smoke.yaml", "config/numbers.yaml", check=False)
    assert out.returncode == 0, out.stderr[-2000:]
    (d / "config/dup.yaml").write_text("seeds: [1]\nseeds: [2]\n")
    out = snakemake(d, "-n", "--configfile", "config/smoke.yaml", "config/dup.yaml", check=False)
    assert out.returncode == 2 and "'seeds' appears twice" in out.stderr
    (d / "config/bogus.yaml").write_text("bogus: 1\n")
    out = snakemake(d, "-n", "--configfile", "config/smoke.yaml", "config/bogus.yaml", check=False)
    problems = [ln for ln in out.stderr.splitlines() if ln.startswith("hopperflow:")]
    assert out.returncode == 2 and problems == [
        "hopperflow: workflow config: (top level): Additional properties are not allowed ('bogus' was unexpected)"]
    assert "properties:" not in out.stderr  # not the whole schema
    assert not (d / "results").exists()


def test_smoke_run_makes_every_figure_and_summary(smoke_dir):
    for f in FIGURES:
        pdf, png = smoke_dir / f"figures/smoke/{f}.pdf", smoke_dir / f"figures/smoke/{f}.png"
        assert pdf.read_bytes()[:5] == b"%PDF-"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        s = xr.load_dataset(smoke_dir / f"results/smoke/summaries/{SUMMARY[f]}.nc")
        assert s.attrs["figure"] == SUMMARY[f] and "git_commit" in s.attrs
        for v in s.data_vars:
            assert s[v].attrs.get("units") is not None, (f, v)
    alpha = xr.load_dataset(smoke_dir / "results/smoke/summaries/alpha.nc")
    assert np.isfinite(alpha.alpha_vs_rate.values).any()
    gravity = xr.load_dataset(smoke_dir / "results/smoke/summaries/gravity.nc")
    assert np.isfinite(gravity.mean_g.values).all() and (gravity.mean_g.values > 0).all()
    # every simulation job left a benchmark file and a log
    runs = sorted((smoke_dir / "results/smoke/runs").rglob("*.nc"))
    assert runs
    for r in runs:
        rel = r.relative_to(smoke_dir / "results/smoke/runs").with_suffix("")
        assert (smoke_dir / "results/smoke/benchmarks/simulate" / f"{rel}.tsv").exists()
        assert (smoke_dir / "results/smoke/logs/simulate" / f"{rel}.log").exists()


def test_experimental_figures_from_user_data_run_no_simulation(tmp_path):
    """With experiments.data_dir set, the four experimental figures come from that data alone."""
    d = copy_workflow(tmp_path)
    targets = ["fig_ava", "fig_intervalhist", "fig_phase", "fig_intervalfitting"]
    (d / "config/userdata.yaml").write_text("experiments: {data_dir: examples/experiments, bootstrap: 10}\n")
    cfg = ["--configfile", "config/smoke.yaml", "config/userdata.yaml"]
    jobs = _planned(snakemake(d, *targets, "-n", *cfg).stdout)
    assert sorted(r for r, _ in jobs) == sorted(["summary", *targets])
    snakemake(d, *targets, "--cores", "2", *cfg)
    s = xr.load_dataset(d / "results/smoke+userdata/summaries/experiments.nc")
    assert set(s.experiment_id.values) == {"sim_smooth", "sim_intermediate", "sim_avalanche", "sim_tracks"}
    assert set(s.source.values) == {"simulation"}
    assert {"power law", "exponential"} <= set(s.flow_class.values)
    for f in ("ava", "intervalhist", "phase", "intervalfitting"):
        assert (d / f"figures/smoke+userdata/{f}.png").stat().st_size > 1000


def test_missing_data_dir_stops_before_any_job(tmp_path):
    d = copy_workflow(tmp_path)
    (d / "config/nodata.yaml").write_text("experiments: {data_dir: no/such/dir, bootstrap: 10}\n")
    out = snakemake(d, "-n", "--configfile", "config/smoke.yaml", "config/nodata.yaml", check=False)
    assert out.returncode != 0 and "no/such/dir" in out.stdout + out.stderr


def test_report_has_every_figure_with_its_caption(smoke_dir):
    snakemake(smoke_dir, "--configfile", "config/smoke.yaml", "--report", "report.zip")
    with zipfile.ZipFile(smoke_dir / "report.zip") as z:
        html = " ".join(z.read("report/report.html").decode().replace("\\n", " ").split())  # captions' line breaks
    for f in FIGURES:
        assert f'"rule": "fig_{f}"' in html
    alpha = yaml.safe_load((smoke_dir / "config/smoke.yaml").read_text())["scenes"]["alpha"]["sweeps"]
    assert f"against s at r = {alpha['stiffnesses']['rate']}, for exit widths {alpha['rates']['exit_width']}" in html


def _planned(out: str) -> list[tuple[str, str]]:
    """(rule, first output) of every job a dry run lists."""
    jobs = []
    for block in re.split(r"\n(?=(?:local)?rule \w+:)", out):
        m = re.match(r"(?:local)?rule (\w+):", block.strip())
        if m:
            o = re.search(r"output: (\S+)", block)
            jobs.append((m.group(1), o.group(1).rstrip(",") if o else ""))
    return jobs


def _edited(d, cfg, what: str) -> str:
    """``cfg`` written as an edited copy of config/smoke.yaml (a file named smoke.yaml, so that its results are
    the smoke config's, results/smoke/, as when a user edits the file in place); its path relative to ``d``."""
    path = d / "edited" / what / "smoke.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(cfg))
    return str(path.relative_to(d))


def test_nothing_to_do_after_a_complete_run(smoke_dir):
    out = snakemake(smoke_dir, "-n", "--configfile", "config/smoke.yaml")
    assert _planned(out.stdout) == []


def test_a_config_never_touches_another_configs_results(smoke_dir):
    """The smoke run was made in a copy holding the default config's outputs: it wrote only results/smoke/ and
    figures/smoke/, left every default output as it was, and the default config still plans nothing."""
    import json

    held = json.loads((smoke_dir / "held_default.json").read_text())
    assert held and all(f.startswith(("results/config/", "figures/config/")) for f in held)
    for f, (size, mtime) in held.items():
        st = (smoke_dir / f).stat()
        assert (st.st_size, st.st_mtime_ns) == (size, mtime), f
    assert (smoke_dir / "results/smoke/summaries/gravity.nc").exists() and (smoke_dir / "figures/smoke").is_dir()
    assert sorted(p.name for p in (smoke_dir / "results").iterdir()) == ["config", "smoke"]
    assert sorted(p.name for p in (smoke_dir / "figures").iterdir()) == ["config", "smoke"]
    assert not (smoke_dir / "logs").exists() and not (smoke_dir / "benchmarks").exists()  # both inside results/
    assert _planned(snakemake(smoke_dir, "-n").stdout) == []


def test_changing_one_sweep_point_reruns_only_it_and_its_dependents(smoke_dir):
    cfg = yaml.safe_load((smoke_dir / "config/smoke.yaml").read_text())
    cfg["scenes"]["gravtime"]["sweeps"]["rates"]["rate"] = [1.0e-2, 5.0e-2]  # was [1e-2, 3e-2]
    jobs = _planned(snakemake(smoke_dir, "-n", "--configfile", _edited(smoke_dir, cfg, "touched")).stdout)
    rules = sorted(r for r, _ in jobs)
    assert rules == sorted(["point_config", "simulate", "summary", "fig_gravtime", "all"]), jobs
    sim = [o for r, o in jobs if r == "simulate"]
    assert sim == ["results/smoke/runs/compliance/w1.4_r0.05_s0.001_seed1.nc"]
    assert [o for r, o in jobs if r == "summary"] == ["results/smoke/summaries/gravtime.nc"]


def test_a_scene_engine_override_reruns_only_that_scenes_points(smoke_dir):
    cfg = yaml.safe_load((smoke_dir / "config/smoke.yaml").read_text())
    cfg["scenes"]["gravtime"]["engine"] = {"hopper": {"outlet_length": 5.0, "outlet_walls": True}}
    jobs = _planned(snakemake(smoke_dir, "-n", "--configfile", _edited(smoke_dir, cfg, "outlet")).stdout)
    assert sorted({r for r, _ in jobs}) == ["all", "fig_gravtime", "point_config", "simulate", "summary"], jobs
    sim = sorted(o for r, o in jobs if r == "simulate")  # gravtime's points, renamed; no packing (outlet keys)
    rates = cfg["scenes"]["gravtime"]["sweeps"]["rates"]["rate"]
    assert len(sim) == len(rates) and all(re.search(r"_seed1_v[0-9a-f]{8}\.nc$", o) for o in sim), sim
    assert [o for r, o in jobs if r == "summary"] == ["results/smoke/summaries/gravtime.nc"]
    # a droplets override settles its own packings first
    cfg["scenes"]["gravtime"]["engine"] = {"droplets": {"n": 30}}
    jobs = _planned(snakemake(smoke_dir, "-n", "--configfile", _edited(smoke_dir, cfg, "fewer")).stdout)
    assert [o for r, o in jobs if r == "pack"] and all(re.search(r"_p[0-9a-f]{8}\.nc$", o)
                                                        for r, o in jobs if r == "pack"), jobs
    # a bad override stops snakemake before any job, naming the scene's key
    cfg["scenes"]["gravtime"]["engine"] = {"hopper": {"outlet_walls": True}}
    out = snakemake(smoke_dir, "-n", "--configfile", _edited(smoke_dir, cfg, "bad"), check=False)
    assert out.returncode == 2 and "scenes.gravtime.engine: hopper.outlet_walls" in out.stderr, out.stderr[-2000:]


def test_restyling_a_figure_reruns_no_simulation(smoke_dir):
    """A figure rule depends on its summary only: forcing it reruns just the figure."""
    jobs = _planned(snakemake(smoke_dir, "-n", "--configfile", "config/smoke.yaml", "--forcerun", "fig_simpdf").stdout)
    assert sorted(r for r, _ in jobs) == ["all", "fig_simpdf"]


@pytest.mark.parametrize("base, overlay, runs", [("config/config.yaml", "config/studies/ff_fixed_g.yaml", 64),
                                                 ("config/paper.yaml", "config/studies/paper_ff.yaml", 64),
                                                 ("config/config.yaml", "config/studies/ff_low_rate.yaml", 32)])
def test_study_overlays_narrow_the_accuracy_study(tmp_path, base, overlay, runs):
    """An overlay on top of its base config: 2 scenes x its candidates x its seeds, no other simulations."""
    d = copy_workflow(tmp_path)
    out = snakemake(d, "study_accuracy", "-n", "--configfile", base, overlay, "--quiet", "rules")
    counts = dict(re.findall(r"^(\w+)\s+(\d+)$", out.stdout, re.M))
    assert counts.get("accuracy_run") == str(runs) and "simulate" not in counts, out.stdout[-2000:]


def test_exact_overlay_moves_the_paper_config_to_its_own_results(tmp_path):
    """config/studies/paper_exact.yaml: the paper config's simulations (fewer than its own 483: with the exact solve
    at the top level more scenes share runs), planned under results/paper+paper_exact/ with the exact solve and
    fast-forward in their point configs."""
    import yaml

    from hopperflow.sweeps import all_points, engine_config

    d = copy_workflow(tmp_path)
    out = snakemake(d, "-n", "--configfile", "config/paper.yaml", "config/studies/paper_exact.yaml")
    sim = [o for r, o in _planned(out.stdout) if r == "simulate"]
    assert 400 < len(sim) <= 483 and all(o.startswith("results/paper+paper_exact/runs/") for o in sim), \
        out.stdout[-2000:]
    base = yaml.safe_load(open(d / "config/paper.yaml"))
    over = yaml.safe_load(open(d / "config/studies/paper_exact.yaml"))
    base["engine"]["integrator"].update(over["engine"]["integrator"])
    eng = engine_config(base, all_points(base)[0])
    assert eng["integrator"]["viscous"] == "exact" and eng["fastforward"]["enabled"] is True


def test_the_paper_config_plans_eight_seeds_of_every_sweep_point_with_the_ensembles_stop_rules(tmp_path):
    """config/paper.yaml: the paper's sweeps with 8 seeds per point (gravtime's full model 6; the single-run
    illustration intervala one), the ensemble's stop counts, and each scene's own engine."""
    d = copy_workflow(tmp_path)
    out = snakemake(d, "-n", "--configfile", "config/paper.yaml")
    sim = [o for r, o in _planned(out.stdout) if r == "simulate"]
    # 57 sweep points (gravity 14 compliance + 18 fixed g; alpha, on the full model, its 12 rates and 10 more
    # stiffnesses; simpdf, on a model of its own, 3 rates), gravtime 4 rates x 6 seeds less the 6 of r = 1e-3 it
    # shares with alpha's s = 3e-5 (both the full model), simpic 8 seeds (claim 1), intervala 1
    assert len(sim) == 8 * 57 + 6 * 4 - 6 + 8 + 1, out.stdout[-2000:]
    assert all(o.startswith("results/paper/runs/") for o in sim), sim[:3]
    assert sum(re.search(r"_seed8(_v[0-9a-f]{8})?\.nc$", o) is not None for o in sim) == 58  # _v: a scene's engine
    # (57 sweep points and simpic)
    from hopperflow import sweeps
    from hopperflow.sweeps import all_points, engine_config

    def deep(a, b):  # as Snakemake merges config files given one after another
        for k, v in b.items():
            a[k] = deep(a[k], v) if isinstance(v, dict) and isinstance(a.get(k), dict) else v
        return a

    cfg = {}
    for f in ("config/config.yaml", "config/paper.yaml"):
        cfg = deep(cfg, yaml.safe_load(open(d / f)))
    fixed = next(pt for pt in all_points(cfg) if pt.kind == "fixed")
    eng = engine_config(cfg, fixed)
    # gravity's fixed-g points run adaptive_outlet (judged apart from its chamber runs): adaptive steps, the lagged
    # solve, the outlet
    assert eng["integrator"]["step"] == "adaptive" and eng["integrator"]["viscous"] == "lagged"
    assert eng["hopper"]["outlet_length"] == 5.0 and eng["run"]["clogs"] == 20 and eng["run"]["max_time"] == 5e5
    assert eng["run"]["exits"] == 300
    assert eng["fastforward"] == {"enabled": True, "preconditioner": "ilu", "reuse_list": True}
    chamber = next(pt for pt in sweeps.scene_points(cfg, "gravity") if pt.kind == "compliance")
    c_eng = engine_config(cfg, chamber)  # its chamber runs: the exact solve at adaptive steps
    assert c_eng["integrator"]["step"] == "adaptive" and c_eng["integrator"]["viscous"] == "exact"
    alpha = next(pt for pt in sweeps.scene_points(cfg, "alpha"))  # the full model: fixed steps, the exact solve
    a_eng = engine_config(cfg, alpha)
    assert a_eng["integrator"].get("step", "fixed") == "fixed" and a_eng["integrator"]["viscous"] == "exact"
    assert a_eng["hopper"]["outlet_length"] == 5.0 and a_eng["fastforward"] == {"enabled": True}
    simpic = next(pt for pt in all_points(cfg) if pt.tag == "simpic")
    assert engine_config(cfg, simpic)["run"]["exits"] == 600  # its figure's 553-exit window whole


@pytest.mark.parametrize("name", ["gravity", "alpha"])
def test_a_summary_does_not_depend_on_the_order_of_its_runs(smoke_dir, name):
    """The sweeps list a scene's points sweep by sweep; a summary groups its runs by point, seeds in order, so the
    order its inputs come in (the layout of the config's sweeps) changes no value."""
    from hopperflow import sweeps

    cfg = yaml.safe_load((smoke_dir / "config/smoke.yaml").read_text())
    s = registry.SUMMARIES[name]
    runs = [str(smoke_dir / sweeps.run_file("results/smoke", p)) for p in sweeps.scene_points(cfg, name)]
    options = {o.name: o.type(o.from_config(cfg)) for o in s.options}
    by_name = sorted(runs, key=lambda f: f.rsplit("/", 1)[1])  # every point's seeds still in order
    assert by_name != runs
    assert_same_data(s.summarize(by_name, **options), smoke_dir / f"results/smoke/summaries/{name}.nc")
