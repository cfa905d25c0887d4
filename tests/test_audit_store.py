"""Audit tests of pipeline.store: atomic writes, no partial artifact or temporary after a failure, byte-stable
files, and the content checksum covering every array's shape (module docstring of pipeline/store.py)."""

from __future__ import annotations

import os
import time

import h5py
import numpy as np
import pytest

import pipeline.store as store_mod
from pipeline.store import ArtifactStore, CorruptArtifact, atomic_write_bytes

KEY = "ef" * 32


def _write(store, value=1.0):
    return store.write("equilibrium", KEY, {"q": np.array([value, 2.0, 3.0]), "flag": np.asarray(True)},
                       config={"pitch_deg": 8.0}, stage_version=1, units={"q": "-"}, meta={"converged": True},
                       timing={"cpu_s": 0.1})


def test_target_is_absent_while_the_artifact_is_being_written(tmp_path, monkeypatch):
    """"a reader ... sees either no file or a complete one, never a partial one": probed from inside the write
    (after the datasets are written, while the HDF5 file is still open), the target must not exist yet."""
    store = ArtifactStore(tmp_path)
    seen = []
    original = store_mod._content_digest

    def digest_and_probe(arrays, meta_json):
        if not seen:                           # (the probe's own read calls the digest again)
            seen.append(None)
            seen[0] = store.probe("equilibrium", KEY)[0]
        return original(arrays, meta_json)

    monkeypatch.setattr(store_mod, "_content_digest", digest_and_probe)
    _write(store)
    assert seen == ["missing"]
    monkeypatch.undo()
    assert store.probe("equilibrium", KEY) == ("ok", "")


def test_a_failed_write_leaves_no_artifact_and_no_temporary(tmp_path, monkeypatch):
    store = ArtifactStore(tmp_path)

    def broken_fsync(path):
        raise OSError("disk full")

    monkeypatch.setattr(store_mod, "_fsync_file", broken_fsync)
    with pytest.raises(OSError, match="disk full"):
        _write(store)
    assert store.probe("equilibrium", KEY) == ("missing", "")
    assert sorted(p.name for p in (tmp_path / "equilibrium").iterdir()) == []


def test_a_failed_rewrite_keeps_the_previous_artifact(tmp_path, monkeypatch):
    store = ArtifactStore(tmp_path)
    _write(store, value=1.0)
    monkeypatch.setattr(store_mod, "_fsync_file", lambda path: (_ for _ in ()).throw(OSError("disk full")))
    with pytest.raises(OSError):
        _write(store, value=5.0)
    monkeypatch.undo()
    art = store.read("equilibrium", KEY)
    np.testing.assert_array_equal(art.arrays["q"], [1.0, 2.0, 3.0])
    assert not list((tmp_path / "equilibrium").glob(".*.tmp"))


def test_atomic_write_bytes_failure_keeps_old_content_and_leaves_no_temporary(tmp_path, monkeypatch):
    target = tmp_path / "tables" / "eigenvalues.csv"
    atomic_write_bytes(target, b"old\n")

    def broken_fsync(fd):
        raise OSError("disk full")

    monkeypatch.setattr(os, "fsync", broken_fsync)
    with pytest.raises(OSError, match="disk full"):
        atomic_write_bytes(target, b"new content\n")
    monkeypatch.undo()
    assert target.read_bytes() == b"old\n"
    assert sorted(p.name for p in target.parent.iterdir()) == ["eigenvalues.csv"]


def test_identical_inputs_give_identical_bytes_across_a_clock_second(tmp_path):
    """track_times=False: no creation time in the file, so two writes a second apart give the same bytes."""
    a = _write(ArtifactStore(tmp_path / "a")).read_bytes()
    time.sleep(1.1)
    b = _write(ArtifactStore(tmp_path / "b")).read_bytes()
    assert a == b


def test_discard_removes_the_artifact_and_its_sidecar(tmp_path):
    store = ArtifactStore(tmp_path)
    _write(store)
    assert store.path("equilibrium", KEY).exists() and store.sidecar_path("equilibrium", KEY).exists()
    store.discard("equilibrium", KEY)
    assert not store.path("equilibrium", KEY).exists()
    assert not store.sidecar_path("equilibrium", KEY).exists()
    assert store.timing("equilibrium", KEY) == {}


def test_a_reshaped_dataset_with_the_same_bytes_is_detected(tmp_path):
    """The checksum covers each dataset's shape: q (3,) rewritten as (3, 1) with the same bytes is corrupt."""
    store = ArtifactStore(tmp_path)
    path = _write(store)
    with h5py.File(path, "r+") as h5:
        data = h5["q"][()]
        del h5["q"]
        h5.create_dataset("q", data=data.reshape(3, 1), track_times=False)
    with pytest.raises(CorruptArtifact, match="checksum"):
        store.read("equilibrium", KEY)
