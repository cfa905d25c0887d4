"""Loading a finished study's tables for notebooks: ``load_results("smoke")["eigenvalues"]``."""

from __future__ import annotations

import os
from pathlib import Path

import pandas as pd

from .report import TABLES

#: tables only some studies write: the hover part's (pipeline.hover_report.HOVER_TABLES, named here so that
#: loading results does not import the figure code and its matplotlib backend), the MROM convergence part's
#: (mrom_error), the attribution stage's, the comparison with the paper and the Sharpe correlation
OPTIONAL_TABLES = ("pressure", "sectional_loads", "thrust", "wake_geometry", "pressure_error", "mrom_error",
                   "attribution", "paper_comparison", "sharpe_correlation")


def load_results(study: str, table: str | None = None,
                 root: str | os.PathLike[str] = "outputs") -> dict[str, pd.DataFrame] | pd.DataFrame:
    """The tidy tables of ``<root>/studies/<study>/`` as pandas DataFrames.

    Without ``table``: a dict with keys equilibrium, eigenvalues, flutter_boundary, time_response, cpu_time,
    response_fit, reduced_wake_error (columns as documented in ``pipeline.report``), plus those of
    ``OPTIONAL_TABLES`` the study wrote (e.g. ``pressure`` and ``thrust`` of a hover study, ``attribution``,
    ``paper_comparison``); with ``table``: that one DataFrame. Raises FileNotFoundError naming the folder if the
    study has not been run (or naming the file if it did not write that optional table), KeyError for an
    unknown table.
    """
    folder = Path(root) / "studies" / study
    if not folder.is_dir():
        raise FileNotFoundError(f"no results for study {study!r} in {folder} (run python -m pipeline "
                                f"+study={study} first)")
    if table is not None:
        if table not in TABLES and table not in OPTIONAL_TABLES:
            raise KeyError(f"unknown table {table!r}; the tables are {', '.join((*TABLES, *OPTIONAL_TABLES))}")
        path = folder / f"{table}.csv"
        if table in OPTIONAL_TABLES and not path.is_file():
            raise FileNotFoundError(f"study {study!r} wrote no {table} table ({path} is missing)")
        return pd.read_csv(path)
    tables = {name: pd.read_csv(folder / f"{name}.csv") for name in TABLES}
    tables.update({name: pd.read_csv(folder / f"{name}.csv") for name in OPTIONAL_TABLES
                   if (folder / f"{name}.csv").is_file()})
    return tables
