"""Conversion between rotorcore's frozen result dataclasses and stored artifacts (numeric arrays + meta).

Numbers and arrays become datasets, strings/bools/None and tuples of strings go to the metadata, tuples of
numbers become arrays; ``meta["fields"]`` records which is which so ``to_dataclass`` rebuilds the object.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from .stages import StageOutput
from .store import Artifact


def from_dataclass(obj: Any, extra_meta: dict[str, Any] | None = None) -> StageOutput:
    """StageOutput holding every field of the frozen dataclass ``obj`` (plus ``extra_meta``)."""
    arrays: dict[str, np.ndarray] = {}
    meta: dict[str, Any] = {}
    kinds: dict[str, str] = {}
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if isinstance(value, (bool, np.bool_, str)) or value is None:
            meta[f.name] = value if not isinstance(value, np.bool_) else bool(value)
            kinds[f.name] = "meta"
        elif isinstance(value, (tuple, list)) and all(isinstance(v, str) for v in value) and value:
            meta[f.name] = list(value)
            kinds[f.name] = "str_tuple"
        elif isinstance(value, (tuple, list)):
            arrays[f.name] = np.asarray(value)
            kinds[f.name] = "tuple"
        elif isinstance(value, (int, float, complex, np.number)):
            arrays[f.name] = np.asarray(value)
            kinds[f.name] = "scalar"
        elif isinstance(value, np.ndarray):
            arrays[f.name] = value
            kinds[f.name] = "array"
        else:
            raise TypeError(f"{type(obj).__name__}.{f.name}: cannot store a {type(value).__name__}")
    meta["fields"] = kinds
    meta.update(extra_meta or {})
    return StageOutput(arrays=arrays, meta=meta)


def to_dataclass(cls: type, artifact: Artifact) -> Any:
    """Rebuild an instance of ``cls`` from an artifact written with ``from_dataclass``."""
    kinds = artifact.meta["fields"]
    values: dict[str, Any] = {}
    for name, kind in kinds.items():
        if kind == "meta":
            values[name] = artifact.meta[name]
        elif kind == "str_tuple":
            values[name] = tuple(artifact.meta[name])
        elif kind == "tuple":
            values[name] = tuple(artifact.arrays[name].tolist())
        elif kind == "scalar":
            values[name] = artifact.arrays[name][()].item()
        else:
            values[name] = np.array(artifact.arrays[name])
    init = {f.name for f in dataclasses.fields(cls) if f.init}
    return cls(**{k: v for k, v in values.items() if k in init})
