"""Our numbers beside the paper's statements (Shahverdi et al.), computed from a study's own tables.

``paper_comparison.csv`` has one row per statement the study's tables can answer: ``quantity``,
``paper_value`` (the paper's number; empty where it makes a qualitative statement only), ``paper_statement``
(where and what the paper says), ``our_value``, ``unit``, ``basis`` (how ours is computed, from which table).
A study answers a statement when it holds the paper's blade (matched by its rotating frequencies omega_v,
omega_w, omega_phi) with the models the statement compares: ``paper`` answers all of them, ``flutter_boundary``
the onset, ``cpu_time`` the CPU ratios.  Nothing here is fitted or tuned: the paper's values are quoted, ours
are read from the tables as they are.

Statements (paper section 6 and Table 2):

- soft in-plane blade (0.7, 1.15, 5): "torsional deflections predicted by the present method are about
  two-thirds of those given by the two-dimensional theory" (Fig. 7); 3-D flap and lag deflections "lower than
  those obtained using two-dimensional theory" with "good agreement ... at low collective pitch" (Figs. 5-6);
- stiff in-plane blade (1.5, 1.15, 5): lag damping 3-D against 2-D (Fig. 8; agreement at low pitch);
- flutter blade (1.2, 1.15, 2.5): "flutter occurs at a collective pitch angle of 11 deg" (Figs. 9-10);
- Table 2: time-response CPU time direct 125'31", MROM-20 9'30", MROM-4 2'16" (13.2x, 55.4x).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd

COLUMNS = ["quantity", "paper_value", "paper_statement", "our_value", "unit", "basis"]

SOFT = (0.7, 1.15, 5.0)
STIFF = (1.5, 1.15, 5.0)
FLUTTER = (1.2, 1.15, 2.5)
#: the paper's Table 2, seconds
TABLE2_S = {"direct": 125 * 60 + 31, "mrom20": 9 * 60 + 30, "mrom4": 2 * 60 + 16}
#: pitches at and above which the deflection ratios are averaged (below, the 2-D torsion is near zero and its
#: ratio ill-conditioned)
RATIO_FROM_DEG = 4.0
LOW_PITCH_DEG = (1.0, 4.0)


def eligible_configurations(config: dict[str, Any] | None) -> set[str] | None:
    """Labels of the study's configurations that are the paper's rotor (the rotor group with at most the
    frequencies changed: no other structural coupling, every blade-velocity term), an empty set if the whole
    study differs from it (blade phasing other than collective, velocity terms dropped), None if any
    configuration may be used (no config given)."""
    if config is None:
        return None
    aero = config.get("aero") or {}
    if aero.get("phasing", "collective") != "collective" or aero.get("blade_velocity", "all") != "all":
        return set()
    variants = (config.get("sweep") or {}).get("configurations") or []
    if not variants:
        return {"rotor"}
    coupling = (config.get("rotor") or {}).get("structural_coupling")
    return {v["label"] for v in variants
            if v.get("structural_coupling") in (None, coupling) and v.get("blade_velocity") in (None, "all")}


def _blade(frame: pd.DataFrame, omegas: tuple[float, float, float]) -> pd.DataFrame:
    if frame is None or frame.empty or not {"omega_v", "omega_w", "omega_phi"} <= set(frame.columns):
        return frame.iloc[0:0] if frame is not None else pd.DataFrame()
    keep = np.ones(len(frame), bool)
    for name, value in zip(("omega_v", "omega_w", "omega_phi"), omegas):
        keep &= np.isclose(frame[name].astype(float), value)
    return frame[keep]


def _paired(eq: pd.DataFrame, omegas, column: str) -> pd.DataFrame:
    """3-D and 2-D values of ``column`` at the pitches both models converged at (one configuration: the
    first one holding the blade with both models), index pitch_deg, columns panel3d / strip2d."""
    rows = _blade(eq, omegas)
    if rows.empty:
        return pd.DataFrame(columns=["panel3d", "strip2d"])
    rows = rows[rows["converged"].astype(bool)]
    for configuration, group in rows.groupby("configuration", sort=False):
        models = set(group["aero_model"])
        if {"panel3d", "strip2d"} <= models:
            table = group.pivot_table(index="pitch_deg", columns="aero_model", values=column, aggfunc="first")
            return table[["panel3d", "strip2d"]].dropna()
    return pd.DataFrame(columns=["panel3d", "strip2d"])


def _first_lag_damping(eig: pd.DataFrame, omegas) -> pd.DataFrame:
    rows = _blade(eig, omegas)
    if rows.empty:
        return pd.DataFrame(columns=["panel3d", "strip2d"])
    rows = rows[(rows["method"] == "direct") & (rows["mode"] == "lag") & (rows["order"] == 1)]
    table = rows.pivot_table(index="pitch_deg", columns="aero_model", values="real_per_rev", aggfunc="first")
    if not {"panel3d", "strip2d"} <= set(table.columns):
        return pd.DataFrame(columns=["panel3d", "strip2d"])
    return -table[["panel3d", "strip2d"]].dropna()


def _row(quantity, paper_value, statement, our_value, unit, basis) -> dict[str, Any]:
    return {"quantity": quantity, "paper_value": paper_value, "paper_statement": statement,
            "our_value": float(our_value), "unit": unit, "basis": basis}


def build(tables: dict[str, pd.DataFrame], config: dict[str, Any] | None = None) -> pd.DataFrame:
    """The comparison rows the study's tables (``pipeline.report.build_tables``) can answer; with ``config``
    (the report summary's config groups) only from the configurations that are the paper's rotor
    (``eligible_configurations``)."""
    rows: list[dict[str, Any]] = []
    labels = eligible_configurations(config)
    if labels is not None and not labels:
        return pd.DataFrame(rows, columns=COLUMNS)
    if labels is not None:
        tables = {name: (frame[frame["configuration"].isin(labels)]
                         if frame is not None and "configuration" in frame.columns else frame)
                  for name, frame in tables.items()}
    eq = tables.get("equilibrium")
    torsion = _paired(eq, SOFT, "tip_torsion_deg")
    high = torsion[torsion.index >= RATIO_FROM_DEG - 1e-9]
    if len(high):
        ratio = high["panel3d"] / high["strip2d"]
        rows.append(_row("tip torsion 3-D / 2-D, soft in-plane blade", 2.0 / 3.0,
                         "about two-thirds (Fig. 7, omega 0.7 / 1.15 / 5)", ratio.mean(), "-",
                         f"mean over {high.index.min():g}-{high.index.max():g} deg of equilibrium.csv tip_torsion_deg "
                         f"panel3d / strip2d (range {ratio.min():.3f}-{ratio.max():.3f})"))
    for column, name, fig in (("tip_flap", "tip flap", 5), ("tip_lag", "tip lag", 6)):
        pair = _paired(eq, SOFT, column)
        if len(pair) and pair.index.max() >= RATIO_FROM_DEG:
            top = pair.index.max()
            rows.append(_row(f"{name} 3-D / 2-D at the highest pitch, soft in-plane blade", math.nan,
                             f"3-D below 2-D at high pitch, agreeing at low pitch (Fig. {fig})",
                             pair.loc[top, "panel3d"] / pair.loc[top, "strip2d"], "-",
                             f"equilibrium.csv {column} panel3d / strip2d at {top:g} deg"))
    damping = _first_lag_damping(tables.get("eigenvalues"), STIFF)
    low = damping[(damping.index >= LOW_PITCH_DEG[0] - 1e-9) & (damping.index <= LOW_PITCH_DEG[1] + 1e-9)]
    if len(low):
        ratio = low["panel3d"] / low["strip2d"]
        rows.append(_row("lag damping 3-D / 2-D at low pitch, stiff in-plane blade", math.nan,
                         "the two models agree at low pitch and part above (Fig. 8, omega 1.5 / 1.15 / 5)",
                         ratio.mean(), "-",
                         f"mean over {low.index.min():g}-{low.index.max():g} deg of -Re s of the first lag root, "
                         f"eigenvalues.csv direct, panel3d / strip2d (range {ratio.min():.3f}-{ratio.max():.3f})"))
    if len(damping) and damping.index.max() >= 10.0:
        top = damping.index.max()
        rows.append(_row("lag damping 3-D / 2-D at the highest pitch, stiff in-plane blade", math.nan,
                         "3-D effects greatly affect the stability at high collective (Fig. 8, conclusions)",
                         damping.loc[top, "panel3d"] / damping.loc[top, "strip2d"], "-",
                         f"eigenvalues.csv first lag root -Re s, direct, panel3d / strip2d at {top:g} deg"))
    flutter = _blade(tables.get("flutter_boundary"), FLUTTER)
    if not flutter.empty:
        onset = flutter[(flutter["aero_model"] == "panel3d") & (flutter["method"] == "direct")
                        & (flutter["mode"] == "lag")]
        if len(onset):
            crit = float(onset["critical_pitch_deg"].iloc[0])
            state = onset["swept_range_state"].iloc[0] if "swept_range_state" in onset else ""
            swept = _blade(tables.get("eigenvalues"), FLUTTER)
            swept = swept[swept["aero_model"] == "panel3d"]["pitch_deg"] if not swept.empty else swept
            span = f" {swept.min():g}-{swept.max():g} deg" if len(swept) else " pitches"
            rows.append(_row("flutter onset, first lag root, omega 1.2 / 1.15 / 2.5", 11.0,
                             "flutter occurs at a collective pitch angle of 11 deg (Figs. 9-10)", crit, "deg",
                             "flutter_boundary.csv critical_pitch_deg, panel3d direct"
                             + ("" if math.isfinite(crit) else f" (none: {state} over the swept{span})")
                             + (" (a jump of Re s across zero, not a crossing: onset_kind)"
                                if "onset_kind" in onset and onset["onset_kind"].iloc[0] == "jump" else "")))
    cpu = tables.get("cpu_time")
    if cpu is not None and not cpu.empty and "march_ratio_to_direct" in cpu:
        march = cpu[(cpu["stage"] == "response") & (cpu["aero_model"] == "panel3d")]
        for n, key in ((20, "mrom20"), (4, "mrom4")):
            row = march[(march["method"] == "mrom") & (march["n_modes"] == n)]
            if len(row) and float(row["march_ratio_to_direct"].iloc[0]) > 0:
                rows.append(_row(f"CPU time of the time response, direct / MROM-{n}",
                                 TABLE2_S["direct"] / TABLE2_S[key],
                                 f"Table 2: direct 125'31\", MROM-{n} {TABLE2_S[key] // 60}'{TABLE2_S[key] % 60:02d}\"",
                                 1.0 / float(row["march_ratio_to_direct"].iloc[0]), "-",
                                 "cpu_time.csv response stage, 1 / march_ratio_to_direct (the time march alone, "
                                 "as Table 2)"))
    return pd.DataFrame(rows, columns=COLUMNS)


def markdown(table: pd.DataFrame) -> list[str]:
    """The report.md section (empty when the study answers none of the paper's statements)."""
    if table.empty:
        return []
    lines = ["## Against the paper", "",
             "The paper's statements beside this study's numbers (`paper_comparison.csv`; quoted, not fitted).", "",
             "| quantity | paper | ours | basis |", "|---|---|---|---|"]
    for _, r in table.iterrows():
        paper = r["paper_statement"] if not np.isfinite(r["paper_value"]) else (
            f"{r['paper_value']:.3g} {r['unit'] if r['unit'] != '-' else ''}".strip() + f": {r['paper_statement']}")
        ours = f"{r['our_value']:.3g}" if np.isfinite(r["our_value"]) else "none"
        if r["unit"] != "-" and np.isfinite(r["our_value"]):
            ours += f" {r['unit']}"
        lines.append(f"| {r['quantity']} | {paper} | {ours} | {r['basis']} |")
    return lines + [""]
