"""cluster=slurm without a SLURM installation: ``sbatch`` and ``scancel`` stand-ins on PATH run each job script
dask-jobqueue submits on this machine, as a compute node would, so the study goes through the real
SLURMCluster, the real job scripts and their dask workers.  The workers must run as the local ones do: BLAS
at one thread, and without dask's ``MALLOC_TRIM_THRESHOLD_=65536`` (1.3-2.2x the 3-D stages' wall time,
benchmarks/worker_malloc_trim.py)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys

import pytest
from conftest import HERE, REPO
from manifest_helpers import statuses
from pipeline_standin import REGISTRY

from pipeline.cluster import BLAS_ENV_VARS, WORKER_CONFIG_ENV, make_executor, slurm_options
from pipeline.run import run_study

# sbatch FILE: copy the script (dask-jobqueue deletes it once submitted), run it in its own process group
# with the caller's environment, as SLURM does by default, and print the job id (here the group's id)
FAKE_SBATCH = """#!/usr/bin/env bash
set -euo pipefail
script=$(mktemp --suffix=.sh "$FAKE_SLURM_DIR/job_XXXXXX")       # dask-jobqueue submits jobs concurrently
cp "$1" "$script"
setsid bash "$script" > "$script.log" 2>&1 < /dev/null &
echo "$!" >> "$FAKE_SLURM_DIR/pids"
echo "Submitted batch job $!"
"""
FAKE_SCANCEL = """#!/usr/bin/env bash
for id in "$@"; do kill -TERM -- "-$id" 2>/dev/null || true; done
"""


@pytest.fixture
def fake_slurm(tmp_path, monkeypatch):
    pytest.importorskip("dask_jobqueue")
    bin_dir, jobs = tmp_path / "bin", tmp_path / "jobs"
    bin_dir.mkdir()
    jobs.mkdir()
    for name, text in (("sbatch", FAKE_SBATCH), ("scancel", FAKE_SCANCEL)):
        (bin_dir / name).write_text(text)
        (bin_dir / name).chmod(0o755)
    monkeypatch.setenv("PATH", f"{bin_dir}{os.pathsep}{os.environ['PATH']}")
    monkeypatch.setenv("FAKE_SLURM_DIR", str(jobs))
    # the stand-in stages live beside this file; a compute node's worker imports them from PYTHONPATH
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(HERE), str(REPO), os.environ.get("PYTHONPATH", "")]))
    # whatever the job's workers see of these comes from its own script, not from this process
    for name in (*BLAS_ENV_VARS, "MALLOC_TRIM_THRESHOLD_", WORKER_CONFIG_ENV[0]):
        monkeypatch.delenv(name, raising=False)
    yield jobs
    pids = (jobs / "pids").read_text().split() if (jobs / "pids").exists() else []
    for pid in pids:                        # nothing outlives the test, whatever it did
        try:
            os.killpg(int(pid), signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass


def _worker_env():
    import threadpoolctl

    blas = {info["internal_api"]: info["num_threads"] for info in threadpoolctl.threadpool_info()
            if info["user_api"] == "blas"}
    return {"MALLOC_TRIM_THRESHOLD_": os.environ.get("MALLOC_TRIM_THRESHOLD_"),
            "OPENBLAS_NUM_THREADS": os.environ.get("OPENBLAS_NUM_THREADS"), "blas_threads": set(blas.values())}


def test_slurm_jobs_run_the_study_with_one_blas_thread_and_without_dask_malloc_trim(compose, fake_slurm):
    cfg = compose("+study=smoke", "cluster=slurm", "cluster.n_workers=2", "cluster.jobqueue.memory=1GB",
                  "sweep.pitch_deg=[0,4,8]", "sweep.flutter_modes=[]")
    executor = make_executor(cfg.cluster)
    try:
        executor.client.wait_for_workers(2, timeout=120)
        env = executor.client.run(_worker_env)
        assert len(env) == 2
        for worker in env.values():
            assert worker == {"MALLOC_TRIM_THRESHOLD_": None, "OPENBLAS_NUM_THREADS": "1", "blas_threads": {1}}
        manifest = run_study(cfg, registry=REGISTRY, executor=executor)
    finally:
        executor.close()
    assert set(statuses(manifest)["eigen"]) == {"computed"} and len(statuses(manifest)["eigen"]) == 3
    scripts = sorted(fake_slurm.glob("job_*.sh"))
    assert len(scripts) == 2                                      # one job per worker, through sbatch
    text = scripts[0].read_text()
    assert "#SBATCH -p normal" in text and "--nthreads 1" in text  # conf/cluster/slurm.yaml's queue, 1 thread


def test_slurm_options_put_the_worker_environment_before_the_site_prologue(compose):
    cfg = compose("cluster=slurm", "cluster.blas_threads=2", "cluster.jobqueue.queue=short",
                  "+cluster.jobqueue.job_script_prologue=[module load python]")
    options = slurm_options(cfg.cluster)
    name, value = WORKER_CONFIG_ENV
    assert options["job_script_prologue"] == ([f"export {v}=2" for v in BLAS_ENV_VARS]
                                              + [f'export {name}="{value}"', "module load python"])
    assert options["queue"] == "short" and options["cores"] == 1 and options["walltime"] == "01:00:00"
    bare = slurm_options(compose("cluster=slurm").cluster)["job_script_prologue"]
    assert bare[:len(BLAS_ENV_VARS)] == [f"export {v}=1" for v in BLAS_ENV_VARS] and len(bare) == 6


@pytest.mark.parametrize("exported", [True, False])
def test_the_exported_dask_config_drops_malloc_trim_from_what_the_nanny_sets(exported):
    """The mechanism on its own: in a fresh shell, the job script's export line makes the nanny's pre-spawn
    environment lack MALLOC_TRIM_THRESHOLD_; without it dask's default 65536 is set."""
    name, value = WORKER_CONFIG_ENV
    export = f'export {name}="{value}"; ' if exported else f"unset {name}; "
    probe = ("from distributed.nanny import _get_env_variables; "
             "print(_get_env_variables('distributed.nanny.pre-spawn-environ').get('MALLOC_TRIM_THRESHOLD_'))")
    env = {k: v for k, v in os.environ.items() if k != "MALLOC_TRIM_THRESHOLD_"}
    out = subprocess.run(["bash", "-c", f"{export}{sys.executable} -c \"{probe}\""], env=env, check=True,
                         capture_output=True, text=True).stdout.strip()
    assert out == ("None" if exported else "65536")
