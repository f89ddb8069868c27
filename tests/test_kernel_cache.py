"""The numba cache folder is keyed by the package's sources (kernel_cache.py)."""

import os
import subprocess
import sys

import hopperflow
from hopperflow import kernel_cache


def test_cache_key_changes_with_any_source_file(tmp_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "a.py").write_text("x = 1\n")
    (tmp_path / "sub" / "b.py").write_text("y = 2\n")
    k0 = kernel_cache.source_digest(tmp_path)
    assert kernel_cache.source_digest(tmp_path) == k0  # stable
    (tmp_path / "sub" / "b.py").write_text("y = 3\n")  # a callee elsewhere changes
    k1 = kernel_cache.source_digest(tmp_path)
    (tmp_path / "c.py").write_text("")  # a new module
    assert len({k0, k1, kernel_cache.source_digest(tmp_path)}) == 3


def test_package_import_points_numba_at_the_keyed_folder(tmp_path):
    from pathlib import Path

    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["XDG_CACHE_HOME"] = str(tmp_path)
    code = "import hopperflow, numba.core.config as c, os; print(c.CACHE_DIR); print(os.environ['NUMBA_CACHE_DIR'])"
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    want = str(tmp_path / "hopperflow" / "numba" / kernel_cache.source_digest(Path(hopperflow.__file__).parent))
    assert out.stdout.split() == [want, want]
    # a folder the user chose is kept
    env["NUMBA_CACHE_DIR"] = str(tmp_path / "mine")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert out.stdout.split() == [str(tmp_path / "mine")] * 2
