"""Reading YAML as users write it (yamlio.py): numbers, repeated keys, empty files."""

import math

import pytest

from hopperflow import yamlio
from hopperflow.errors import ConfigError
from hopperflow.params import load_params, parse_override


@pytest.mark.parametrize("text, value", [
    ("1e-2", 0.01), ("5.53e5", 5.53e5), ("1E3", 1000.0), ("-2.5e-3", -2.5e-3), ("+1e+4", 1e4),
    ("1.0e-3", 1e-3), (".5", 0.5), ("1.", 1.0), (".inf", math.inf), ("-.inf", -math.inf), ("1_000.5", 1000.5),
])
def test_numbers_as_users_write_them_are_floats(text, value):
    assert yamlio.loads(f"a: {text}")["a"] == value


@pytest.mark.parametrize("text", ["12e", "e5", "1e", "'1e-2'", "abc", "1e-2x"])
def test_what_is_not_a_number_stays_a_string(text):
    assert isinstance(yamlio.loads(f"a: {text}")["a"], str)


def test_integers_stay_integers():
    assert yamlio.loads("a: 10\nb: 0x1f") == {"a": 10, "b": 31}


def test_nan_is_read_but_refused_by_the_config_check():
    assert math.isnan(yamlio.loads("a: .nan")["a"])
    with pytest.raises(ConfigError, match="driving.rate"):
        load_params({"driving": {"rate": yamlio.loads("r: .nan")["r"]}})


def test_a_repeated_key_is_refused_with_both_lines():
    with pytest.raises(ConfigError, match=r"line 3 .*'rate' appears twice \(first on line 2\)"):
        yamlio.loads("driving:\n  rate: 1e-3\n  rate: 1e-2\n", "c.yaml")


def test_a_repeated_section_is_refused():
    with pytest.raises(ConfigError, match="'driving' appears twice"):
        yamlio.loads("driving: {rate: 1e-3}\nhopper: {}\ndriving: {rate: 1e-2}\n")


def test_the_shared_safe_loader_is_left_as_pyyaml_has_it():
    import yaml

    assert yaml.safe_load("a: 1e-2") == {"a": "1e-2"}  # our resolver is our loader's only


def test_config_files_read_numbers_and_refuse_empty_or_missing_files(tmp_path):
    c = tmp_path / "c.yaml"
    c.write_text("driving: {rate: 1e-2}\nrun: {max_time: 5.53e5}\n")
    p = load_params(c)
    assert p.driving.rate == 0.01 and p.run.max_time == 5.53e5
    e = tmp_path / "empty.yaml"
    e.write_text("# nothing but a comment\n")
    with pytest.raises(ConfigError, match="is empty"):
        load_params(e)
    with pytest.raises(ConfigError, match="does not exist"):
        load_params(tmp_path / "missing.yaml")
    with pytest.raises(ConfigError, match="is a directory"):
        load_params(tmp_path)


def test_overrides_read_numbers_as_yaml_1_2():
    assert parse_override("driving.rate=1e-2") == ("driving.rate", 0.01)
    assert parse_override("run.max_time=.inf") == ("run.max_time", math.inf)
    assert load_params(None, dict([parse_override("driving.rate=1e-2")])).driving.rate == 0.01


@pytest.mark.parametrize("key", ["droplets.radius_mean", "hopper.channel_width", "packing.max_time", "run.sample_dt",
                                 "driving.g", "driving.rate", "driving.stiffness", "integrator.dt"])
def test_infinity_is_refused_where_it_has_no_meaning(key):
    with pytest.raises(ConfigError, match=f"{key} = inf: must be finite"):
        load_params(None, {key: math.inf})


def test_the_stop_rules_keep_infinity():
    p = load_params(None, {"run.max_time": math.inf, "run.clogs": math.inf, "run.exits": 100})
    assert p.run.max_time == math.inf and p.run.clogs == math.inf
