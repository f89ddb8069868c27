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


def _kernels():
    """Every numba dispatcher of the package, by module."""
    import importlib
    import pkgutil

    from numba.core.registry import CPUDispatcher

    out = {}
    for info in pkgutil.walk_packages(hopperflow.__path__, "hopperflow."):
        if info.name.endswith("__main__"):  # runs the command line when imported
            continue
        mod = importlib.import_module(info.name)
        for name, obj in vars(mod).items():
            if isinstance(obj, CPUDispatcher) and obj.py_func.__module__ == info.name:
                out[f"{info.name}.{name}"] = obj
    return out


def test_callees_of_fast_math_kernels_set_their_own_flags():
    """Numba compiles a callee with its caller's fastmath unless the callee sets it, and keeps the first
    compilation (in the process and in the on-disk cache): a callee without its own flags would round
    differently depending on which kernel compiled first.  Measured before the fix: 4883 of 20000 wall
    forces differed in the last bit between the two compile orders, and a packing by 7e-13."""
    kernels = _kernels()
    by_func = {k.py_func: k for k in kernels.values()}
    checked = 0
    for name, k in kernels.items():
        flags = k.targetoptions.get("fastmath")
        if not flags:
            continue
        g = k.py_func.__globals__
        for callee in (g[c] for c in k.py_func.__code__.co_names if c in g):
            if getattr(callee, "py_func", None) in by_func and not callee.targetoptions.get("inline") == "always":
                assert callee.targetoptions.get("fastmath") == flags, (name, callee.py_func.__name__)
                checked += 1
    assert checked >= 1  # wall_force, from the contact kernel
