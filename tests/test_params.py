"""Configuration: defaults, validation messages, overrides, round trips."""

import math

import pytest
import yaml

from hopperflow.params import ConfigError, load_params


def test_defaults_are_model_md():
    p = load_params({})
    assert (p.droplets.n, p.droplets.radius_mean, p.droplets.polydispersity) == (500, 1.0, 0.1)
    assert (p.hopper.exit_width, p.hopper.angle_deg, p.hopper.channel_width) == (1.4, 56.0, 20.0)
    assert p.hopper.wall_force == "linear"
    assert (p.driving.mode, p.driving.rate, p.driving.stiffness) == ("compliance", 1e-3, 1e-4)
    assert (p.integrator.method, p.integrator.dt, p.integrator.viscous, p.integrator.tol) == ("rk4", 0.1, "exact", 1e-8)
    assert (p.clog.quiet_time, p.clog.v_max) == (100.0, 1e-5)
    assert p.run.clogs == math.inf and p.run.max_time == math.inf and p.run.exits == 1000


@pytest.mark.parametrize(
    "section,key,value,needle",
    [
        ("droplets", "n", 0, ">= 1"),
        ("droplets", "n", 2.5, "integer"),
        ("droplets", "polydispersity", -0.1, "[0, 0.3]"),
        ("driving", "rate", 0.0, "> 0"),
        ("driving", "rate", -1e-3, "> 0"),
        ("driving", "stiffness", 0.0, "> 0"),
        ("driving", "mode", "gravity", "compliance, fixed"),
        ("driving", "g", -0.1, ">= 0"),
        ("hopper", "exit_width", 0.0, "> 0"),
        ("hopper", "exit_width", "wide", "number"),
        ("hopper", "angle_deg", 90.0, "(0, 90)"),
        ("hopper", "wall_force", "quadratic", "linear, inverse"),
        ("integrator", "dt", 0.0, "> 0"),
        ("integrator", "dt", -0.1, "> 0"),
        ("integrator", "method", "rk3", "rk4, rk2, euler"),
        ("integrator", "tol", 0.0, "[1e-14, 1e-2]"),
        ("run", "exits", 0, ">= 1"),
        ("run", "replace", "yes", "true or false"),
        ("run", "snapshot_times", [-1.0], "times >= 0"),
        ("clog", "v_max", 0.0, "> 0"),
    ],
)
def test_bad_value_names_key_value_and_range(section, key, value, needle):
    with pytest.raises(ConfigError) as err:
        load_params({section: {key: value}})
    msg = str(err.value)
    assert f"{section}.{key}" in msg and repr(value) in msg and needle in msg


def test_unknown_key_and_section_are_refused():
    with pytest.raises(ConfigError, match=r"driving\.rte: unknown key"):
        load_params({"driving": {"rte": 1e-3}})
    with pytest.raises(ConfigError, match="gravity: unknown section"):
        load_params({"gravity": {}})


def test_all_problems_in_one_message():
    with pytest.raises(ConfigError) as err:
        load_params({"droplets": {"n": 0}, "integrator": {"dt": -1.0}})
    assert "droplets.n" in str(err.value) and "integrator.dt" in str(err.value)


def test_cross_checks():
    with pytest.raises(ConfigError, match="channel_width"):
        load_params({"hopper": {"exit_width": 30.0}})
    with pytest.raises(ConfigError, match="never stop"):
        load_params({"run": {"exits": float("inf")}})
    with pytest.raises(ConfigError, match="fixed only"):
        load_params({"run": {"clogs": 3}})


def test_yaml_round_trip_and_overrides(tmp_path):
    f = tmp_path / "c.yaml"
    f.write_text("driving: {mode: fixed, g: 0.02}\nrun: {max_time: .inf}\n")
    p = load_params(f, {"droplets.n": 50})
    assert p.driving.g == 0.02 and p.droplets.n == 50
    q = load_params(yaml.safe_load(p.to_yaml()))
    assert q == p and q.digest() == p.digest()


def test_missing_file_and_bad_yaml(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        load_params(tmp_path / "nope.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("droplets: {n: [\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_params(bad)
