"""The package's shape: import layers (pyproject's import-linter contracts), module and function sizes."""

import ast
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "hopperflow"
MAX_MODULE_LINES = 600
MAX_FUNCTION_LINES = 100


def _lint_imports(src_dir: Path) -> subprocess.CompletedProcess:
    """lint-imports with pyproject's contracts on the package found in ``src_dir``."""
    env = {**os.environ, "PYTHONPATH": str(src_dir)}
    lint = shutil.which("lint-imports") or str(Path(sys.executable).with_name("lint-imports"))
    return subprocess.run([lint, str(ROOT / "pyproject.toml"), "--no-cache", "--no-logo"], cwd=ROOT, env=env,
                          capture_output=True, text=True)


def test_import_contracts_are_kept():
    res = _lint_imports(ROOT / "src")
    assert res.returncode == 0, res.stdout + res.stderr
    assert "0 broken" in res.stdout or "broken" not in res.stdout


@pytest.mark.parametrize("module, line", [
    ("figures/alpha.py", "from ..engine import Engine  # noqa: F401"),
    ("analysis/intervals.py", "from ..run import simulate  # noqa: F401"),
    ("params.py", "from .run import simulate  # noqa: F401"),
])
def test_an_import_against_the_layers_is_caught(tmp_path, module, line):
    """The contracts are not vacuous: a copy of the package with one such import breaks them."""
    copy = tmp_path / "hopperflow"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    target = copy / module
    target.write_text(target.read_text() + "\n" + line + "\n")
    res = _lint_imports(tmp_path)
    assert res.returncode != 0
    assert "BROKEN" in res.stdout


def _sources():
    return sorted(PACKAGE.rglob("*.py"))


@pytest.mark.parametrize("path", _sources(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_modules_and_functions_stay_small(path):
    src = path.read_text()
    assert src.count("\n") <= MAX_MODULE_LINES, f"{path.name}: over {MAX_MODULE_LINES} lines"
    for node in ast.walk(ast.parse(src)):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            length = node.end_lineno - node.lineno + 1
            assert length <= MAX_FUNCTION_LINES, f"{path.name}:{node.lineno} {node.name} is {length} lines"


def test_run_module_holds_only_the_rules_of_a_run():
    assert (PACKAGE / "run.py").read_text().count("\n") < 400
