"""Killing a sweep part-way (SIGKILL of the main process) loses no finished point; the re-run computes only
the unfinished ones."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from manifest_helpers import read_manifest

from pipeline.store import ArtifactStore

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
PITCHES = "[0,1,2,3,4,5,6,7,8,9,10,11]"


def _start(outputs: Path, sleep: str) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(REPO), str(HERE)]), "STANDIN_SLEEP": sleep}
    # SIGINT as at a terminal (a child of a background job would inherit it ignored)
    return subprocess.Popen([sys.executable, str(HERE / "pipeline_standin.py"), "+study=smoke",
                             "cluster=sync", f"paths.root={outputs}", f"sweep.pitch_deg={PITCHES}",
                             "sweep.response_pitch_deg=[]", "sweep.flutter_modes=[]"],
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


def _finished_equilibria(cache: Path) -> set[str]:
    return {p.stem for p in (cache / "equilibrium").glob("*.h5")} if (cache / "equilibrium").exists() else set()


def _started_part_way(outputs: Path, n_finished: int) -> subprocess.Popen:
    """A slow stand-in sweep, returned once n_finished of its 12 equilibria are in the cache."""
    proc = _start(outputs, sleep="0.4")
    deadline = time.monotonic() + 120
    while len(_finished_equilibria(outputs / "cache")) < n_finished:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "the sweep did not start"
        time.sleep(0.05)
    return proc


def test_sigkill_mid_sweep_then_resume(tmp_path):
    outputs = tmp_path / "outputs"
    cache = outputs / "cache"
    proc = _started_part_way(outputs, 3)
    proc.send_signal(signal.SIGKILL)
    proc.wait(30)
    assert proc.returncode == -signal.SIGKILL

    store = ArtifactStore(cache)
    survivors = {stage.name: {p.stem for p in stage.glob("*.h5")} for stage in cache.iterdir() if stage.is_dir()}
    n_before = sum(len(v) for v in survivors.values())
    assert 3 <= len(survivors["equilibrium"]) < 12  # killed part-way
    for stage, keys in survivors.items():
        for key in keys:
            assert store.probe(stage, key) == ("ok", ""), (stage, key)  # every file on disk is complete
    assert not (outputs / "studies" / "smoke" / "manifest.json").exists()

    resumed = _start(outputs, sleep="0")
    out, err = resumed.communicate(timeout=300)
    assert resumed.returncode == 0, err
    manifest = read_manifest(outputs, "smoke")
    for entry in manifest["stages"]:
        if entry["stage"] == "report":
            continue
        was_there = entry["key"] in survivors.get(entry["stage"], set())
        assert entry["status"] == ("cached" if was_there else "computed"), entry
    n_tasks = len(manifest["stages"]) - 1
    assert manifest["n_cached"] == n_before and n_tasks == 36  # 12 x (equilibrium, linearize, eigen)
    assert not list(cache.glob("*/.*.tmp"))  # the killed writer's temporary file was cleaned up


def test_two_runs_computing_the_same_keys_at_once_leave_valid_artifacts(tmp_path):
    outputs = tmp_path / "outputs"
    runs = [_start(outputs, sleep="0.05") for _ in range(2)]
    for run in runs:
        out, err = run.communicate(timeout=300)
        assert run.returncode == 0, err
    store = ArtifactStore(outputs / "cache")
    files = list((outputs / "cache").glob("*/*.h5"))
    assert len(files) == 36
    for path in files:
        assert store.probe(path.parent.name, path.stem) == ("ok", "")
    assert not list((outputs / "cache").glob("*/.*.tmp"))
    manifest = read_manifest(outputs, "smoke")
    assert {e["status"] for e in manifest["stages"]} <= {"computed", "cached"}


def test_ctrl_c_stops_with_one_line_exit_130_and_keeps_what_finished(tmp_path):
    """Ctrl-C (SIGINT) mid-sweep: no traceback, one line saying what is kept and how to resume, status 130
    (pipeline.app.run_interruptible, which `python -m pipeline` and the stand-in runner both go through);
    every artifact on disk is complete and no tables are written."""
    outputs = tmp_path / "outputs"
    cache = outputs / "cache"
    proc = _started_part_way(outputs, 2)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "Traceback" not in err
    lines = [line for line in err.splitlines() if line.strip()]
    assert lines[-1].startswith("interrupted: study smoke stopped;") and "resumes" in lines[-1], err
    store = ArtifactStore(cache)
    finished = _finished_equilibria(cache)
    assert 2 <= len(finished) < 12
    for key in finished:
        assert store.probe("equilibrium", key) == ("ok", "")
    assert not (outputs / "studies" / "smoke" / "eigenvalues.csv").exists()
