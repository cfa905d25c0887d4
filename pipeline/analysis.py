"""Loading a finished study's tables for notebooks: ``load_results("smoke")["eigenvalues"]``."""

from __future__ import annotations

import os
from pathlib import Path

import pandas as pd

from .report import TABLES


def load_results(study: str, table: str | None = None,
                 root: str | os.PathLike[str] = "outputs") -> dict[str, pd.DataFrame] | pd.DataFrame:
    """The tidy tables of ``<root>/studies/<study>/`` as pandas DataFrames.

    Without ``table``: a dict with keys equilibrium, eigenvalues, flutter_boundary, time_response, cpu_time,
    response_fit, reduced_wake_error (columns as documented in ``pipeline.report``); with ``table``: that one
    DataFrame. Raises FileNotFoundError naming the folder if the study has not been run, KeyError for an
    unknown table.
    """
    folder = Path(root) / "studies" / study
    if not folder.is_dir():
        raise FileNotFoundError(f"no results for study {study!r} in {folder} (run python -m pipeline "
                                f"+study={study} first)")
    if table is not None:
        if table not in TABLES:
            raise KeyError(f"unknown table {table!r}; the tables are {', '.join(TABLES)}")
        return pd.read_csv(folder / f"{table}.csv")
    return {name: pd.read_csv(folder / f"{name}.csv") for name in TABLES}
