"""Fixtures of the pipeline tests: config composition into a temporary outputs folder."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
if str(HERE) not in sys.path:  # the stand-in stages module, also for dask worker processes
    sys.path.insert(0, str(HERE))


@pytest.fixture
def outputs(tmp_path) -> Path:
    return tmp_path / "outputs"


@pytest.fixture
def compose(outputs):
    """compose(*overrides) -> validated Config writing below the test's temporary outputs folder."""
    from pipeline.app import compose_config

    def _compose(*overrides: str):
        return compose_config([f"paths.root={outputs}", "cluster=sync", *overrides])

    return _compose


from manifest_helpers import read_manifest, statuses  # noqa: E402,F401  (re-exported)
