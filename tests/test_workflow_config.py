"""The workflow config as Snakemake hands it over (workflow_config.py): numbers, strict files, one-line errors."""

from pathlib import Path

import pytest
import yaml

from hopperflow import workflow_config
from hopperflow.errors import ConfigError

SCHEMA = Path(__file__).resolve().parents[1] / "workflow/schemas/config.schema.yaml"
SMOKE = Path(__file__).resolve().parents[1] / "config/smoke.yaml"


def test_strings_that_yaml_1_2_reads_as_numbers_become_numbers():
    cfg = {"a": "1e-2", "b": ["5.53e5", "x", "1E3"], "c": {"d": "2e4", "e": "seeds", "f": "1e"}, "g": 3}
    assert workflow_config.numbers_as_written(cfg) == {"a": 0.01, "b": [5.53e5, "x", 1000.0],
                                                       "c": {"d": 2e4, "e": "seeds", "f": "1e"}, "g": 3}


def test_a_snakemake_loaded_config_with_exponents_passes_the_schema(tmp_path):
    cfg = yaml.safe_load(SMOKE.read_text())  # as Snakemake loads it: YAML 1.1
    cfg["scenes"]["simpic"]["sweeps"]["run"]["rate"] = "1e-2"
    cfg["scenes"]["gravity"]["sweeps"]["fixed"]["g"] = ["1e-2", "5E-2"]
    out = workflow_config.prepare(cfg, [SMOKE], SCHEMA)
    assert out["scenes"]["simpic"]["sweeps"]["run"]["rate"] == 0.01
    assert out["scenes"]["gravity"]["sweeps"]["fixed"]["g"] == [0.01, 0.05]


def test_repeated_keys_and_empty_files_are_refused(tmp_path):
    dup = tmp_path / "dup.yaml"
    dup.write_text("seeds: [1]\nscenes: {}\nseeds: [2]\n")
    with pytest.raises(ConfigError, match="'seeds' appears twice"):
        workflow_config.check_files([dup])
    empty = tmp_path / "empty.yaml"
    empty.write_text("")
    with pytest.raises(ConfigError, match="is empty"):
        workflow_config.check_files([empty])


def test_each_schema_problem_is_one_line_naming_its_key():
    cfg = yaml.safe_load(SMOKE.read_text())
    cfg["bogus"] = 1
    cfg["scenes"]["gravity"]["sweeps"]["chamber"]["rate"] = ["abc", -1.0]
    cfg["scenes"]["gravity"]["sweeps"]["fixed"]["driving"] = "fixd"
    cfg["scenes"]["gravity"]["rates"] = [1.0e-3]  # the layout before sweeps
    cfg["scenes"]["intervala"]["snapshots"].pop("dt")
    del cfg["scenes"]["alpha"]["sweeps"]["rates"]
    errors = workflow_config.schema_errors(cfg, SCHEMA)
    assert "(top level): Additional properties are not allowed ('bogus' was unexpected)" in errors
    assert any(e.startswith("scenes.gravity.sweeps.chamber.rate[0]: 'abc' is not of type 'number'") for e in errors)
    assert any(e.startswith("scenes.gravity.sweeps.chamber.rate[1]:") for e in errors)
    assert "scenes.gravity.sweeps.fixed.driving: 'fixd' is not one of ['compliance', 'fixed']" in errors
    assert "scenes.gravity: Additional properties are not allowed ('rates' was unexpected)" in errors
    assert "scenes.intervala.snapshots: 'dt' is a required property" in errors
    assert "scenes.alpha.sweeps: 'rates' is a required property" in errors
    assert all("\n" not in e and len(e) < 260 for e in errors)


def test_packings_that_did_not_settle_are_named_at_the_end_of_the_workflow(small_packing, tmp_path):
    import shutil

    import xarray as xr

    from hopperflow.workflow_config import unsettled_warnings

    shutil.copy(small_packing, tmp_path / "a.nc")
    ds = xr.load_dataset(small_packing)
    ds.attrs["settled"] = 1 - int(ds.attrs["settled"])
    ds.to_netcdf(tmp_path / "b.nc")
    lines = unsettled_warnings(tmp_path)
    assert len(lines) == 1 and "did not settle" in lines[0] and "packing.v_settle" in lines[0]


def test_each_stack_of_config_files_names_its_own_folders():
    """results/<name>, figures/<name> from the files' names in order; a config that names its folders keeps them."""
    of = workflow_config.output_folders
    assert of({}, ["config/config.yaml"]) == ("results/config", "figures/config")
    assert of({}, ["config/paper.yaml", "config/studies/outlet5.yaml"]) == ("results/paper+outlet5",
                                                                            "figures/paper+outlet5")
    assert of({}, ["/elsewhere/paper.yml"]) == ("results/paper", "figures/paper")  # an edited copy: same folders
    assert of({"results_dir": "results_outlet", "figures_dir": "figures_outlet"}, []) == ("results_outlet",
                                                                                        "figures_outlet")
    assert of({"results_dir": "elsewhere/mine/"}, ["config/smoke.yaml"]) == ("elsewhere/mine", "figures/mine")
    assert of({"figures_dir": "figs"}, ["config/smoke.yaml"]) == ("results/figs", "figs")
    for bad in ("my config.yaml", "a{b}.yaml", ".yaml"):
        with pytest.raises(ConfigError, match="names the results folder"):
            of({}, [bad])
    with pytest.raises(ConfigError, match="no config file"):
        of({}, [])


def test_a_packing_file_that_cannot_be_read_is_named_not_a_traceback(tmp_path):
    (tmp_path / "w1.4_seed1.nc").write_bytes(b"")
    lines = workflow_config.unsettled_warnings(tmp_path)
    assert len(lines) == 1 and "cannot be read" in lines[0] and "w1.4_seed1.nc" in lines[0]


def test_a_scene_set_to_null_is_left_out():
    cfg = yaml.safe_load(SMOKE.read_text())
    cfg["scenes"]["alpha"] = None  # as an overlay's `scenes: {alpha: null}` arrives, merged over the base
    out = workflow_config.prepare(cfg, [SMOKE], SCHEMA)
    assert "alpha" not in out["scenes"] and "gravity" in out["scenes"]
