"""HDF5 store: round trip, attributes, deterministic bytes, corruption detection, atomic concurrent writes."""

import json
import multiprocessing as mp
import os
import socket

import h5py
import numpy as np
import pytest

from pipeline.store import ArtifactStore, CorruptArtifact

KEY = "ab" * 32


def _write(store, key=KEY, value=1.0):
    return store.write("equilibrium", key, {"q": np.array([value, 2.0, 3.0]), "tip_flap": np.asarray(0.04),
                                            "s": np.array([-0.1 + 1.1j])},
                       config={"pitch_deg": 8.0}, stage_version=1, units={"tip_flap": "R, up +"},
                       meta={"converged": True, "mode": ["lag"]}, timing={"cpu_s": 0.5, "wall_s": 0.6})


def test_round_trip_with_attributes(tmp_path):
    store = ArtifactStore(tmp_path)
    path = _write(store)
    art = store.read("equilibrium", KEY)
    np.testing.assert_array_equal(art.arrays["q"], [1.0, 2.0, 3.0])
    assert art.arrays["s"].dtype.kind == "c" and art.arrays["s"][0] == -0.1 + 1.1j
    assert art.meta == {"converged": True, "mode": ["lag"]}
    assert art.config == {"pitch_deg": 8.0} and art.units == {"tip_flap": "R, up +"}
    with h5py.File(path) as h5:
        assert h5.attrs["key"] == KEY and h5.attrs["stage"] == "equilibrium"
        versions = json.loads(h5.attrs["versions"])
        assert {"rotor-mrom", "numpy", "h5py"} <= set(versions)
    sidecar = store.timing("equilibrium", KEY)
    assert sidecar["cpu_s"] == 0.5 and sidecar["wall_s"] == 0.6 and sidecar["host"] == socket.gethostname()
    assert oct(path.stat().st_mode & 0o777) != oct(0o600)  # not the private mode of mkstemp


def test_identical_inputs_give_identical_bytes(tmp_path):
    a, b = ArtifactStore(tmp_path / "a"), ArtifactStore(tmp_path / "b")
    assert _write(a).read_bytes() == _write(b).read_bytes()


def test_truncated_file_is_detected(tmp_path):
    store = ArtifactStore(tmp_path)
    path = _write(store)
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    assert store.probe("equilibrium", KEY)[0] == "corrupt"
    with pytest.raises(CorruptArtifact):
        store.read("equilibrium", KEY)


def test_flipped_data_bytes_are_detected(tmp_path):
    store = ArtifactStore(tmp_path)
    path = _write(store)
    with h5py.File(path, "r") as h5:
        offset = h5["q"].id.get_offset()
    data = bytearray(path.read_bytes())
    data[offset] ^= 0xFF  # corrupt one byte of the q dataset; HDF5 itself still opens the file
    path.write_bytes(bytes(data))
    status, reason = store.probe("equilibrium", KEY)
    assert status == "corrupt" and "checksum" in reason


def test_file_under_the_wrong_key_is_rejected(tmp_path):
    store = ArtifactStore(tmp_path)
    path = _write(store)
    other = "cd" * 32
    path.rename(store.path("equilibrium", other))
    assert store.probe("equilibrium", other)[0] == "corrupt"
    assert store.probe("equilibrium", KEY)[0] == "missing"


def _hammer(root, n):
    store = ArtifactStore(root)
    for _ in range(n):
        _write(store)


def _reader(root, n, queue):
    store = ArtifactStore(root)
    bad = 0
    for _ in range(n):
        status, _ = store.probe("equilibrium", KEY)
        bad += status == "corrupt"
    queue.put(bad)


def test_concurrent_writers_of_one_key_never_leave_a_broken_file(tmp_path):
    ctx = mp.get_context("spawn")
    queue = ctx.Queue()
    writers = [ctx.Process(target=_hammer, args=(str(tmp_path), 25)) for _ in range(2)]
    reader = ctx.Process(target=_reader, args=(str(tmp_path), 200, queue))
    for p in [*writers, reader]:
        p.start()
    for p in [*writers, reader]:
        p.join(120)
        assert p.exitcode == 0
    assert queue.get(timeout=10) == 0  # a reader never saw a partial file
    store = ArtifactStore(tmp_path)
    assert store.probe("equilibrium", KEY) == ("ok", "")
    assert not list(tmp_path.glob("*/.*.tmp"))


def test_stale_temporaries_of_dead_writers_are_cleaned_and_live_ones_kept(tmp_path):
    store = ArtifactStore(tmp_path)
    _write(store)
    folder = tmp_path / "equilibrium"
    dead = ctx_dead_pid()
    stale = folder / f".{KEY}.h5.{socket.gethostname()}.{dead}.abcdefgh.tmp"
    live = folder / f".{KEY}.h5.{socket.gethostname()}.{os.getpid()}.ijklmnop.tmp"
    stale.write_bytes(b"partial")
    live.write_bytes(b"in progress")
    other_host = folder / f".{KEY}.h5.not-this-host.{dead}.qrstuvwx.tmp"
    other_host.write_bytes(b"someone else's")
    assert store.clean_stale_temporaries() == [stale]
    assert not stale.exists() and live.exists() and other_host.exists()


def ctx_dead_pid() -> int:
    p = mp.get_context("spawn").Process(target=int)
    p.start()
    p.join()
    return p.pid
