"""Helpers shared by the pipeline tests (a module of its own: ``conftest`` is ambiguous once the whole
suite runs, since tests/conftest.py is imported under that name too, also in dask worker processes)."""

from __future__ import annotations

import json
from pathlib import Path


def statuses(manifest: dict) -> dict[str, list[str]]:
    """stage -> list of statuses in manifest order."""
    out: dict[str, list[str]] = {}
    for entry in manifest["stages"]:
        out.setdefault(entry["stage"], []).append(entry["status"])
    return out


def read_manifest(outputs: Path, study: str) -> dict:
    return json.loads((outputs / "studies" / study / "manifest.json").read_text())
