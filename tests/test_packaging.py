"""Environment files agree with pyproject.toml; the CLI is installed and each command documents its options."""

import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]


def _names(specs):
    return {re.split(r"[<>=!~ \[]", s, maxsplit=1)[0].strip().lower().replace("_", "-") for s in specs}


def test_environment_yml_lists_the_pyproject_dependencies():
    proj = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    want = _names(proj["dependencies"]) | _names(sum(proj["optional-dependencies"].values(), []))
    env = yaml.safe_load((ROOT / "environment.yml").read_text())
    have = _names(d for d in env["dependencies"] if isinstance(d, str)) - {"python", "pip"}
    assert have == want
    wf = yaml.safe_load((ROOT / "workflow/envs/hopperflow.yaml").read_text())
    wf_names = _names(d for d in wf["dependencies"] if isinstance(d, str)) - {"python", "pip"}
    assert wf_names == _names(proj["dependencies"])


# every subcommand and options its own --help must describe
OPTIONS = {
    "simulate": ["--output", "--packing", "--set", "--quiet"],
    "pack": ["--output", "--set", "--quiet"],
    "validate": ["--set"],
    "summarize": ["--output", "--rate", "--stiffness", "--bootstrap"],
    "figure": ["--output"],
    "show": ["--output", "--snapshot"],
    "estimate-cost": ["--benchmarks", "--runs", "--viscous-factor"],
    "fit": ["--bootstrap", "--gof", "--max-candidates", "--seed"],
    "export": ["--output", "--tracks", "--id"],
    "study": ["--output", "--csv", "--config", "--scene", "--seed", "--candidate", "--packing", "--windows",
              "--results", "--benchmarks"],
    "table": ["--output", "--config", "--command"],
    "claims": ["--output", "--markdown", "--figure", "--command"],
    "observables": ["--p-clog", "--output", "--command"],
}


def _help(*args) -> str:
    return subprocess.run([sys.executable, "-m", "hopperflow", *args, "--help"], capture_output=True, text=True,
                          check=True).stdout


def test_cli_help_lists_every_command_and_the_global_options():
    out = _help()
    listed = re.findall(r"^    (\S+)\s{2,}\S", out, re.M)
    assert listed == list(OPTIONS)
    assert "--version" in out and "--debug" in out


def test_version_is_the_package_version():
    from hopperflow import __version__

    out = subprocess.run([sys.executable, "-m", "hopperflow", "--version"], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == f"hopperflow {__version__}"


@pytest.mark.parametrize("command", OPTIONS)
def test_each_command_help_describes_its_options_in_plain_text(command):
    out = _help(command)
    assert out.startswith(f"usage: hopperflow {command}")
    for option in OPTIONS[command]:
        assert option in out, (command, option)
    assert "``" not in out and ":func:" not in out and not re.search(r"^\s*\.\. \w", out, re.M)  # no reST markup
