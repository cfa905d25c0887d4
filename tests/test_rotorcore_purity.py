"""rotorcore stays pure: it imports numpy, scipy, numba (one compiled kernel, optional) and the standard
library only -- no pipeline, Hydra, dask, h5py, pandas or matplotlib (DEVELOPERS.md; README "Python API")."""

from __future__ import annotations

import ast
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1] / "rotorcore"
ALLOWED = {"numpy", "scipy", "numba", "rotorcore", "__future__"} | set(sys.stdlib_module_names)


def test_rotorcore_imports_only_numpy_scipy_numba_and_the_standard_library():
    offenders = []
    files = sorted(ROOT.rglob("*.py"))
    assert len(files) > 20
    for path in files:
        for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and not node.level:
                names = [node.module or ""]
            else:
                continue
            offenders += [f"{path.relative_to(ROOT.parent)}: {n}" for n in names if n.split(".")[0] not in ALLOWED]
    assert not offenders, offenders
