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
