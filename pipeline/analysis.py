"""Loading a finished study's tables for notebooks: ``load_results("smoke")["eigenvalues"]``."""

from __future__ import annotations

import os
from pathlib import Path

import pandas as pd

from .report import TABLES


def load_results(study: str, root: str | os.PathLike[str] = "outputs") -> dict[str, pd.DataFrame]:
    """The tidy tables of ``<root>/studies/<study>/`` as DataFrames, by table name.

    Keys: equilibrium, eigenvalues, flutter_boundary, time_response, cpu_time (columns as documented in
    ``pipeline.report``). Raises FileNotFoundError naming the folder if the study has not been run.
    """
    folder = Path(root) / "studies" / study
    if not folder.is_dir():
        raise FileNotFoundError(f"no results for study {study!r} in {folder} (run python -m pipeline "
                                f"+study={study} first)")
    return {name: pd.read_csv(folder / f"{name}.csv") for name in TABLES}
