"""Correlation of the first lag mode's damping with measured lag damping (``+study=sharpe_correlation``).

The paper's Fig. 17 compares its 3-D and 2-D lag damping with Sharpe's (1986) measurements on a stiff in-plane
hingeless rotor (blade set 2). Neither that blade's properties nor the measured points ship with this
repository, and none are invented: the user supplies both,

- ``sharpe.blade_properties``: a mapping of rotor fields (the names of ``conf/rotor/hingeless.yaml``, i.e. of
  ``rotorcore.params.RotorParameters``), laid over the ``rotor`` group;
- ``sharpe.measured_damping_csv``: a CSV with columns ``pitch_deg`` (collective, deg) and either ``lag_damping``
  (-Re(s)/Omega of the first lag mode, per rev, positive = stable) or ``decay_rate_per_s`` (the measured decay
  rate sigma of the lag mode in 1/s, as test reports give it; then ``sharpe.rotor_speed_rpm`` is needed and
  lag_damping = sigma / Omega). Further columns are ignored; several points at one pitch are kept.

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
    """The measured-damping CSV cannot be used; the message says why, ``key`` which config key to fix."""

    def __init__(self, message: str, key: str = "sharpe.measured_damping_csv"):
        super().__init__(message)
        self.key = key


DECAY_RATE = "decay_rate_per_s"


def read_measured_damping(path: str | Path, rotor_speed_rpm: float | None = None) -> pd.DataFrame:
    """The measured points of the CSV at ``path``, in file order: columns pitch_deg and lag_damping [per rev],
    plus decay_rate_per_s [1/s] when the file gives that (converted with Omega = 2 pi rotor_speed_rpm / 60).

    Raises MeasuredDataError for a missing or unreadable file, a missing or ambiguous damping column, a
    non-numeric or non-finite value, no rows, or a decay rate without a positive rotor speed.
    """
    path = Path(path)
    if not path.is_file():
        raise MeasuredDataError(f"no such file: {path}")
    try:
        frame = pd.read_csv(path, skipinitialspace=True, comment="#")
    except (OSError, UnicodeDecodeError, pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
        raise MeasuredDataError(f"{path} is not a readable CSV ({' '.join(str(exc).split())})") from None
    frame.columns = [str(c).strip() for c in frame.columns]
    damping = [c for c in ("lag_damping", DECAY_RATE) if c in frame.columns]
    expected = ("expected pitch_deg [deg] and one of lag_damping [-Re(s)/Omega, per rev, + = stable] or "
                f"{DECAY_RATE} [1/s, + = stable]")
    missing = [c for c in ("pitch_deg",) if c not in frame.columns] + ([] if damping else ["lag_damping"])
    if missing:
        raise MeasuredDataError(f"{path} lacks the column(s) {', '.join(missing)} (has: "
                                f"{', '.join(frame.columns) or 'none'}); {expected}")
    if len(damping) > 1:
        raise MeasuredDataError(f"{path} has both lag_damping and {DECAY_RATE}: keep one ({expected})")
    if not len(frame):
        raise MeasuredDataError(f"{path} has no data rows")
    column_names = ("pitch_deg", damping[0])
    if damping[0] == DECAY_RATE and not (rotor_speed_rpm is not None and math.isfinite(rotor_speed_rpm)
                                         and rotor_speed_rpm > 0):
        raise MeasuredDataError(f"{path} gives {DECAY_RATE} [1/s]: its conversion to per rev needs the rotor "
                                f"speed, must be a finite number > 0 rpm, got {rotor_speed_rpm!r}",
                                key="sharpe.rotor_speed_rpm")
    out = pd.DataFrame(index=frame.index)
    for column in column_names:
        values = pd.to_numeric(frame[column], errors="coerce")
        bad = ~np.isfinite(values.to_numpy(dtype=float))
        if bad.any():
            row = int(np.flatnonzero(bad)[0])
            raise MeasuredDataError(f"{path}: {column} in data row {row + 1} is {frame[column].iloc[row]!r}, "
                                    "not a finite number")
        out[column] = values.astype(float)
    if damping[0] == DECAY_RATE:
        out["lag_damping"] = out[DECAY_RATE] / (2.0 * math.pi * rotor_speed_rpm / 60.0)
    return out.reset_index(drop=True)


def file_digest(path: str | Path) -> str:
    """sha256 of the file's bytes (enters the report key: edited measurements redo the report only)."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def correlation_table(eigenvalues: pd.DataFrame, measured: pd.DataFrame,
                      rotor_speed_rpm: float | None = None) -> pd.DataFrame:
    """Every measured point against the first lag root of each wake model at the same pitch.

    lag_damping = -Re(s) per rev of the first lag root (order 1, Im s >= 0); difference = model - measured;
    relative_difference = difference / |measured| (nan where the measurement is 0). A model without a root at
    a measured pitch (its equilibrium failed) gives nan there. Where the measurement came as a decay rate
    (``measured`` has decay_rate_per_s), both values are also given in 1/s (rotor_speed_rpm needed).
    """
    rows: list[dict[str, Any]] = []
    eig = eigenvalues
    if len(eig) and "order" in eig.columns:
        lag = eig[(eig["mode"] == "lag") & (eig["order"] == 1) & (eig["imag_per_rev"] >= 0)]
    else:
        lag = eig.iloc[0:0]
    models = (lag[["aero_model", "method", "n_modes"]].drop_duplicates().itertuples(index=False, name=None)
              if len(lag) else [])
    decay = DECAY_RATE in measured.columns   # the measured value as given too, and the model's in that unit
    omega = 2.0 * math.pi * float(rotor_speed_rpm) / 60.0 if decay else math.nan
    for aero_model, method, n_modes in models:
        curve = lag[(lag["aero_model"] == aero_model) & (lag["method"] == method) & (lag["n_modes"] == n_modes)]
        for i in range(len(measured)):
            pitch, value = float(measured["pitch_deg"].iloc[i]), float(measured["lag_damping"].iloc[i])
            at = curve[np.isclose(curve["pitch_deg"].to_numpy(dtype=float), pitch, rtol=0.0, atol=1e-9)]
            model = float(-at["real_per_rev"].iloc[0]) if len(at) else math.nan
            diff = model - value
            row = {"pitch_deg": pitch, "measured_lag_damping": value, "aero_model": aero_model, "method": method,
                   "n_modes": int(n_modes), "lag_damping": model, "difference": diff,
                   "relative_difference": diff / abs(value) if value != 0 else math.nan}
            if decay:
                row.update({f"measured_{DECAY_RATE}": float(measured[DECAY_RATE].iloc[i]), DECAY_RATE: model * omega})
            rows.append(row)
    columns = CORRELATION_COLUMNS + ([f"measured_{DECAY_RATE}", DECAY_RATE] if decay else [])
    return pd.DataFrame(rows, columns=columns)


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
    lines += [_md_table(correlation, list(correlation.columns)), ""]
    return lines
