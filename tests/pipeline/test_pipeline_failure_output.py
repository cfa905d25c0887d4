"""A failing study prints one error line on the console; its traceback goes to the run's log file only."""

from __future__ import annotations

import logging

import pytest
from hydra import compose, initialize_config_dir

from pipeline import app, run


class _StageBug(RuntimeError):
    pass


def _raw_config(tmp_path):
    app.register_schema()
    with initialize_config_dir(config_dir=app.CONFIG_DIR, version_base="1.3", job_name="pipeline"):
        return compose(config_name="config", overrides=["+study=smoke", f"paths.root={tmp_path / 'outputs'}"])


def _failing_run_study(config):
    try:
        raise _StageBug("deep cause at line 42")
    except _StageBug as exc:
        raise RuntimeError("linearize at pitch_deg=4.0: deep cause at line 42") from exc


def test_failed_study_prints_one_line_and_logs_the_traceback_to_the_file(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(run, "run_study", _failing_run_study)
    monkeypatch.delenv("PIPELINE_DEBUG", raising=False)
    log_file = tmp_path / "pipeline.log"
    handler = logging.FileHandler(log_file)
    logging.getLogger().addHandler(handler)
    try:
        with pytest.raises(SystemExit) as stop:
            app._job(_raw_config(tmp_path))
    finally:
        logging.getLogger().removeHandler(handler)
        handler.close()
    assert stop.value.code == app.EXIT_FAILED
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert err[0].startswith("error: study smoke failed: linearize at pitch_deg=4.0")
    assert f"traceback in {log_file}" in err[0]
    text = log_file.read_text()
    assert "Traceback (most recent call last)" in text and "_StageBug: deep cause at line 42" in text


def test_without_a_log_file_the_message_says_how_to_get_the_traceback(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(run, "run_study", _failing_run_study)
    monkeypatch.delenv("PIPELINE_DEBUG", raising=False)
    with pytest.raises(SystemExit):
        app._job(_raw_config(tmp_path))
    err = capsys.readouterr().err
    assert "PIPELINE_DEBUG=1 for the traceback" in err and "Traceback" not in err


def test_pipeline_debug_raises_the_original_error(tmp_path, monkeypatch):
    monkeypatch.setattr(run, "run_study", _failing_run_study)
    monkeypatch.setenv("PIPELINE_DEBUG", "1")
    with pytest.raises(RuntimeError, match="linearize at pitch_deg=4.0"):
        app._job(_raw_config(tmp_path))


def test_a_flutter_search_that_lost_its_root_is_listed_and_the_run_exits_3(tmp_path, monkeypatch, capsys):
    """The flutter stage's ``search_stopped`` artifacts and the eigen results with ``lost_roots`` are what the
    manifest lists (a search that found a jump or nothing is not, nor a complete eigen result), and a run
    with them ends with one error line per kind and exit status 3."""
    from types import SimpleNamespace

    from pipeline.report import stopped_flutter_searches
    from pipeline.store import ArtifactStore

    store = ArtifactStore(tmp_path / "cache")
    labels = {"aero_model": "panel3d", "configuration": "rotor", "omega_v": 1.2, "omega_w": 1.15, "omega_phi": 2.5,
              "method": "mrom", "n_modes": 4}
    metas = {"a": {"found": False, "search_stopped": True, "reason": "lost the flap #1 root at coupling 0.8477"},
             "b": {"found": True, "onset_kind": "jump", "reason": "Re s jumps"},
             "c": {"found": False, "reason": "no stable-to-unstable crossing on the pitch grid"}}
    tasks = []
    for key, meta in metas.items():
        store.write("flutter", key, {"critical_pitch": 0.0}, config={}, stage_version=1, meta=meta)
        tasks.append(SimpleNamespace(stage="flutter", key=key, labels={**labels, "mode": {"a": "flap"}.get(key, "lag")}))
    plan = SimpleNamespace(by_stage=lambda stage: tasks if stage == "flutter" else [])
    stopped = stopped_flutter_searches(plan, store)
    assert stopped == [{**labels, "mode": "flap", "reason": metas["a"]["reason"]}]

    from pipeline.report import lost_roots

    lost_root = {"found": True, "lost_roots": [{"mode": "flap", "order": 1, "reason": "lost the flap #1 root"},
                                               {"mode": "lag", "order": 2, "reason": "refinement stalled"}]}
    store.write("eigen", "e1", {"s": [0.0]}, config={}, stage_version=1, meta=lost_root)
    store.write("eigen", "e2", {"s": [0.0]}, config={}, stage_version=1, meta={"mode": ["lag"]})
    eigen_tasks = [SimpleNamespace(stage="eigen", key=k, labels={**labels, "pitch_deg": 1.876}) for k in ("e1", "e2")]
    plan = SimpleNamespace(by_stage=lambda stage: {"flutter": tasks, "eigen": eigen_tasks}.get(stage, []))
    lost = lost_roots(plan, store)
    assert lost == [{**labels, "pitch_deg": 1.876, "reason": "lost the flap #1 root; lag #2: refinement stalled"}]
    from pipeline.report import _failure_lines

    section = _failure_lines(plan, store)
    assert section[0] == "## Warning: structural roots lost by the continuation"
    assert section[2].startswith("At 1 of 2 eigen points") and section[4] == (
        "- panel3d, rotor, omega_v=1.2, pitch_deg=1.876, mrom 4: lost the flap #1 root; lag #2: refinement stalled")

    monkeypatch.setattr(run, "run_study", lambda config: {"n_computed": 3, "n_cached": 0,
                                                         "unconverged_equilibria": [],
                                                         "stopped_flutter_searches": stopped,
                                                         "lost_roots": lost})
    with pytest.raises(SystemExit) as stop:
        app._job(_raw_config(tmp_path))
    assert stop.value.code == app.EXIT_UNCONVERGED
    err = [line for line in capsys.readouterr().err.splitlines() if line.startswith("error: ")]
    assert err == ["error: study smoke: 1 flutter search(es) lost the root inside the bracket (empty "
                   "critical_pitch_deg and search_note in flutter_boundary.csv, listed in report.md; the roots on "
                   "the pitch grid are not affected): panel3d, rotor, omega_v=1.2, mrom 4, flap: lost the flap #1 "
                   "root at coupling 0.8477",
                   "error: study smoke: structural roots lost by the continuation at 1 eigen point(s) (absent from "
                   "eigenvalues.csv, listed in report.md): panel3d, rotor, omega_v=1.2, pitch_deg=1.876, mrom 4: "
                   "lost the flap #1 root; lag #2: refinement stalled"]
