"""Correlation of the first lag mode's damping with measured lag damping (``+study=sharpe_correlation``).

The paper's Fig. 17 compares its 3-D and 2-D lag damping with Sharpe's (1986) measurements on a stiff in-plane
hingeless rotor (blade set 2). Neither that blade's properties nor the measured points ship with this
repository, and none are invented: the user supplies both,

- ``sharpe.blade_properties``: a mapping of rotor fields (the names of ``conf/rotor/hingeless.yaml``, i.e. of
  ``rotorcore.params.RotorParameters``), laid over the ``rotor`` group;
- ``sharpe.measured_damping_csv``: a CSV with columns ``pitch_deg`` (collective, deg) and ``lag_damping``
  (-Re(s)/Omega of the first lag mode, per rev, positive = stable; a measured decay rate sigma in 1/s is
  sigma / Omega). Further columns are ignored; several points at one pitch are kept.

Config validation reads and checks the CSV (a missing file, a missing column, a non-numeric or non-finite
value, or an empty table names ``sharpe.measured_damping_csv`` and stops with exit status 2) and adds its pitches
to ``sweep.pitch_deg``, so every measured point is compared with a model root computed at that very pitch (no
interpolation). The report then writes ``sharpe_correlation.csv`` and ``sharpe_correlation.png``.
"""

from __future__ import annotations

import hashlib
import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

MEASURED_COLUMNS = ("pitch_deg", "lag_damping")
#: one row per measured point and wake model
CORRELATION_COLUMNS = ["pitch_deg", "measured_lag_damping", "aero_model", "method", "n_modes", "lag_damping",
                       "difference", "relative_difference"]


class MeasuredDataError(ValueError):
    """The measured-damping CSV cannot be used; the message says why (the caller names the config key)."""


def read_measured_damping(path: str | Path) -> pd.DataFrame:
    """The measured points (columns pitch_deg, lag_damping, in file order) of the CSV at ``path``.

    Raises MeasuredDataError for a missing or unreadable file, a missing column, a non-numeric or non-finite
    value, or no rows.
    """
    path = Path(path)
    if not path.is_file():
        raise MeasuredDataError(f"no such file: {path}")
    try:
        frame = pd.read_csv(path, skipinitialspace=True, comment="#")
    except (OSError, UnicodeDecodeError, pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
        raise MeasuredDataError(f"{path} is not a readable CSV ({' '.join(str(exc).split())})") from None
    frame.columns = [str(c).strip() for c in frame.columns]
    missing = [c for c in MEASURED_COLUMNS if c not in frame.columns]
    if missing:
        raise MeasuredDataError(f"{path} lacks the column(s) {', '.join(missing)} (has: "
                                f"{', '.join(frame.columns) or 'none'}); expected pitch_deg [deg] and "
                                "lag_damping [per rev, + = stable]")
    if not len(frame):
        raise MeasuredDataError(f"{path} has no data rows")
    out = pd.DataFrame(index=frame.index)
    for column in MEASURED_COLUMNS:
        values = pd.to_numeric(frame[column], errors="coerce")
        bad = ~np.isfinite(values.to_numpy(dtype=float))
        if bad.any():
            row = int(np.flatnonzero(bad)[0])
            raise MeasuredDataError(f"{path}: {column} in data row {row + 1} is {frame[column].iloc[row]!r}, "
                                    "not a finite number")
        out[column] = values.astype(float)
    return out.reset_index(drop=True)


def file_digest(path: str | Path) -> str:
    """sha256 of the file's bytes (enters the report key: edited measurements redo the report only)."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def correlation_table(eigenvalues: pd.DataFrame, measured: pd.DataFrame) -> pd.DataFrame:
    """Every measured point against the first lag root of each wake model at the same pitch.

    lag_damping = -Re(s) per rev of the first lag root (order 1, Im s >= 0); difference = model - measured;
    relative_difference = difference / |measured| (nan where the measurement is 0). A model without a root at
    a measured pitch (its equilibrium failed) gives nan there.
    """
    rows: list[dict[str, Any]] = []
    eig = eigenvalues
    if len(eig) and "order" in eig.columns:
        lag = eig[(eig["mode"] == "lag") & (eig["order"] == 1) & (eig["imag_per_rev"] >= 0)]
    else:
        lag = eig.iloc[0:0]
    models = (lag[["aero_model", "method", "n_modes"]].drop_duplicates().itertuples(index=False, name=None)
              if len(lag) else [])
    for aero_model, method, n_modes in models:
        curve = lag[(lag["aero_model"] == aero_model) & (lag["method"] == method) & (lag["n_modes"] == n_modes)]
        for pitch, value in zip(measured["pitch_deg"], measured["lag_damping"]):
            at = curve[np.isclose(curve["pitch_deg"].to_numpy(dtype=float), pitch, rtol=0.0, atol=1e-9)]
            model = float(-at["real_per_rev"].iloc[0]) if len(at) else math.nan
            diff = model - value
            rows.append({"pitch_deg": float(pitch), "measured_lag_damping": float(value), "aero_model": aero_model,
                         "method": method, "n_modes": int(n_modes), "lag_damping": model, "difference": diff,
                         "relative_difference": diff / abs(value) if value != 0 else math.nan})
    return pd.DataFrame(rows, columns=CORRELATION_COLUMNS)


def summary_table(correlation: pd.DataFrame) -> pd.DataFrame:
    """Per wake model: number of points compared, RMS and largest |model - measured| [per rev], mean of
    (model - measured) (its bias)."""
    rows = []
    for (aero_model, method, n_modes), group in correlation.groupby(["aero_model", "method", "n_modes"],
                                                                   sort=False):
        diff = group["difference"].dropna().to_numpy()
        rows.append({"aero_model": aero_model, "method": method, "n_modes": int(n_modes), "n_points": int(diff.size),
                     "rms_difference": float(np.sqrt(np.mean(diff**2))) if diff.size else math.nan,
                     "max_abs_difference": float(np.abs(diff).max()) if diff.size else math.nan,
                     "mean_difference": float(diff.mean()) if diff.size else math.nan})
    return pd.DataFrame(rows)


def figure(eigenvalues: pd.DataFrame, measured: pd.DataFrame, blade: dict[str, Any], source: str = "measured"):
    """Lag damping vs collective: the measured points (``source`` in the legend) and each wake model's first lag
    root (paper Fig. 17); the title gives the blade's frequencies and the fields set in ``blade``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .figures import PITCH_LABEL, _first_roots, _model_curves

    lag = _first_roots(eigenvalues)
    lag = lag[lag["mode"] == "lag"].sort_values("pitch_deg", kind="stable")
    fig, ax = plt.subplots(figsize=(6.4, 4.4), constrained_layout=True)
    for label, style, curve in _model_curves(lag):
        ax.plot(curve["pitch_deg"], -curve["real_per_rev"], ms=3, lw=1.2, label=label, **style)
    ax.plot(measured["pitch_deg"], measured["lag_damping"], ls="none", marker="o", mfc="none", mec="k", ms=6,
            label=f"measured ({source})")
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xlabel(PITCH_LABEL)
    ax.set_ylabel("lag damping −Re(s)/Ω [per rev] (+ = stable)")
    title = "Lead-lag damping against measurement"
    if len(lag):
        row = lag.iloc[0]
        title += f"\nω_v={row['omega_v']:g}, ω_w={row['omega_w']:g}, ω_φ={row['omega_phi']:g}"
    shown = ", ".join(f"{k}={v:g}" if isinstance(v, (int, float)) and not isinstance(v, bool) else f"{k}={v}"
                      for k, v in blade.items())
    ax.set_title(title + (f"\nsharpe.blade_properties: {shown}" if shown else ""), fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    return fig


def markdown(correlation: pd.DataFrame, summary: pd.DataFrame, source: str) -> list[str]:
    """The report section."""
    from .report import _md_table

    lines = ["## Correlation with measured lag damping", "",
             f"Measured points from `{source}` against the first lag root of each wake model, computed at each "
             "measured pitch (`sharpe_correlation.csv`; lag damping = -Re(s)/Omega per rev, + = stable; "
             "difference = model - measured).", ""]
    if len(summary):
        lines += [_md_table(summary, list(summary.columns)), ""]
    lines += [_md_table(correlation, CORRELATION_COLUMNS), ""]
    return lines
