"""The figure registry: every entry has its module, summary function, scene and caption; figures need no engine."""

import importlib
import inspect
import subprocess
import sys

import pytest
import yaml
from conftest import ROOT

from hopperflow import sweeps, tables
from hopperflow.figures import registry

CONFIGS = ["config/config.yaml", "config/paper.yaml", "config/smoke.yaml", "config/clogging.yaml"]
# modules that run simulations: a figure loading them would need (and compile) the engine to restyle a plot
ENGINE = ("hopperflow.engine", "hopperflow.run", "hopperflow.integrate", "hopperflow.implicit", "hopperflow.studies",
          "hopperflow.packing", "hopperflow.forces", "hopperflow.neighbours")


@pytest.mark.parametrize("name", registry.FIGURES)
def test_every_figure_has_a_module_that_draws(name):
    assert callable(importlib.import_module(f"hopperflow.figures.{name}").draw)


@pytest.mark.parametrize("name", registry.SUMMARIES)
def test_every_summary_has_its_function_and_takes_its_options(name):
    s = registry.SUMMARIES[name]
    params = inspect.signature(getattr(importlib.import_module(s.module), f"summarize_{name}")).parameters
    assert {o.name for o in s.options} <= set(params)


def test_options_of_one_name_are_one_option():
    """The command line has one --<name> per option name, so summaries sharing a name must share the option."""
    by_name = {}
    for s in registry.SUMMARIES.values():
        for o in s.options:
            assert by_name.setdefault(o.name, o) is o


@pytest.mark.parametrize("configfile", CONFIGS)
def test_captions_inputs_and_options_resolve_for_every_config(configfile):
    cfg = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    cfg.update(yaml.safe_load((ROOT / configfile).read_text()))  # as snakemake merges them: section by section
    for f in registry.configured_figures(cfg):
        text = f.render_caption(cfg)
        assert "{" not in text and text.strip(), f.name
    for s in registry.SUMMARIES.values():
        if s.configured(cfg):
            assert s.inputs(cfg, "results"), s.name
            s.command_options(cfg)


def test_scene_summaries_read_scenes_with_runs():
    """A summary built from a scene's runs names a scene sweeps knows (an unknown one would plan no runs)."""
    cfg = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    assert sweeps.run_scenes(cfg) == ["simpic", "intervala", "gravtime", "simpdf", "gravity", "alpha"]
    for name in sweeps.run_scenes(cfg):
        runs = {sweeps.run_file("results", p) for p in sweeps.scene_points(cfg, name)}
        assert set(registry.SUMMARIES[name].inputs(cfg, "results")) == runs


def test_a_config_with_some_scenes_draws_only_their_figures():
    """A scene left out of the config: its figure (and, for gravity and alpha both, the experimental figures
    that read their runs) is not drawn; studies stay as configured."""
    cfg = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    for gone in ("chamber", "simpic", "intervala", "gravtime", "simpdf", "alpha"):
        del cfg["scenes"][gone]
    drawn = set(registry.figures_of("all", cfg))
    assert drawn == {"gravity", "ava", "intervalhist", "phase", "intervalfitting"}
    for f in registry.configured_figures(cfg):
        assert "{" not in f.render_caption(cfg), f.name
    del cfg["scenes"]["gravity"]
    cfg["scenes"]["mine"] = {"sweeps": {"g": {"driving": "fixed", "exit_width": [1.4, 2.0], "g": 0.01}}}
    assert registry.figures_of("all", cfg) == []  # a scene of no figure: its runs, no paper figure
    assert {p.name for p in sweeps.all_points(cfg)} == {f"fixed/w{w}_g0.01_seed{k}" for w in (1.4, 2) for k in (1, 2)}
    cfg["experiments"]["data_dir"] = "examples/experiments"  # user data: the experimental figures again
    assert set(registry.figures_of("all", cfg)) == {"ava", "intervalhist", "phase", "intervalfitting"}


def test_every_study_has_a_table():
    assert set(tables.WRITERS) == set(registry.STUDIES)


def test_figures_and_the_registry_import_no_engine():
    mods = ["hopperflow.figures.registry", *(f"hopperflow.figures.{n}" for n in registry.FIGURES), "hopperflow.tables"]
    code = f"import sys\nfor m in {mods!r}: __import__(m)\nprint([m for m in sys.modules if m.startswith({ENGINE!r})])"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]", out.stdout


def test_stability_table_from_a_small_study():
    from hopperflow.studies.stability import run_study

    ds = run_study(radii=(1.0,), methods=("euler",), laws=("linear",), polydispersities=(0.0,), viscous=("lagged",))
    text = tables.markdown("stability", ds, "results/studies/stability.nc", "snakemake docs --configfile c.yaml")
    assert "`snakemake docs --configfile c.yaml`" in text and "`results/studies/stability.nc`" in text
    assert "| euler | 1 | 1.9964 | 2 |" in text  # Euler: measured within 0.2% of the bound 2/rate
    assert "| linear | lagged | 0 | 1 |" in text


def test_a_figure_given_another_figures_summary_says_which_summary_it_is(smoke_dir, tmp_path, capsys):
    from hopperflow import cli

    gravity = str(smoke_dir / "results/smoke/summaries/gravity.nc")
    code = cli.main(["figure", "alpha", gravity, "-o", str(tmp_path / "a.pdf")])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "is the gravity summary; alpha reads the alpha summary" in err[0], err
    assert not (tmp_path / "a.pdf").exists()
