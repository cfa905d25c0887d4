"""Stage keys: sha256 of the canonical JSON of what a stage result depends on.

A key is computed from {stage name, stage version, the stage's own config subset, the keys of its upstream
stages} and, for physics stages, the fingerprint of the source code that computes them. Canonical JSON means sorted keys, no whitespace, floats written with ``repr`` (shortest round-trip
form) and numpy scalars/arrays converted to Python numbers and lists, so the same inputs give the same key on
every machine and every run. Python's ``hash()`` (salted per process) and pickle bytes are never used.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np


def to_plain(value: Any) -> Any:
    """Convert ``value`` to JSON-serialisable plain Python (dict/list/str/int/float/bool/None).

    Mappings get string keys, tuples become lists, numpy scalars and arrays become Python numbers and
    lists. Non-finite floats are rejected: they have no canonical JSON form and never belong in a config.
    """
    if isinstance(value, Mapping):
        return {str(k): to_plain(v) for k, v in value.items()}
    if isinstance(value, (str, bytes)):
        return value.decode() if isinstance(value, bytes) else value
    if isinstance(value, np.ndarray):
        return to_plain(value.tolist())
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        f = float(value)
        if not math.isfinite(f):
            raise ValueError(f"non-finite number {f!r} cannot be part of a stage key")
        return f
    if value is None:
        return None
    if isinstance(value, Sequence):
        return [to_plain(v) for v in value]
    raise TypeError(f"cannot put a {type(value).__name__} into a stage key: {value!r}")


def canonical_json(value: Any) -> str:
    """Canonical JSON text of ``value``: sorted keys, compact separators, ASCII only."""
    return json.dumps(to_plain(value), sort_keys=True, separators=(",", ":"), ensure_ascii=True,
                      allow_nan=False)


def stage_key(name: str, version: int | str, config: Mapping[str, Any],
              upstream: Mapping[str, str] | None = None, code: str | None = None) -> str:
    """Hex sha256 key of a stage result.

    Parameters
    ----------
    name : stage name, e.g. ``"equilibrium"``.
    version : stage version; bump it when the stage's code changes what it returns.
    config : the stage's own config subset (only what the stage reads).
    upstream : mapping upstream-stage role -> upstream key.
    code : fingerprint of the source code that computes the stage (``pipeline.fingerprint``), if any.
    """
    payload = {"stage": name, "version": version, "config": config, "upstream": dict(upstream or {})}
    if code is not None:
        payload["code"] = code
    return hashlib.sha256(canonical_json(payload).encode("ascii")).hexdigest()
