"""Checks before any work (preflight.py): output places, input files, sizes."""

import os

import pytest
from conftest import SMALL, params

from hopperflow import preflight
from hopperflow.errors import ConfigError


def test_an_existing_directory_is_not_an_output_file(tmp_path):
    with pytest.raises(ConfigError, match="is a directory"):
        preflight.output_path(tmp_path)


def test_a_file_as_parent_folder_is_refused(tmp_path):
    f = tmp_path / "c.yaml"
    f.write_text("a: 1\n")
    with pytest.raises(ConfigError, match="is a file, not a folder"):
        preflight.output_path(f / "run.nc")


def test_an_unwritable_place_is_refused():
    with pytest.raises(ConfigError, match="cannot write in /proc"):
        preflight.output_path("/proc/run.nc")


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes through permission bits")
def test_a_read_only_folder_is_refused(tmp_path):
    tmp_path.chmod(0o500)
    try:
        with pytest.raises(ConfigError, match="cannot write"):
            preflight.output_path(tmp_path / "run.nc")
    finally:
        tmp_path.chmod(0o700)


def test_a_missing_parent_is_created_and_nothing_is_left_in_it(tmp_path):
    out = preflight.output_path(tmp_path / "a" / "b" / "run.nc")
    assert out.parent.is_dir() and not any(out.parent.iterdir())


def test_input_files_must_be_the_right_kind(tmp_path, small_packing):
    y = tmp_path / "c.yaml"
    y.write_text("driving: {rate: 1e-3}\n")
    with pytest.raises(ConfigError, match="does not exist"):
        preflight.input_file(tmp_path / "none.nc", "packing")
    with pytest.raises(ConfigError, match="is not a NetCDF file"):
        preflight.input_file(y, "packing")
    with pytest.raises(ConfigError, match="is not a file"):
        preflight.input_file(tmp_path, "packing")
    with pytest.raises(ConfigError, match="is a packing file, not a run file"):
        preflight.input_file(small_packing, "run")
    assert preflight.input_file(small_packing, "packing") == small_packing


def test_a_system_too_large_for_this_machine_is_refused_before_any_work():
    p = params(SMALL, droplets__n=10_000_000)
    with pytest.raises(ConfigError, match=r"droplets.n = 10000000: needs about .* GiB, more than this machine"):
        preflight.size_check(p, memory=24 * 2**30)


def test_a_system_slow_to_start_is_warned_about():
    assert preflight.size_check(params(SMALL)) == []
    (w,) = preflight.size_check(params(SMALL, droplets__n=1_000_000), memory=2**40)
    assert "droplets.n = 1000000" in w and "hours" in w
