"""Checkpoint faults (checkpoint.py, output.py): unreadable checkpoints, full disks, file modes, signals."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from conftest import SMALL, assert_same_data, params

from hopperflow import checkpoint as ckpt
from hopperflow.errors import OutputError
from hopperflow.output import atomic_file, file_mode
from hopperflow.run import make_run, simulate

RUN = {**SMALL, "driving": {"mode": "compliance", "rate": 1e-2, "stiffness": 1e-3},
       "run": {"exits": 15, "transient_exits": 5, "checkpoint_every_s": 0.0}}


@pytest.fixture(scope="module")
def reference(small_packing, tmp_path_factory):
    out = tmp_path_factory.mktemp("ref") / "run.nc"
    simulate(params(RUN), out, packing=small_packing)
    return out


@pytest.mark.parametrize("damage", [b"", b"not a pickle at all", None])
def test_an_unreadable_checkpoint_is_set_aside_and_the_run_starts_afresh(small_packing, reference, tmp_path,
                                                                         damage, capsys):
    out = tmp_path / "run.nc"
    ck = ckpt.checkpoint_path(out)
    if damage is None:  # a truncated real checkpoint
        run = make_run(params(RUN), small_packing)
        run.e.advance(200)
        ckpt.save(run, ck, "anything")
        damage = ck.read_bytes()[: ck.stat().st_size // 2]
    ck.write_bytes(damage)
    simulate(params(RUN), out, packing=small_packing)
    assert "cannot be read" in capsys.readouterr().err
    assert (tmp_path / "run.nc.ckpt.corrupt").read_bytes() == damage  # kept as it was, never overwritten
    assert not ck.exists()
    assert_same_data(reference, out)


def test_a_second_unreadable_checkpoint_does_not_overwrite_the_first(tmp_path):
    ck = tmp_path / "run.nc.ckpt"
    for k, junk in enumerate((b"one", b"two")):
        ck.write_bytes(junk)
        assert ckpt.load(ck, "key") is None
    assert (tmp_path / "run.nc.ckpt.corrupt").read_bytes() == b"one"
    assert (tmp_path / "run.nc.ckpt.corrupt-1").read_bytes() == b"two"


def test_files_are_written_with_the_umask_mode(small_packing, tmp_path):
    old = os.umask(0o022)
    try:
        assert file_mode() == 0o644
        out = tmp_path / "run.nc"
        simulate(params(RUN, run__exits=3), out, packing=small_packing)
        assert out.stat().st_mode & 0o777 == 0o644
        os.umask(0o077)
        with atomic_file(tmp_path / "x.bin") as tmp:
            Path(tmp).write_bytes(b"x")
        assert (tmp_path / "x.bin").stat().st_mode & 0o777 == 0o600
    finally:
        os.umask(old)


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "run.nc.ckpt"
    target.write_bytes(b"last good")
    with pytest.raises(OutputError, match="cannot write checkpoint"), atomic_file(target, "checkpoint"):
        raise OSError(28, "No space left on device")
    assert target.read_bytes() == b"last good"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.nc.ckpt"]


@pytest.fixture
def tiny_disk(tmp_path):
    """A 64 kB tmpfs (needs root; skipped elsewhere)."""
    mnt = tmp_path / "disk"
    mnt.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(mnt)], capture_output=True).returncode:
        pytest.skip("cannot mount a tmpfs here")
    yield mnt
    subprocess.run(["umount", "-l", str(mnt)], check=True)  # lazy: HDF5 may still hold the failed file open


def test_a_full_disk_gives_one_line_and_leaves_no_partial_file(small_packing, tiny_disk):
    filler = tiny_disk / "filler"
    filler.write_bytes(b"\0" * (60 * 1024))
    out = tiny_disk / "run.nc"
    with pytest.raises(OutputError) as err:
        simulate(params(RUN, run__exits=40, run__checkpoint_every_s=1e9), out, packing=small_packing)
    assert "cannot write" in str(err.value) and "\n" not in str(err.value)
    assert sorted(p.name for p in tiny_disk.iterdir()) == ["filler"]


@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_a_signal_writes_a_checkpoint_and_the_same_command_resumes_bit_for_bit(small_packing, tmp_path, sig, code):
    """Ctrl-C or SIGTERM (scancel, a time limit) to a real `hopperflow simulate`: one line, exit 128 + signal,
    a checkpoint; the same command then finishes with the file an uninterrupted run writes."""
    cfg = tmp_path / "c.yaml"
    cfg.write_text(yaml.safe_dump(params(RUN, run__exits=60, run__transient_exits=10).as_dict()))

    def command(out):
        return [sys.executable, "-m", "hopperflow", "simulate", str(cfg), "-o", str(out), "--packing",
                str(small_packing), "--quiet"]

    ref, out = tmp_path / "ref.nc", tmp_path / "run.nc"
    assert subprocess.run(command(ref), capture_output=True, timeout=300).returncode == 0
    proc = subprocess.Popen(command(out), stderr=subprocess.PIPE, text=True)
    ck = ckpt.checkpoint_path(out)
    deadline = time.time() + 120
    while time.time() < deadline and not ck.exists() and proc.poll() is None:
        time.sleep(0.02)
    proc.send_signal(sig)
    err = proc.communicate(timeout=120)[1]
    assert proc.returncode == code, err
    lines = [ln for ln in err.splitlines() if not ln.startswith("hopperflow: warning:")]  # the test packing's
    assert len(lines) == 1 and "Traceback" not in err and "checkpoint written" in lines[0]
    assert ck.exists() and not out.exists()
    resumed = subprocess.run(command(out), capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0 and f"resuming from checkpoint {ck} at t = " in resumed.stderr
    assert not ck.exists()
    assert_same_data(ref, out)
