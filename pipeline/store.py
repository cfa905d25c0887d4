"""HDF5 artifact store: one file per stage result, ``<root>/<stage>/<key>.h5`` plus a JSON timing sidecar.

Writes are atomic: the file is written under a unique temporary name in the same folder and moved into place
with ``os.replace``, so a reader (or a second worker computing the same key) sees either no file or a complete
one, never a partial one. Every file carries, as attributes, its key, stage name and version, the config
subset it was computed from (canonical JSON), the package versions, the units of its datasets, a JSON block
of scalar metadata, and a sha256 of its content, which ``read`` checks so that a truncated or corrupted file
is detected rather than trusted. Datasets are written with ``track_times=False`` so identical inputs give
identical bytes.
"""

from __future__ import annotations

import hashlib
import json
import os
import socket
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from . import __version__
from .cache import canonical_json

FORMAT_VERSION = 1
_TMP_SUFFIX = ".tmp"


class CorruptArtifact(Exception):
    """An artifact file exists but does not read back (truncated, corrupted or foreign)."""


@dataclass(frozen=True)
class Artifact:
    """A stage result as read back from the store.

    arrays : dataset name -> numpy array (numeric only).
    meta : JSON-able scalar metadata of the stage (flags, labels, counts).
    config : the config subset the key was computed from.
    units : dataset/meta name -> unit string.
    """

    stage: str
    key: str
    arrays: dict[str, np.ndarray]
    meta: dict[str, Any] = field(default_factory=dict)
    config: dict[str, Any] = field(default_factory=dict)
    units: dict[str, str] = field(default_factory=dict)


def _content_digest(arrays: Mapping[str, np.ndarray], meta_json: str) -> str:
    digest = hashlib.sha256(meta_json.encode())
    for name in sorted(arrays):
        a = np.ascontiguousarray(arrays[name])
        digest.update(name.encode())
        digest.update(a.dtype.str.encode())
        digest.update(repr(a.shape).encode())
        digest.update(a.tobytes())
    return digest.hexdigest()


def _fsync_file(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


FILE_MODE = 0o666 & ~_umask()  # mkstemp creates 0600; published artifacts get the usual permissions


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def atomic_write_bytes(target: Path, data: bytes) -> None:
    """Write ``data`` to ``target`` through a temporary file in the same folder and ``os.replace``."""
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.{socket.gethostname()}.{os.getpid()}.",
                               suffix=_TMP_SUFFIX)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, FILE_MODE)
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


class ArtifactStore:
    """Artifacts under ``root`` (normally ``outputs/cache``), one sub-folder per stage."""

    def __init__(self, root: str | os.PathLike[str]):
        self.root = Path(root)

    def path(self, stage: str, key: str) -> Path:
        return self.root / stage / f"{key}.h5"

    def sidecar_path(self, stage: str, key: str) -> Path:
        return self.root / stage / f"{key}.json"

    @staticmethod
    def _tmp_prefix(target: Path) -> str:
        return f".{target.name}.{socket.gethostname()}.{os.getpid()}."

    def write(self, stage: str, key: str, arrays: Mapping[str, Any], *, config: Mapping[str, Any],
              stage_version: int | str, units: Mapping[str, str] | None = None,
              meta: Mapping[str, Any] | None = None, timing: Mapping[str, Any] | None = None,
              code: str = "") -> Path:
        """Write an artifact atomically and its timing sidecar; return the artifact path.

        ``arrays`` values are converted with ``numpy.asarray`` and must be numeric (or bool).
        ``code`` is the fingerprint of the source that computed the result (provenance; it is in the key).
        ``timing`` (cpu_s, wall_s, ...) goes to the JSON sidecar, not into the HDF5 file, so the HDF5
        bytes depend only on the inputs.
        """
        target = self.path(stage, key)
        target.parent.mkdir(parents=True, exist_ok=True)
        plain = {name: np.asarray(value) for name, value in arrays.items()}
        for name, a in plain.items():
            if a.dtype.kind not in "biufc":
                raise TypeError(f"artifact {stage}/{name}: only numeric datasets are stored, got {a.dtype}")
        meta_json = canonical_json(dict(meta or {}))
        fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=self._tmp_prefix(target), suffix=_TMP_SUFFIX)
        os.close(fd)
        try:
            with h5py.File(tmp, "w") as h5:
                for name in sorted(plain):
                    h5.create_dataset(name, data=plain[name], track_times=False)
                h5.attrs["key"] = key
                h5.attrs["stage"] = stage
                h5.attrs["stage_version"] = str(stage_version)
                h5.attrs["format_version"] = FORMAT_VERSION
                h5.attrs["config"] = canonical_json(dict(config))
                h5.attrs["units"] = canonical_json(dict(units or {}))
                h5.attrs["meta"] = meta_json
                h5.attrs["versions"] = canonical_json(_package_versions())
                h5.attrs["code_fingerprint"] = code
                h5.attrs["content_sha256"] = _content_digest(plain, meta_json)
            _fsync_file(Path(tmp))
            os.chmod(tmp, FILE_MODE)
            os.replace(tmp, target)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        sidecar = {"stage": stage, "key": key, "host": socket.gethostname(), "pid": os.getpid()}
        sidecar.update(dict(timing or {}))
        atomic_write_bytes(self.sidecar_path(stage, key),
                           (json.dumps(sidecar, sort_keys=True, indent=1) + "\n").encode())
        return target

    def read(self, stage: str, key: str) -> Artifact:
        """Read an artifact back and verify it; raise FileNotFoundError or CorruptArtifact."""
        path = self.path(stage, key)
        if not path.exists():
            raise FileNotFoundError(path)
        try:
            with h5py.File(path, "r") as h5:
                attrs = {name: h5.attrs[name] for name in h5.attrs}
                arrays = {name: h5[name][()] for name in h5.keys()}
        except Exception as exc:  # h5py raises OSError/KeyError/... on truncated or garbage files
            raise CorruptArtifact(f"{path}: unreadable HDF5 ({type(exc).__name__}: {exc})") from exc
        try:
            if str(attrs["key"]) != key or str(attrs["stage"]) != stage:
                raise CorruptArtifact(f"{path}: holds key {attrs['key']!s} of stage {attrs['stage']!s}")
            meta_json = str(attrs["meta"])
            if _content_digest(arrays, meta_json) != str(attrs["content_sha256"]):
                raise CorruptArtifact(f"{path}: content checksum mismatch")
            return Artifact(stage=stage, key=key, arrays={k: np.asarray(v) for k, v in arrays.items()},
                            meta=json.loads(meta_json), config=json.loads(str(attrs["config"])),
                            units=json.loads(str(attrs["units"])))
        except KeyError as exc:
            raise CorruptArtifact(f"{path}: missing attribute {exc}") from exc

    def probe(self, stage: str, key: str) -> tuple[str, str]:
        """Return ("ok"|"missing"|"corrupt", reason) without raising."""
        try:
            self.read(stage, key)
        except FileNotFoundError:
            return "missing", ""
        except CorruptArtifact as exc:
            return "corrupt", str(exc)
        return "ok", ""

    def discard(self, stage: str, key: str) -> None:
        """Remove an artifact and its sidecar (used before recomputing a corrupt one)."""
        self.path(stage, key).unlink(missing_ok=True)
        self.sidecar_path(stage, key).unlink(missing_ok=True)

    def timing(self, stage: str, key: str) -> dict[str, Any]:
        """The JSON sidecar of an artifact ({} if it is missing or unreadable)."""
        try:
            return json.loads(self.sidecar_path(stage, key).read_text())
        except (OSError, ValueError):
            return {}

    def clean_stale_temporaries(self) -> list[Path]:
        """Delete temporary files left in the store by dead writers on this host (see the module function)."""
        return clean_stale_temporaries(self.root, f"*/.*{_TMP_SUFFIX}")


def clean_stale_temporaries(folder: Path, pattern: str = f".*{_TMP_SUFFIX}") -> list[Path]:
    """Delete temporary files under ``folder`` (glob ``pattern``) left by dead writers on this host.

    A temporary name is ``.<target>.<host>.<pid>.<random>.tmp``; files of live processes or of other hosts
    are kept, so a concurrent writer is never disturbed.
    """
    removed: list[Path] = []
    folder = Path(folder)
    if not folder.exists():
        return removed
    marker = f".{socket.gethostname()}."
    for tmp in folder.glob(pattern):
        at = tmp.name.rfind(marker)
        if at < 0:
            continue  # another host's (or a foreign) file
        try:
            pid = int(tmp.name[at + len(marker):].split(".")[0])
        except ValueError:
            continue
        if not _pid_alive(pid):
            tmp.unlink(missing_ok=True)
            removed.append(tmp)
    return removed


def _package_versions() -> dict[str, str]:
    import numpy
    import scipy

    try:
        import rotorcore

        core = getattr(rotorcore, "__version__", "unknown")
    except ImportError:  # the store itself is usable without the physics package
        core = "absent"
    return {"rotor-mrom": __version__, "rotorcore": core, "numpy": numpy.__version__,
            "scipy": scipy.__version__, "h5py": h5py.__version__}
