"""Report stage: tidy tables (CSV), figures laid out like the paper's (PNG), ``report.md`` and metrics.

Everything is built from stored artifacts only, so it can be regenerated at any time without computing
physics. The report has a key like every stage (its upstream keys are all the study's task keys); a stamp
``report.stamp.json`` records that key and the sha256 of each file written, and the report is ``cached``
when the stamp matches and every file is intact.

Units and signs in the tables: tip_lag and tip_flap are divided by R (lead and up positive),
tip_torsion_deg is in degrees (nose-up positive), eigenvalues are per rev (s/Omega), damping_ratio is
-Re(s)/|s|, lag damping in the figures is -Re(s)/Omega (positive = stable).
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from .cache import stage_key
from .config import Method
from .plan import Plan
from .stages import is_available
from .store import ArtifactStore, CorruptArtifact, atomic_write_bytes

REPORT_VERSION = 10
STAMP = "report.stamp.json"

EQUILIBRIUM_COLUMNS = ["aero_model", "omega_v", "omega_w", "omega_phi", "pitch_deg", "tip_lag", "tip_flap",
                       "tip_torsion_deg", "thrust_coefficient", "converged"]
EIGEN_COLUMNS = ["aero_model", "omega_v", "omega_w", "omega_phi", "pitch_deg", "method", "n_modes",
                 "static_correction", "mode", "real_per_rev", "imag_per_rev", "damping_ratio"]
FLUTTER_COLUMNS = ["aero_model", "omega_v", "omega_w", "omega_phi", "method", "n_modes", "mode",
                   "critical_pitch_deg"]
RESPONSE_COLUMNS = ["pitch_deg", "method", "n_modes", "psi_deg", "tip_lag", "tip_flap", "tip_torsion_deg"]
CPU_COLUMNS = ["stage", "method", "n_modes", "cpu_s", "wall_s"]
RESPONSE_FIT_COLUMNS = ["pitch_deg", "method", "n_modes", "mode", "order", "real_per_rev", "imag_per_rev",
                        "fit_real_per_rev", "fit_imag_per_rev", "real_rel_error", "imag_rel_error"]
#: each reduced wake against the direct one at the same point: worst structural root and tip-history errors
REDUCED_ERROR_COLUMNS = ["aero_model", "configuration", "omega_v", "omega_w", "omega_phi", "pitch_deg", "method",
                         "n_modes", "n_roots", "max_real_error_per_rev", "max_frequency_rel_error", "worst_root",
                         "tip_lag_error", "tip_flap_error", "tip_torsion_error"]
TABLES = {"equilibrium": EQUILIBRIUM_COLUMNS, "eigenvalues": EIGEN_COLUMNS,
          "flutter_boundary": FLUTTER_COLUMNS, "time_response": RESPONSE_COLUMNS, "cpu_time": CPU_COLUMNS,
          "response_fit": RESPONSE_FIT_COLUMNS, "reduced_wake_error": REDUCED_ERROR_COLUMNS}
#: matrix-pencil order of the response fit (structural roots plus room for the wake content)
FIT_ORDER = 40
_POINT = ["aero_model", "configuration", "omega_v", "omega_w", "omega_phi"]


#: the modules that write the tables, figures and report.md (their code, not comments, enters the report key)
#: (and the rotorcore modules they compute with at report time: the response fit, the 2-D Cp floor)
REPORT_MODULES = ("pipeline.report", "pipeline.figures", "pipeline.hover_report", "pipeline.mrom_report",
                  "pipeline.sharpe", "pipeline.paper_comparison", "rotorcore.modal_fit", "rotorcore.aero.section2d")


def report_key(plan: Plan, study_name: str, summary: dict[str, Any] | None = None) -> str:
    """Key of the report: every task key of the study, what ``report.md`` prints of the config, and the code of
    the report modules (so a new table or figure reaches studies whose stage results are all cached)."""
    from .fingerprint import code_fingerprint

    upstream = {f"{t.stage}:{t.key}": t.key for t in plan.tasks.values()}
    return stage_key("report", REPORT_VERSION, {"study_name": study_name, "summary": summary or {}}, upstream,
                     code=code_fingerprint(REPORT_MODULES))


def _hover_wake_columns(task, store: ArtifactStore, seen: dict) -> dict[str, Any]:
    """Rigid-blade hover wake behind a panel equilibrium (its geometry artifact): C_T, whether the wake
    iteration converged, the roll-up station (empty without one) and the C_T the wake geometry was built with;
    nothing for the strip model.
    ``seen`` keeps the columns per geometry key (blade configurations share one wake per pitch)."""
    if "geometry" not in task.upstream:
        return {}
    source = tuple(task.upstream["geometry"])
    if source not in seen:
        try:
            seen[source] = _read_hover_wake(store.read(*source))
        except (OSError, CorruptArtifact):
            seen[source] = {}
    return seen[source]


def _read_hover_wake(geometry) -> dict[str, Any]:
    station, thrust = geometry.meta.get("rollup_station"), geometry.arrays.get("thrust_coefficient")
    wake_ct = geometry.meta.get("wake_thrust_coefficient")
    return {"hover_thrust_coefficient": math.nan if thrust is None else float(thrust),
            "wake_converged": bool(geometry.meta.get("wake_converged", True)),
            # fractional with wake.rollup_station=smooth
            "rollup_station": math.nan if station is None else float(station),
            # the C_T the wake geometry was built with: above hover_thrust_coefficient where the floor
            # wake.min_thrust_coefficient acts (near zero collective)
            "wake_thrust_coefficient": math.nan if wake_ct is None else float(wake_ct)}


def _frame(rows: list[dict[str, Any]], columns: list[str]) -> pd.DataFrame:
    """DataFrame with the issue's columns first (in order), then any extra columns."""
    extras = []
    for row in rows:
        extras += [c for c in row if c not in columns and c not in extras]
    return pd.DataFrame(rows, columns=columns + extras)


def _ratios_to_direct(cpu_rows: list[dict[str, Any]], direct_cpu: Mapping[tuple, Mapping[str, float]]) -> None:
    """Set ``ratio_to_direct`` (and ``march_ratio_to_direct``) of each method's row (paper Table 2): its CPU
    time over that of the direct wake at the same sweep points (``direct_cpu_s``, ``direct_march_cpu_s``), so
    a method run at a few pitches only (``sweep.response_methods``) is not set against the whole sweep's direct
    time.  A row with a point the direct wake did not run gets no ratio.  Drops the rows' ``points``."""
    methods = {m.value for m in Method}
    for row in cpu_rows:
        points = row.pop("points", None)
        if points is None or row["method"] not in methods:
            continue
        if any(where not in direct_cpu for where in points):
            continue
        for name in ("cpu_s", "march_cpu_s"):
            if name not in row:
                continue
            direct = sum(direct_cpu[where][name] for where in points)
            row[f"direct_{name}"] = direct
            row[name.replace("cpu_s", "ratio_to_direct")] = row[name] / direct if direct > 0 else math.nan


def build_tables(plan: Plan, store: ArtifactStore) -> dict[str, pd.DataFrame]:
    """The study's tidy tables, from the artifacts of ``plan`` (rows in plan order)."""
    eq_rows, eig_rows, flutter_rows, response_rows, cpu, wakes, direct_cpu = [], [], [], [], {}, {}, {}
    histories = []
    for task in plan.ordered():
        art = store.read(task.stage, task.key)
        labels = task.labels
        point = {name: labels.get(name) for name in _POINT}
        if task.stage == "equilibrium":
            ok = is_available(art)
            value = (lambda n: float(art.arrays[n])) if ok else (lambda n: math.nan)
            # one row per sweep point that rests on this equilibrium (blade-velocity variants of one blade
            # share it): the first point's, then the others' (shared_equilibrium names the first)
            owners, seen_points = [], set()
            for at in [labels, *task.shared_with]:
                here = tuple(at.get(name) for name in _POINT) + (at.get("pitch_deg"),)
                if here not in seen_points:
                    seen_points.add(here)
                    owners.append(at)
            for at in owners:
                eq_rows.append({**{name: at.get(name) for name in _POINT}, "pitch_deg": at["pitch_deg"],
                                "tip_lag": value("tip_lag"), "tip_flap": value("tip_flap"),
                                "tip_torsion_deg": math.degrees(value("tip_torsion")),
                                "thrust_coefficient": value("thrust_coefficient"), "converged": ok,
                                "inflow_ratio": value("inflow_ratio"),
                                "iterations": int(art.arrays["iterations"]) if ok else -1,
                                "residual_norm": value("residual_norm"), **_hover_wake_columns(task, store, wakes),
                                "shared_equilibrium": "" if at is labels else str(labels.get("configuration"))})
        elif task.stage == "eigen" and is_available(art):
            s = np.atleast_1d(art.arrays["s"]).astype(complex)
            modes = art.meta.get("mode", ["other"] * s.size)
            order = np.atleast_1d(art.arrays.get("order", np.zeros(s.size, int)))
            zeta = np.atleast_1d(art.arrays["damping_ratio"])
            energy = np.asarray(art.arrays.get("energy_fractions", np.full((s.size, 3), np.nan)),
                                dtype=float).reshape(s.size, 3)
            wake_states = int(art.meta["n_wake_states"]) if "n_wake_states" in art.meta else None
            for i in range(s.size):
                eig_rows.append({**point, "pitch_deg": labels["pitch_deg"], "method": labels["method"],
                                 "n_modes": labels["n_modes"],
                                 "static_correction": bool(labels["static_correction"]), "mode": modes[i],
                                 "real_per_rev": float(s[i].real), "imag_per_rev": float(s[i].imag),
                                 "damping_ratio": float(zeta[i]), "order": int(order[i]),
                                 **{f"{family}_energy_fraction": float(energy[i, k])
                                    for k, family in enumerate(("lag", "flap", "torsion"))},
                                 "n_wake_states": wake_states})
        elif task.stage == "flutter":
            crit = float(art.arrays["critical_pitch"])
            flutter_rows.append({**point, "method": labels["method"], "n_modes": labels["n_modes"],
                                 "mode": labels["mode"],
                                 "critical_pitch_deg": math.degrees(crit) if math.isfinite(crit) else math.nan,
                                 "configuration": labels["configuration"], **_onset_columns(art.meta)})
        elif task.stage == "response" and is_available(art):
            psi = art.arrays["psi"]
            frame = {"pitch_deg": labels["pitch_deg"], "method": labels["method"],
                     "n_modes": labels["n_modes"]}
            if "q" in art.arrays:
                histories.append(({**point, **frame, "static_correction": bool(labels.get("static_correction"))},
                                  np.asarray(psi), np.asarray(art.arrays["q"])))
            for j in range(psi.size):
                response_rows.append({**frame, "psi_deg": math.degrees(float(psi[j])),
                                      "tip_lag": float(art.arrays["tip_lag"][j]),
                                      "tip_flap": float(art.arrays["tip_flap"][j]),
                                      "tip_torsion_deg": math.degrees(float(art.arrays["tip_torsion"][j])),
                                      **point})
        method_specific = task.stage in ("eigen", "response") or (task.stage == "flutter"
                                                                    and labels.get("aero_model") == "panel3d")
        group = (task.stage, labels.get("method", "direct") if method_specific else "shared",
                 int(labels.get("n_modes", 0)) if method_specific else 0, labels.get("aero_model"))
        if task.stage in ("mrom", "band_basis"):      # the basis belongs to its reduced method
            group = (task.stage, labels.get("basis", "mrom"), 0, labels.get("aero_model"))
        timing = store.timing(task.stage, task.key)
        entry = cpu.setdefault(group, {"cpu_s": 0.0, "wall_s": 0.0, "n_tasks": 0})
        task_cpu = {"cpu_s": float(timing.get("cpu_s", math.nan))}
        entry["cpu_s"] += task_cpu["cpu_s"]
        entry["wall_s"] += float(timing.get("wall_s", math.nan))
        entry["n_tasks"] += 1
        if task.stage == "response" and "march_cpu_s" in art.meta:
            task_cpu["march_cpu_s"] = float(art.meta["march_cpu_s"])
            entry["march_cpu_s"] = entry.get("march_cpu_s", 0.0) + task_cpu["march_cpu_s"]
        if method_specific:
            # the sweep point of the task, to compare a method with the direct wake at the same points
            where = (task.stage, *(labels.get(name) for name in _POINT), labels.get("pitch_deg"), labels.get("mode"))
            entry.setdefault("points", []).append(where)
            if group[1] == "direct":
                at = direct_cpu.setdefault(where, {"cpu_s": 0.0, "march_cpu_s": 0.0})
                for name, value in task_cpu.items():
                    at[name] += value
    cpu_rows = [{"stage": s, "method": m, "n_modes": n, **v, "aero_model": a} for (s, m, n, a), v in cpu.items()]
    _ratios_to_direct(cpu_rows, direct_cpu)
    _range_states(flutter_rows, eig_rows)
    eigenvalues = _frame(eig_rows, EIGEN_COLUMNS)
    if "n_wake_states" in eigenvalues:   # an integer column, empty for strip theory (not 384.0 beside NaN)
        eigenvalues["n_wake_states"] = eigenvalues["n_wake_states"].astype("Int64")
    return {"equilibrium": _frame(eq_rows, EQUILIBRIUM_COLUMNS),
            "eigenvalues": eigenvalues,
            "flutter_boundary": _frame(flutter_rows, FLUTTER_COLUMNS),
            "time_response": _frame(response_rows, RESPONSE_COLUMNS),
            "cpu_time": _frame(cpu_rows, CPU_COLUMNS),
            "response_fit": _frame(_response_fit_rows(histories, eig_rows), RESPONSE_FIT_COLUMNS),
            "reduced_wake_error": _frame(_reduced_wake_rows(eig_rows, response_rows), REDUCED_ERROR_COLUMNS)}


def _onset_columns(meta: Mapping[str, Any]) -> dict[str, Any]:
    """How the 3-D flutter search found its onset (``pipeline.stages.flutter``): ``onset_kind`` "crossing" or
    "jump" (Re s jumps across zero: a critical pitch, but no root passes through neutral stability), empty when
    no onset was found and for strip theory; the narrowest bracket the search holds [deg] and Re s at its ends
    [per rev]; ``search_note``, the search's reason when it found no onset or a jump."""
    bracket = list(meta.get("onset_bracket_deg", [math.nan, math.nan]))
    real = list(meta.get("onset_real_per_rev", [math.nan, math.nan]))
    return {"onset_kind": str(meta.get("onset_kind", "")),
            "onset_bracket_low_deg": float(bracket[0]), "onset_bracket_high_deg": float(bracket[1]),
            "real_below_per_rev": float(real[0]), "real_above_per_rev": float(real[1]),
            "search_note": str(meta.get("reason", ""))}


def _range_states(flutter_rows, eig_rows) -> None:
    """Add ``swept_range_state`` to each flutter row: what the family's first root does over the swept pitch
    grid (eigenvalues of the same point, method and n_modes): "crossing" (a critical pitch was found),
    "stable" / "unstable" (Re s < 0 / > 0 at every grid pitch: an empty critical pitch means either), "mixed"
    (the sign changes on the grid but no crossing was found), "" (no roots of that family on the grid)."""
    signs: dict[tuple, list[float]] = {}
    for r in eig_rows:
        if int(r["order"]) == 1 and r["imag_per_rev"] >= 0:
            key = tuple(r[name] for name in _POINT) + (r["method"], int(r["n_modes"]), r["mode"])
            signs.setdefault(key, []).append(float(r["real_per_rev"]))
    for row in flutter_rows:
        real = signs.get(tuple(row[name] for name in _POINT) + (row["method"], int(row["n_modes"]), row["mode"]), [])
        if math.isfinite(row["critical_pitch_deg"]):
            state = "crossing"
        elif not real:
            state = ""
        elif max(real) < 0:
            state = "stable"
        elif min(real) > 0:
            state = "unstable"
        else:
            state = "mixed"
        row["swept_range_state"] = state


def _reduced_wake_rows(eig_rows, response_rows) -> list[dict[str, Any]]:
    """Per reduced wake (method, n_modes) and point: the worst |Re s - Re s_direct| [per rev] and
    |Im s / Im s_direct - 1| over the structural roots both label alike, and, where both have a time history,
    max |x - x_direct| / max |x_direct| of each tip component over the march (the issue-6 criteria)."""
    point_keys = ("aero_model", "configuration", "omega_v", "omega_w", "omega_phi", "pitch_deg")
    eig = pd.DataFrame(eig_rows)
    if not len(eig) or "method" not in eig:
        return []
    resp = pd.DataFrame(response_rows)
    rows = []
    for key, group in eig[eig["method"] != "direct"].groupby([*point_keys, "method", "n_modes"], dropna=False,
                                                              sort=False):
        point = dict(zip((*point_keys, "method", "n_modes"), key))
        at = np.ones(len(eig), dtype=bool)
        for k in point_keys:
            at &= (eig[k] == point[k]) | (eig[k].isna() & pd.isna(point[k]))
        direct = eig[at & (eig["method"] == "direct")].set_index(["mode", "order"])
        reduced = group.set_index(["mode", "order"])
        common = direct.index.intersection(reduced.index)
        if not len(common):
            continue
        d_re = (reduced.loc[common, "real_per_rev"] - direct.loc[common, "real_per_rev"]).abs()
        d_im = (reduced.loc[common, "imag_per_rev"] / direct.loc[common, "imag_per_rev"] - 1).abs()
        worst = d_re.idxmax()
        row = {**point, "n_roots": int(len(common)), "max_real_error_per_rev": float(d_re.max()),
               "max_frequency_rel_error": float(d_im.max()), "worst_root": f"{worst[0]}{worst[1]}",
               "tip_lag_error": math.nan, "tip_flap_error": math.nan, "tip_torsion_error": math.nan}
        if len(resp):
            sel = np.ones(len(resp), dtype=bool)
            for k in point_keys:
                if k in resp:
                    sel &= (resp[k] == point[k]) | (resp[k].isna() & pd.isna(point[k]))
            ref = resp[sel & (resp["method"] == "direct")].sort_values("psi_deg")
            red = resp[sel & (resp["method"] == point["method"]) & (resp["n_modes"] == point["n_modes"])]
            red = red.sort_values("psi_deg")
            if len(ref) and len(ref) == len(red):
                for column, name in (("tip_lag", "tip_lag_error"), ("tip_flap", "tip_flap_error"),
                                     ("tip_torsion_deg", "tip_torsion_error")):
                    peak = np.abs(ref[column].to_numpy()).max()
                    diff = np.abs(red[column].to_numpy() - ref[column].to_numpy()).max()
                    row[name] = float(diff / peak) if peak > 0 else math.nan
        rows.append(row)
    return rows


def _response_fit_rows(histories, eig_rows) -> list[dict[str, Any]]:
    """Roots fitted to each time history (matrix pencil on q, first revolution dropped) next to the eigen
    roots of the same point and wake model: the check that the march and the eigenanalysis agree."""
    from rotorcore.modal_fit import fit_exponentials

    rows = []
    for frame, psi, q in histories:
        if psi.size < 3:
            continue
        dpsi = float(psi[1] - psi[0])
        skip = int(round(2 * math.pi / dpsi))
        try:
            fit = fit_exponentials(q[skip:], dpsi, order=FIT_ORDER)
        except ValueError:
            continue
        keys = ("pitch_deg", "method", "n_modes", "static_correction", *_POINT)
        for root in eig_rows:
            if any(root.get(k) != frame.get(k) for k in keys):
                continue
            s = complex(root["real_per_rev"], root["imag_per_rev"])
            f = fit.s[fit.nearest(s)]
            rows.append({**{k: frame.get(k) for k in keys}, "mode": root["mode"], "order": root["order"],
                         "real_per_rev": s.real, "imag_per_rev": s.imag,
                         "fit_real_per_rev": float(f.real), "fit_imag_per_rev": float(f.imag),
                         "real_rel_error": abs(f.real - s.real) / max(abs(s.real), 1e-12),
                         "imag_rel_error": abs(f.imag - s.imag) / max(abs(s.imag), 1e-12),
                         "fit_residual": fit.residual})
    return rows


# ----------------------------------------------------------------------------------------------- files

def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def report_is_current(study_dir: Path, key: str) -> bool:
    try:
        stamp = json.loads((study_dir / STAMP).read_text())
    except (OSError, ValueError):
        return False
    if stamp.get("key") != key:
        return False
    return all((study_dir / name).is_file() and _sha256(study_dir / name) == digest
               for name, digest in stamp.get("files", {}).items())


def write_report(plan: Plan, store: ArtifactStore, study_dir: Path, study_name: str, key: str,
                 summary: dict[str, Any]) -> list[Path]:
    """Write the CSV tables, PNG figures, metrics.json and report.md; return the files written."""
    study_dir.mkdir(parents=True, exist_ok=True)
    tables = build_tables(plan, store)
    written: list[Path] = []
    for name, frame in tables.items():
        path = study_dir / f"{name}.csv"
        atomic_write_bytes(path, frame.to_csv(index=False, lineterminator="\n").encode())
        written.append(path)
    from . import figures

    all_figures, figure_files = figures.write_figures(tables, study_dir)
    written += all_figures
    hover_cfg = summary.get("config", {}).get("hover")
    hover_tables = None
    if hover_cfg is not None and plan.by_stage("hover"):
        from . import hover_report
        from .stages._panel import thickness_ratio

        airfoil = (summary.get("config", {}).get("aero") or {}).get("airfoil")
        hover_tables = hover_report.build_hover_tables(plan, store, hover_cfg, thickness_ratio(airfoil))
        for name, frame in hover_tables.items():
            path = study_dir / f"{name}.csv"
            atomic_write_bytes(path, frame.to_csv(index=False, lineterminator="\n").encode())
            written.append(path)
        hover_files = hover_report.write_hover_figures(hover_tables, study_dir, hover_cfg,
                                                       thickness_ratio(airfoil))
        written += hover_files
        figure_files = figure_files + hover_files
    metrics = _metrics(tables)
    path = study_dir / "metrics.json"
    atomic_write_bytes(path, (json.dumps(metrics, indent=1, sort_keys=True) + "\n").encode())
    written.append(path)
    path = study_dir / "report.md"
    mrom_tables = None
    if plan.by_stage("mrom_error"):
        from . import mrom_report

        mrom_tables = mrom_report.build_mrom_tables(plan, store)
        csv_path = study_dir / "mrom_error.csv"
        atomic_write_bytes(csv_path, mrom_tables["mrom_error"].to_csv(index=False, lineterminator="\n").encode())
        written.append(csv_path)
        mrom_files = mrom_report.write_mrom_figures(mrom_tables, study_dir)
        written += mrom_files
        figure_files = figure_files + mrom_files
    attribution_table = None
    if plan.by_stage("attribution"):
        from . import attribution_report

        attribution_table = attribution_report.build_table(plan, store)
        csv_path = study_dir / "attribution.csv"
        atomic_write_bytes(csv_path, attribution_table.to_csv(index=False, lineterminator="\n").encode())
        written.append(csv_path)
        attribution_files = attribution_report.write_figure(attribution_table, study_dir)
        written += attribution_files
        figure_files = figure_files + attribution_files
    sharpe_lines = []
    sharpe_cfg = summary.get("config", {}).get("sharpe")
    if sharpe_cfg is not None:
        sharpe_files, sharpe_lines = _write_sharpe(tables, study_dir, sharpe_cfg)
        written += sharpe_files
        figure_files = figure_files + [f for f in sharpe_files if f.suffix == ".png"]
    from . import paper_comparison

    comparison = paper_comparison.build(tables, summary.get("config"))
    csv_path = study_dir / "paper_comparison.csv"
    if not comparison.empty:
        atomic_write_bytes(csv_path, comparison.to_csv(index=False, lineterminator="\n").encode())
        written.append(csv_path)
    else:
        csv_path.unlink(missing_ok=True)          # from an earlier run of this study with the paper's blades
    text = _markdown(study_name, tables, figure_files, summary)
    if not comparison.empty:
        head, sep, tail = text.partition("## Figures")
        text = head + "\n".join(paper_comparison.markdown(comparison)) + "\n" + sep + tail
    if sharpe_lines:
        head, sep, tail = text.partition("## Figures")
        text = head + "\n".join(sharpe_lines) + "\n" + sep + tail
    unstable = (_failure_lines(plan, store) + _unstable_wakes(plan, store)
                + _unconverged_wakes(plan, store) + _rollup_station_steps(plan, store))
    if unstable:
        head, sep, tail = text.partition("## Figures")
        text = head + "\n".join(unstable) + "\n\n" + sep + tail
    if mrom_tables is not None:
        head, sep, tail = text.partition("## Figures")
        text = head + "\n".join(mrom_report.markdown(mrom_tables)) + "\n" + sep + tail
    if attribution_table is not None:
        from . import attribution_report

        head, sep, tail = text.partition("## Figures")
        text = head + "\n".join(attribution_report.markdown(attribution_table)) + "\n" + sep + tail
    if hover_tables is not None:
        from . import hover_report

        head, sep, tail = text.partition("## Figures")
        text = head + "\n".join(hover_report.markdown(hover_tables)) + "\n" + sep + tail
    atomic_write_bytes(path, text.encode())
    written.append(path)
    stamp = {"key": key, "files": {p.name: _sha256(p) for p in written}}
    atomic_write_bytes(study_dir / STAMP, (json.dumps(stamp, indent=1, sort_keys=True) + "\n").encode())
    return written


def _write_sharpe(tables: dict[str, pd.DataFrame], study_dir: Path,
                  sharpe_cfg: dict[str, Any]) -> tuple[list[Path], list[str]]:
    """``sharpe_correlation.csv`` and ``.png`` and the report section: the measured lag damping (read again
    from the CSV, which must still be the file the study was configured with) against the computed roots."""
    import matplotlib.pyplot as plt

    from . import sharpe
    from .figures import _METADATA

    path = sharpe_cfg["measured_damping_csv"]
    if sharpe.file_digest(path) != sharpe_cfg["measured_sha256"]:
        raise RuntimeError(f"sharpe.measured_damping_csv: {path} changed while the study ran; run it again")
    rpm = sharpe_cfg.get("rotor_speed_rpm")
    measured = sharpe.read_measured_damping(path, rpm)
    correlation = sharpe.correlation_table(tables["eigenvalues"], measured, rpm)
    summary = sharpe.summary_table(correlation)
    csv_path = study_dir / "sharpe_correlation.csv"
    atomic_write_bytes(csv_path, correlation.to_csv(index=False, lineterminator="\n").encode())
    fig = sharpe.figure(tables["eigenvalues"], measured, sharpe_cfg.get("blade_properties") or {}, Path(path).name)
    png = study_dir / "sharpe_correlation.png"
    fig.savefig(png, dpi=110, metadata=_METADATA)
    plt.close(fig)
    return [csv_path, png], sharpe.markdown(correlation, summary, path)


def _unstable_wakes(plan: Plan, store: ArtifactStore) -> list[str]:
    """Markdown lines naming the pitches whose rigid-geometry wake-only system has a multiplier |z| >= 1."""
    rows = []
    for task in plan.by_stage("mrom"):
        try:
            radius = float(store.read(task.stage, task.key).meta.get("max_abs_multiplier", math.nan))
        except (OSError, CorruptArtifact):
            continue
        if radius >= 1.0:
            rows.append((task.labels.get("pitch_deg"), task.labels.get("basis", "mrom"), radius))
    if not rows:
        return []
    seen = sorted({(p, round(r, 6)) for p, _, r in rows})     # one line per pitch (both bases agree)
    return ["## Warning: unstable wake-only system", "",
            "At these collectives the rigid-blade wake-only system (Eq. 8) has a multiplier outside the unit "
            "circle: the accumulated last wake row (wake.last_row_decay) feeds back on itself through the body "
            "more strongly than it decays. The direct wake then carries a slowly growing spurious wake root "
            "(|z|^n over the time response); the structural roots tracked here are not affected by it, but time "
            "responses at these pitches are. wake.last_row_margin (default 5e-4) raises the decay per geometry "
            "until |z| <= 1 - margin; it is off (null) in this run, or its geometry-wise check missed this "
            "multiplier.", "",
            *[f"- θ = {p:g}°: max |z| = {r:.6f}" for p, r in seen]]


def unconverged_equilibria(plan: Plan, store: ArtifactStore) -> list[dict[str, Any]]:
    """The equilibrium points whose Newton solve failed (stored as not available, ``converged = False`` in
    equilibrium.csv): per point its labels (aero_model, configuration, omega_v, omega_w, omega_phi, pitch_deg)
    and the solver's ``reason``, in plan order.  Their downstream stages (linearisation, roots, response) have
    nothing to rest on and are absent from the tables."""
    return _listed_tasks(plan, store, "equilibrium", lambda art: not is_available(art), ("pitch_deg",))


def stopped_flutter_searches(plan: Plan, store: ArtifactStore) -> list[dict[str, Any]]:
    """The 3-D flutter searches that stopped inside their bracket because the root continuation lost the root
    (``search_stopped`` in the flutter artifact; empty critical pitch): per search its point labels, method,
    n_modes, mode and the search's ``reason`` (the pitch and the bracket so far), in plan order."""
    return _listed_tasks(plan, store, "flutter", lambda art: bool(art.meta.get("search_stopped")),
                         ("method", "n_modes", "mode"))


def lost_roots(plan: Plan, store: ArtifactStore) -> list[dict[str, Any]]:
    """The 3-D eigen results with structural roots the continuation lost (``lost_roots`` in the eigen
    artifact; those roots are absent from eigenvalues.csv): per result its point labels, pitch_deg, method,
    n_modes and a ``reason`` naming each lost root, in plan order."""
    def reason(art):           # the continuation's message names the root; any other gets the root in front
        return "; ".join(r["reason"] if f"{r['mode']} #{r['order']}" in r["reason"]
                         else f"{r['mode']} #{r['order']}: {r['reason']}" for r in art.meta["lost_roots"])

    return _listed_tasks(plan, store, "eigen", lambda art: bool(art.meta.get("lost_roots")),
                         ("pitch_deg", "method", "n_modes"), reason=reason)


def _listed_tasks(plan: Plan, store: ArtifactStore, stage: str, picked, labels, reason=None) -> list[dict[str, Any]]:
    """The stored results of ``stage`` for which ``picked(artifact)`` holds, in plan order: the point labels,
    the task's ``labels`` and ``reason(artifact)`` (default the artifact's ``reason``).  Missing or corrupt
    artifacts are skipped."""
    out = []
    for task in plan.by_stage(stage):
        try:
            art = store.read(task.stage, task.key)
        except (OSError, CorruptArtifact):
            continue
        if picked(art):
            out.append({**{name: task.labels.get(name) for name in (*_POINT, *labels)},
                        "reason": reason(art) if reason else str(art.meta.get("reason", "no reason stored"))})
    return out


def describe_point(point: Mapping[str, Any]) -> str:
    """One sweep point as the tables label it, e.g. ``strip2d, rotor, omega_v=0.7, pitch_deg=4``."""
    parts = [str(point[k]) for k in ("aero_model", "configuration") if point.get(k) not in (None, "")]
    parts += [f"{k}={point[k]:g}" for k in ("omega_v", "pitch_deg") if isinstance(point.get(k), (int, float))]
    if point.get("method") not in (None, ""):
        parts.append(f"{point['method']}" + (f" {point['n_modes']}" if point.get("method") != "direct" else ""))
    if point.get("mode") not in (None, ""):
        parts.append(f"{point['mode']}")
    return ", ".join(parts)


def _failure_lines(plan: Plan, store: ArtifactStore) -> list[str]:
    """report.md warning sections for the points that did not converge or lost a root (each with
    describe_point and its reason); empty when there are none."""
    kinds = ((unconverged_equilibria, "equilibrium", "equilibrium not converged",
              "{n} of {total} equilibrium solutions failed (rows with converged = False in equilibrium.csv; no "
              "roots or responses there). Raise solver.equilibrium_max_iter or lower solver.continuation_step_deg, "
              "or leave the pitch out."),
             (lost_roots, "eigen", "structural roots lost by the continuation",
              "At {n} of {total} eigen points the continuation in the coupling "
              "(rotorcore.coupled.track_structural_roots) lost a root; that root is absent from eigenvalues.csv "
              "there, the others are computed as usual (so far seen only with reduced wakes on coarse wakes; "
              "compare the direct wake at the same point)."))
    lines: list[str] = []
    for reader, stage, title, text in kinds:
        points = reader(plan, store)
        if points:
            lines += [f"## Warning: {title}", "", text.format(n=len(points), total=len(plan.by_stage(stage))), "",
                      *[f"- {describe_point(p)}: {p['reason']}" for p in points], ""]
    return lines


def _unconverged_wakes(plan: Plan, store: ArtifactStore) -> list[str]:
    """Markdown lines naming the hover wakes (geometry stage) whose C_T iteration missed its tolerance."""
    rows = set()
    for task in plan.by_stage("geometry"):
        try:
            meta = store.read(task.stage, task.key).meta
        except (OSError, CorruptArtifact):
            continue
        if not meta.get("wake_converged", True):
            rows.add((task.labels.get("pitch_deg"), meta.get("wake_model", "?"), int(meta.get("n_wake_iterations", 0))))
    if not rows:
        return []
    return ["## Warning: hover wake not converged", "",
            "The hover wake iteration (rotorcore.aero.bem.hover_prescribed_wake / hover_free_wake) stopped without "
            "meeting its C_T tolerance at these collectives; their results rest on the last wake iterate.", "",
            *[f"- θ = {p:g}°, {m} wake, {n} panel solutions" for p, m, n in sorted(rows, key=str)], ""]


def _rollup_station_steps(plan: Plan, store: ArtifactStore) -> list[str]:
    """Markdown lines naming the grid collectives between which the whole-line Betz roll-up station of the hover
    wake (geometry stage, ``wake.rollup_station=integer``) changes: the wake, and every 3-D result on it, steps
    there.  Empty when it never changes, or with ``wake.rollup_station=smooth``."""
    runs: dict[tuple, list] = {}
    for task in plan.by_stage("geometry"):
        wake = task.config.get("wake") or {}
        if wake.get("rollup_station") not in (None, "integer") or task.labels.get("pitch_deg") is None:
            continue
        try:
            meta = store.read(task.stage, task.key).meta
        except (OSError, CorruptArtifact):
            continue
        group = tuple(sorted((k, str(v)) for k, v in task.labels.items() if k != "pitch_deg"))
        runs.setdefault(group, []).append((float(task.labels["pitch_deg"]), meta.get("rollup_station"),
                                           str(meta.get("wake_model", "?"))))
    steps = set()
    for rows in runs.values():
        rows = sorted(set(rows), key=lambda r: r[0])
        steps.update((p0, s0, p1, s1, m) for (p0, s0, m), (p1, s1, _) in zip(rows, rows[1:]) if s0 != s1)
    if not steps:
        return []

    def name(station):
        return "tip line only" if station is None else f"{float(station):g}"

    return ["## Note: Betz roll-up station steps", "",
            "The hover wake's roll-up starts at a whole trailed line (wake.rollup_station=integer, the default), "
            "which changes between these collectives; the wake, and every 3-D load and root on it, steps there "
            "(the size of the step on the Table-1 blade: docs/VALIDATION.md, wake.rollup_station). "
            "wake.rollup_station=smooth makes the station fractional and the wake smooth in the collective.", "",
            *[f"- θ = {p0:g}° -> {p1:g}°: station {name(s0)} -> {name(s1)} ({m} wake)"
              for p0, s0, p1, s1, m in sorted(steps, key=lambda r: (r[4], r[0]))], ""]


def _short_reduced_wakes(eigenvalues: pd.DataFrame) -> list[str]:
    """Markdown lines naming the reduced wakes (method, n_modes) that have fewer states than the n_modes asked
    for: a count above what the wake has keeps all of its modes, and the rows still carry the count asked for."""
    if not len(eigenvalues) or "n_wake_states" not in eigenvalues:
        return []
    reduced = eigenvalues[(eigenvalues["method"] != "direct") & eigenvalues["n_wake_states"].notna()]
    short = reduced[reduced["n_wake_states"].astype(float) < reduced["n_modes"].astype(float)]
    if not len(short):
        return []
    states = short.groupby(["method", "n_modes"])["n_wake_states"].agg(["min", "max"])
    return ["## Note: reduced wakes with fewer states than asked", "",
            "These reduced wakes have fewer states than their n_modes (`n_wake_states` in `eigenvalues.csv`): the "
            "wake has no more modes to keep, or the basis no more than that many independent ones, and the rows "
            "carry the count asked for.", "",
            *[f"- {method} {int(n)}: {int(lo)}" + (f"-{int(hi)}" if hi != lo else "") + " states"
              for (method, n), (lo, hi) in states.iterrows()], ""]


def _metrics(tables: dict[str, pd.DataFrame]) -> dict[str, Any]:
    eq, eig = tables["equilibrium"], tables["eigenvalues"]
    lag = eig[(eig["mode"] == "lag") & (eig["order"] == 1)] if len(eig) and "order" in eig else eig.iloc[0:0]
    crit = tables["flutter_boundary"]["critical_pitch_deg"].dropna() if len(tables["flutter_boundary"]) else []
    cpu = tables["cpu_time"]
    ratios = {}
    if len(cpu) and "march_ratio_to_direct" in cpu:
        for _, row in cpu[(cpu["stage"] == "response") & cpu["march_ratio_to_direct"].notna()].iterrows():
            ratios[f"{row['method']}_{int(row['n_modes'])}"] = float(row["march_ratio_to_direct"])
    return {"n_equilibria": int(len(eq)), "n_converged": int(eq["converged"].sum()) if len(eq) else 0,
            "max_tip_flap": float(eq["tip_flap"].max()) if len(eq) else None,
            "min_lag_damping_per_rev": float(-lag["real_per_rev"].max()) if len(lag) else None,
            "lowest_critical_pitch_deg": float(min(crit)) if len(crit) else None,
            **({"response_march_cpu_ratio_to_direct": ratios} if ratios else {})}


#: reduced_wake_error.csv up to this many rows goes into report.md whole; longer, as one row per reduced wake
REDUCED_TABLE_ROWS = 24


def _reduced_wake_summary(reduced: pd.DataFrame) -> pd.DataFrame:
    """One row per (configuration, omega_v, method, n_modes) of ``reduced_wake_error.csv``: the pitch range, the
    worst real-part error and its pitch, the worst frequency error, how many points meet 0.002 per rev and 2 %,
    and the worst tip-history errors (where histories were computed)."""
    keys = [k for k in ("configuration", "omega_v", "method", "n_modes") if k in reduced.columns]
    rows = []
    for key, g in reduced.groupby(keys, sort=False, dropna=False):
        real = g["max_real_error_per_rev"].astype(float)
        freq = g["max_frequency_rel_error"].astype(float)
        ok = (real <= 0.002) & (freq <= 0.02)
        pitches = g["pitch_deg"].astype(float)
        row = dict(zip(keys, key if isinstance(key, tuple) else (key,)))
        row.update(pitch_range_deg=f"{pitches.min():g}-{pitches.max():g}" if len(g) > 1 else f"{pitches.iloc[0]:g}",
                   max_real_error_per_rev=float(real.max()) if real.notna().any() else math.nan,
                   at_pitch_deg=float(pitches[real.idxmax()]) if real.notna().any() else math.nan,
                   max_frequency_rel_error=float(freq.max()) if freq.notna().any() else math.nan,
                   within_criterion=f"{int(ok.sum())} of {len(g)}")
        for name in ("tip_lag_error", "tip_flap_error", "tip_torsion_error"):
            if name in g.columns:
                values = g[name].astype(float)
                row[name] = float(values.max()) if values.notna().any() else math.nan
        rows.append(row)
    return pd.DataFrame(rows)


def _md_table(frame: pd.DataFrame, columns: Iterable[str]) -> str:
    columns = [c for c in columns if c in frame.columns]
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    for _, row in frame.iterrows():
        cells = []
        for c in columns:
            v = row[c]
            cells.append("" if isinstance(v, float) and math.isnan(v) else
                         (f"{v:.4g}" if isinstance(v, float) else str(v)))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _key_results(tables: dict[str, pd.DataFrame]) -> pd.DataFrame:
    """Per configuration: deflections at the highest converged pitch and first-lag-mode damping range."""
    eq, eig = tables["equilibrium"], tables["eigenvalues"]
    rows = []
    if not len(eq):
        return pd.DataFrame(rows)
    converged = eq[eq["converged"].astype(bool)]
    groups = [(key, group) for key, group in converged.groupby(_POINT, sort=False)]
    if len(eig):
        # a configuration whose steady state is another's (blade-velocity variants share one equilibrium per
        # pitch, listed under the first configuration): the deflections of that blade's equilibrium
        own = list(groups)
        seen = {key for key, _ in own}
        direct = eig[eig["method"] == "direct"]
        for key, _ in direct.groupby(_POINT, sort=False):
            if key in seen:
                continue
            same = [g for k, g in own if k[0] == key[0] and k[2:] == key[2:]]
            if len(same) == 1:
                groups.append((key, same[0].assign(configuration=key[1])))
    for _, group in groups:
        top = group.loc[group["pitch_deg"].idxmax()]
        row = {name: top[name] for name in ("aero_model", "configuration", "omega_v", "omega_w", "omega_phi")}
        row.update({"pitch_deg": top["pitch_deg"], "tip_flap": top["tip_flap"], "tip_lag": top["tip_lag"],
                    "tip_torsion_deg": top["tip_torsion_deg"], "thrust_coefficient": top["thrust_coefficient"]})
        if len(eig):
            lag = eig[(eig["mode"] == "lag") & (eig["order"] == 1) & (eig["method"] == "direct")]
            for name in ("aero_model", "configuration", "omega_v", "omega_w", "omega_phi"):
                lag = lag[lag[name] == top[name]]
            if len(lag):
                row["min_lag_damping"] = float((-lag["real_per_rev"]).min())
                row["at_pitch_deg"] = float(lag.loc[(-lag["real_per_rev"]).idxmin(), "pitch_deg"])
        rows.append(row)
    return pd.DataFrame(rows)


def _table_names(study_parts) -> list[str]:
    """The CSV tables a study writes: the common ones, then those of its hover part."""
    names = list(TABLES)
    if "hover" in study_parts:
        from .hover_report import HOVER_TABLES

        names += list(HOVER_TABLES)
    return names


def _markdown(study_name: str, tables: dict[str, pd.DataFrame], figure_files: list[Path],
              summary: dict[str, Any]) -> str:
    eq = tables["equilibrium"]
    study_parts = ((summary.get("config") or {}).get("parts") or {}).get("parts", ["aeroelastic"])
    hover_only = list(study_parts) == ["hover"]
    if not hover_only:
        scope = (f"Aerodynamic model(s): {', '.join(sorted(set(eq['aero_model']))) if len(eq) else '-'}; "
                 f"{len(eq)} equilibrium points ({int(eq['converged'].sum()) if len(eq) else 0} converged), ")
    else:                       # e.g. caradonna_tung: the rigid-rotor hover part alone
        scope = ("Parts: hover, the rigid rotor alone (no aeroelastic part: the blade tables `equilibrium.csv`, "
                 "`eigenvalues.csv`, ... are empty); ")
    signs = ("Signs: lag (lead +), flap (up +), torsion (nose-up +); deflections divided by R; eigenvalues "
             "per rev; lag damping = -Re(s)/Omega (positive = stable)." if not hover_only else
             "Signs: collective and precone nose-up / flap-up positive; C_T = T / (rho pi R^2 (Omega R)^2).")
    parts = [f"# Study `{study_name}`", "",
             scope + f"{summary.get('n_tasks', 0)} stage results.", "", signs, "",
             "Tables (CSV, read with `pipeline.analysis.load_results`): " +
             ", ".join(f"`{name}.csv`" for name in _table_names(study_parts)) + ".", ""]
    config = summary.get("config", {})
    if config:
        parts += ["## Configuration", ""]
        for group, values in config.items():
            text = ", ".join(f"{k}={v}" for k, v in values.items()) if isinstance(values, dict) else str(values)
            parts.append(f"- **{group}**: {text}")
        parts.append("")
    key_results = _key_results(tables)
    if len(key_results):
        parts += ["## Key results", "",
                  "Deflections at the highest converged pitch; least damping of the first lag mode "
                  "(-Re s, per rev) over the sweep and the pitch where it occurs.", "",
                  _md_table(key_results, list(key_results.columns)), ""]
    parts += _short_reduced_wakes(tables["eigenvalues"])
    flutter = tables["flutter_boundary"]
    if len(flutter):
        parts += ["## Flutter boundary", "",
                  "Critical collective pitch (empty: no zero crossing of the damping in the swept range; "
                  "`swept_range_state` then says whether that root is stable or unstable at every swept pitch).",
                  "", _md_table(flutter, ["aero_model", "configuration", "omega_v", "omega_w", "omega_phi", "method",
                                          "n_modes", "mode", "critical_pitch_deg", "swept_range_state"]
                                    + (["onset_kind"] if "onset_kind" in flutter else [])), ""]
        stopped = flutter["critical_pitch_deg"].isna() & flutter["onset_bracket_low_deg"].notna() \
            if "onset_bracket_low_deg" in flutter else False      # a search that lost its root in the bracket
        noted = flutter[(flutter["onset_kind"] == "jump") | stopped] if "onset_kind" in flutter else flutter.iloc[:0]
        if len(noted):
            parts += ["Onsets that are not a continuous zero crossing, and searches that stopped "
                      "(`onset_kind`, `search_note` in `flutter_boundary.csv`):", ""]
            parts += [f"- {r.aero_model} omega {r.omega_v:g} / {r.omega_w:g} / {r.omega_phi:g}, {r.method} "
                      f"{int(r.n_modes)}, {r.mode}: {r.search_note}" for r in noted.itertuples()]
            parts.append("")
    fit = tables.get("response_fit")
    if fit is not None and len(fit):
        worst = fit.loc[fit.groupby(["pitch_deg", "method", "n_modes"])["real_rel_error"].idxmax()]
        parts += ["## Time response vs eigenvalues", "",
                  "Roots fitted to each time history (matrix pencil on the generalised coordinates, first "
                  "revolution dropped; `response_fit.csv`) against the eigen roots of the same wake model: "
                  "the root with the largest growth-rate error per history.", "",
                  _md_table(worst, ["pitch_deg", "method", "n_modes", "mode", "order", "real_per_rev",
                                    "fit_real_per_rev", "real_rel_error", "imag_rel_error"]), ""]
    reduced = tables.get("reduced_wake_error")
    if reduced is not None and len(reduced):
        parts += ["## Reduced wakes against the direct wake", "",
                  "Worst structural root (|d Re s| per rev, |d Im s| / Im s) and worst tip-history difference over "
                  "the march relative to the direct peak (`reduced_wake_error.csv`). `root_matched` reproduces the "
                  "direct roots by construction (rational interpolation at them): its check is the time history. "
                  "`band_balanced` is balanced on the blade's own inputs and loads in the band 0..mrom.band_per_rev.",
                  ""]
        columns = ["configuration", "omega_v", "pitch_deg", "method", "n_modes", "max_real_error_per_rev",
                   "max_frequency_rel_error", "worst_root", "tip_lag_error", "tip_flap_error", "tip_torsion_error"]
        if len(reduced) <= REDUCED_TABLE_ROWS:
            parts += [_md_table(reduced, columns), ""]
        else:
            parts += [f"{len(reduced)} sweep points: the worst over the pitches of each reduced wake here, every "
                      "point in the CSV. within_criterion: the points whose every structural root is within 0.002 "
                      "per rev in real part and 2 % in frequency of the direct wake's (issue 6's criterion).", "",
                      _md_table(_reduced_wake_summary(reduced),
                                ["configuration", "omega_v", "method", "n_modes", "pitch_range_deg",
                                 "max_real_error_per_rev", "at_pitch_deg", "max_frequency_rel_error",
                                 "within_criterion", "tip_lag_error", "tip_flap_error", "tip_torsion_error"]), ""]
    parts += ["## Figures", ""]
    for path in figure_files:
        parts += [f"![{path.stem}]({path.name})", ""]
    cpu = tables["cpu_time"]
    if len(cpu):
        parts += ["## CPU time", "", "Summed over the study's stage results when they were computed.", "",
                  _md_table(cpu, ["stage", "aero_model", "method", "n_modes", "n_tasks", "cpu_s", "wall_s",
                                  "ratio_to_direct", "direct_cpu_s", "march_cpu_s", "march_ratio_to_direct"]), "",
                  "ratio_to_direct: CPU time of the stage over that of the direct wake at the same sweep points "
                  "(same stage and model; direct_cpu_s); "
                  "march_*: the time march alone (paper Table 2).", ""]
    return "\n".join(parts)
