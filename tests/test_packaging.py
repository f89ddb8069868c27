"""Environment files agree with pyproject.toml; the CLI is installed."""

import re
import subprocess
import sys
import tomllib
from pathlib import Path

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
    assert _names(d for d in wf["dependencies"] if isinstance(d, str)) - {"python", "pip"} == _names(proj["dependencies"])


def test_cli_help_lists_the_commands():
    out = subprocess.run([sys.executable, "-m", "hopperflow", "--help"], capture_output=True, text=True, check=True)
    for cmd in ("simulate", "pack", "validate", "summarize", "figure", "estimate-cost"):
        assert cmd in out.stdout
