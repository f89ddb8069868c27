"""A real single-node SLURM: the smoke workflow through the executor plugin, and scancel + resume.

Needs the cluster from workflow/cluster/start_slurm.sh (.ci/run starts it);
skipped when no SLURM controller answers.
"""

import shutil
import subprocess
import sys
import time

import pytest
import yaml
from conftest import ROOT, assert_same_data, copy_workflow


def _slurm_up() -> bool:
    if not shutil.which("sinfo"):
        return False
    out = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True)
    return out.returncode == 0 and any(s in out.stdout for s in ("idle", "mix", "alloc"))


pytestmark = [pytest.mark.slurm,
              pytest.mark.skipif(not _slurm_up(), reason="no SLURM cluster (workflow/cluster/start_slurm.sh)")]


def _snakemake(cwd, *args):
    out = subprocess.run([sys.executable, "-m", "snakemake", *args], cwd=cwd, capture_output=True, text=True,
                         timeout=1200)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    return out


def test_smoke_workflow_on_slurm_matches_a_local_run(tmp_path):
    (tmp_path / "slurm").mkdir()
    (tmp_path / "local").mkdir()
    sl, lo = copy_workflow(tmp_path / "slurm"), copy_workflow(tmp_path / "local")
    out = _snakemake(sl, "--workflow-profile", "workflow/profiles/slurm", "--configfile", "config/smoke.yaml")
    assert "submitted with SLURM jobid" in out.stdout + out.stderr
    _snakemake(lo, "--cores", "2", "--configfile", "config/smoke.yaml")
    runs = sorted(p.relative_to(lo / "results/smoke/runs") for p in (lo / "results/smoke/runs").rglob("*.nc"))
    assert len(runs) >= 10
    for r in runs:
        assert_same_data(sl / "results/smoke/runs" / r, lo / "results/smoke/runs" / r)
    for f in ("alpha", "gravity", "simpdf"):
        assert (sl / f"figures/smoke/{f}.png").exists()


def test_scancel_mid_run_then_resubmit_resumes_to_the_same_file(tmp_path):
    cfg = yaml.safe_load((ROOT / "config/smoke.yaml").read_text())["engine"]
    cfg["driving"] = {"mode": "compliance", "rate": 1e-2, "stiffness": 1e-3}
    cfg["run"].update({"exits": 120, "transient_exits": 10, "checkpoint_every_s": 0.0})
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(cfg))
    hf = shutil.which("hopperflow")
    ref = tmp_path / "ref.nc"
    subprocess.run([hf, "simulate", str(tmp_path / "c.yaml"), "-o", str(ref), "--quiet"], check=True, timeout=600)
    out = tmp_path / "run.nc"
    cmd = f"{hf} simulate {tmp_path / 'c.yaml'} -o {out} --quiet"

    def submit():
        r = subprocess.run(["sbatch", "--parsable", "-o", str(tmp_path / "slurm-%j.out"), "--wrap", cmd],
                           capture_output=True, text=True, check=True)
        return r.stdout.strip().split(";")[0]

    def state(job):
        r = subprocess.run(["squeue", "-h", "-j", job, "-o", "%T"], capture_output=True, text=True)
        return r.stdout.strip()

    job = submit()
    ck = tmp_path / "run.nc.ckpt"
    deadline = time.time() + 300
    while time.time() < deadline and not ck.exists():
        time.sleep(0.2)
    time.sleep(1.0)
    assert ck.exists() and state(job) == "RUNNING"
    subprocess.run(["scancel", job], check=True)
    while state(job):
        time.sleep(0.2)
    assert ck.exists() and not out.exists()
    job = submit()
    deadline = time.time() + 600
    while state(job) and time.time() < deadline:
        time.sleep(0.5)
    assert out.exists() and not ck.exists()
    assert_same_data(ref, out)
