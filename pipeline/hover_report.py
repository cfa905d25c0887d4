"""Tables, figures and the report section of the rigid-rotor hover part (Caradonna-Tung, paper Figs 2-4).

Built from the ``hover`` and ``geometry`` artifacts only. Tables (tidy CSV):

- ``pressure.csv``: pitch_deg, r_over_R, surface (upper | lower), x_over_c, cp, wake_model, compressibility
  (Cp = p / (1/2 rho (Omega r)^2), referenced to the local section speed)
- ``sectional_loads.csv``: pitch_deg, r_over_R, normal_force_coefficient, chord_force_coefficient,
  moment_coefficient, wake_model, compressibility (blade 0, per strip, on 1/2 rho (Omega r)^2 c)
- ``thrust.csv``: pitch_deg, thrust_coefficient, torque_coefficient, wake_model, compressibility,
  measured_thrust_coefficient (C_T = T / (rho pi R^2 (Omega R)^2); measured where the reference has it),
  wake_converged (the hover wake iteration met its tolerance), rollup_station (first trailed station on the
  tip-vortex law of the prescribed roll-up wake the free wake starts from, 1-based; fractional with
  wake.rollup_station=smooth; empty: tip station only), wake_iterations and wake_last_change (iterations of
  the hover wake -- free-wake relaxation sweeps, or the prescribed wake's C_T iterations -- and how settled the
  wake is, beside wake_converged: for the free wake the relative C_T change of the last sweep, for the
  prescribed wake the relative change of its geometry's C_T one more fixed-point step would make,
  |max(C_T, floor) - C_w| / C_T with C_w the C_T the wake was built with and floor wake.min_thrust_coefficient),
  wake_window_change (free wake: the spread max - min of C_T over its last 3 sweeps over its smallest, what the
  ``wake.free_wake_stop=window`` rule holds below 0.5 %, beside the default "step" rule's per-sweep changes;
  empty for the prescribed wake)
- ``wake_geometry.csv``: wake_model, pitch_deg, blade, line (tip | root), age_deg, r_over_R, z_over_R
- ``pressure_error.csv``: per station/surface/model, the RMS and max |Cp_computed - Cp_measured| at the taps;
  ``rms_error_2d_potential``: the same RMS for exact 2-D potential flow about the blade section (aero.airfoil)
  at the measured section normal force (``measured_normal_force``; empty if a surface has no taps;
  Prandtl-Glauert rows: the compressible section), independent of the 3-D model: what any potential-flow
  model could at best achieve at those taps. The experiment's tap at r/R = 0.80, upper, printed x/c = 0.00
  (Cp -0.375) is such a case: the nose of a lifting section has Cp ~ +0.6, so that one tap puts this floor at
  0.20 over both surfaces (0.06 without it)

Measured data are read from the CSV files named by ``hover.reference_cp`` / ``hover.reference_thrust``
(paths relative to the repository root; lines starting with # are provenance comments), matched to each
collective by ``theta_c_deg`` and, where the file has an ``M_tip`` column, to ``hover.tip_mach`` (rows of
another rotor speed are left out).
"""

from __future__ import annotations

import hashlib
import math
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

HOVER_TABLES = {
    "pressure": ["pitch_deg", "r_over_R", "surface", "x_over_c", "cp", "wake_model", "compressibility"],
    "sectional_loads": ["pitch_deg", "r_over_R", "normal_force_coefficient", "chord_force_coefficient",
                        "moment_coefficient", "wake_model", "compressibility"],
    "thrust": ["pitch_deg", "thrust_coefficient", "torque_coefficient", "wake_model", "compressibility",
               "measured_thrust_coefficient", "wake_converged", "rollup_station", "wake_iterations",
               "wake_last_change", "wake_window_change"],
    "wake_geometry": ["wake_model", "pitch_deg", "blade", "line", "age_deg", "r_over_R", "z_over_R"],
    "pressure_error": ["pitch_deg", "r_over_R", "surface", "wake_model", "compressibility", "n_taps",
                       "rms_error", "max_error", "rms_error_2d_potential"],
}
HOVER_FIGURES = ("cp_r068_r080", "cp_stations", "spanwise_loading", "thrust_vs_collective", "wake_geometry")
_METADATA = {"Software": None}
_COMPRESSIBILITY = ("none", "prandtl_glauert")


def resolve(path: str | None) -> Path | None:
    """``pipeline.config.resolve_reference_path``: absolute, or relative to the repository root."""
    from .config import resolve_reference_path

    return resolve_reference_path(path)


def reference_digests(hover_cfg: dict[str, Any]) -> dict[str, str]:
    """sha256 of each measured-data file (part of the report key, so new data re-render the report)."""
    out = {}
    for name in ("reference_cp", "reference_thrust"):
        path = resolve(hover_cfg.get(name))
        if path is not None:
            out[name] = hashlib.sha256(path.read_bytes()).hexdigest() if path.is_file() else "missing"
    return out


#: measured rows count for the study's operating point when their M_tip is within this of hover.tip_mach
#: (the Caradonna-Tung tables print M_tip to 3 decimals)
TIP_MACH_MATCH = 0.005


def read_reference(hover_cfg: dict[str, Any]) -> tuple[pd.DataFrame | None, pd.DataFrame | None]:
    """(measured Cp, measured C_T) of the study's operating point, or None where no file is named.

    Rows are later matched to each collective by ``theta_c_deg``.  A file that also has an ``M_tip`` column
    (the report's tables at several rotor speeds) keeps only the rows within TIP_MACH_MATCH of
    ``hover.tip_mach``: another tip Mach number is another test condition, not data for this one.  A row with no
    M_tip value is left out too (the shipped C_T file's figure-6 and -14 rows: the 1250 rpm value of figure 4,
    0.00459, is the one kept)."""
    frames = []
    tip_mach = hover_cfg.get("tip_mach")
    for name in ("reference_cp", "reference_thrust"):
        path = resolve(hover_cfg.get(name))
        frame = pd.read_csv(path, comment="#") if path is not None and path.is_file() else None
        if frame is not None and "M_tip" in frame.columns and tip_mach is not None:
            frame = frame[np.abs(frame["M_tip"].astype(float) - float(tip_mach)) <= TIP_MACH_MATCH]
            frame = frame.reset_index(drop=True)
        frames.append(frame)
    return frames[0], frames[1]


def measured_normal_force(cp: pd.DataFrame, station: float, closed: bool = True) -> float:
    """Section normal-force coefficient from the measured taps of one station: trapezoidal integral of
    (Cp_lower - Cp_upper) d(x/c).

    closed=True closes the section: the more forward of the two first taps is shared by both surfaces (the
    leading-edge tap) and both surfaces end at x/c = 1 with the mean of their last taps (one pressure at a sharp
    trailing edge).  This reproduces the data compilers' check values in the Caradonna-Tung CSV header at 0.50,
    0.68, 0.80 and 0.96 to 1e-4.  closed=False integrates the taps as they are.
    """
    rows = cp[np.isclose(cp["r_over_R"], station)]
    up = rows[rows["surface"] == "upper"].sort_values("x_over_c")
    lo = rows[rows["surface"] == "lower"].sort_values("x_over_c")
    if not len(up) or not len(lo):
        raise ValueError(f"measured_normal_force: r/R = {station:g} needs taps on both surfaces")
    xu, cu = up["x_over_c"].to_numpy(), up["Cp"].to_numpy()
    xl, cl = lo["x_over_c"].to_numpy(), lo["Cp"].to_numpy()
    if closed:
        if xu[0] <= xl[0]:
            xl, cl = np.r_[xu[0], xl], np.r_[cu[0], cl]
        else:
            xu, cu = np.r_[xl[0], xu], np.r_[cl[0], cu]
        te = 0.5 * (cu[-1] + cl[-1])
        xu, cu, xl, cl = np.r_[xu, 1.0], np.r_[cu, te], np.r_[xl, 1.0], np.r_[cl, te]
    return float(np.trapezoid(cl, xl) - np.trapezoid(cu, xu))


def potential_flow_cp(normal_force: float, mach: float, thickness_ratio: float = 0.12) -> Any:
    """Exact 2-D potential flow about the NACA 00xx section at the normal-force coefficient `normal_force`
    (incompressible for mach = 0, else Prandtl-Glauert: the incompressible section at c_n sqrt(1 - M^2), Cp
    scaled by 1 / sqrt(1 - M^2)).  Returns cp_at(x_over_c, upper) -> Cp."""
    from rotorcore.aero.section2d import naca00_section_at_normal_force

    beta = math.sqrt(1.0 - mach**2)
    section = naca00_section_at_normal_force(normal_force * beta, thickness_ratio, n_panels=400)
    return lambda x, upper: section.cp_at(x, upper) / beta


def build_hover_tables(plan, store, hover_cfg: dict[str, Any],
                       thickness_ratio: float = 0.12) -> dict[str, pd.DataFrame]:
    """The hover tables; thickness_ratio is the blade section's (aero.airfoil), for the 2-D potential floor."""
    measured_cp, measured_ct = read_reference(hover_cfg)
    tip_mach = float(hover_cfg.get("tip_mach") or 0.0)
    floors: dict[tuple, Any] = {}
    rows = {name: [] for name in HOVER_TABLES}
    wake_state = {}
    for task in plan.ordered():
        if task.stage not in ("hover", "geometry") or task.labels.get("configuration") != "hover":
            continue
        art = store.read(task.stage, task.key)
        pitch, wake_model = task.labels["pitch_deg"], task.labels["wake_model"]
        if task.stage == "geometry":
            history = np.asarray(art.arrays.get("thrust_history", np.zeros(0)), dtype=float)
            if wake_model == "prescribed":
                last_change = _prescribed_residual(float(art.arrays["thrust_coefficient"]),
                                                   art.meta.get("wake_thrust_coefficient"),
                                                   (task.config.get("wake") or {}).get("min_thrust_coefficient"))
                window_change = math.nan                 # a root search on C_T, not a relaxation
            else:
                last_change = (abs(history[-1] - history[-2]) / abs(history[-1])
                               if history.size > 1 and history[-1] != 0.0 else math.nan)
                window_change = _window_spread(history)
            wake_state[(pitch, wake_model)] = (bool(art.meta.get("wake_converged", True)),
                                               art.meta.get("rollup_station"), max(history.size - 1, 0),
                                               float(last_change), float(window_change))
            markers = np.asarray(art.arrays["markers"])
            dpsi = float(art.arrays["dpsi"])
            for blade in range(markers.shape[0]):
                for line, j in (("tip", -1), ("root", 0)):
                    xyz = markers[blade, :, j, :]
                    for age in range(xyz.shape[0]):
                        rows["wake_geometry"].append({
                            "wake_model": wake_model, "pitch_deg": pitch, "blade": blade, "line": line,
                            "age_deg": math.degrees(age * dpsi), "r_over_R": float(np.hypot(*xyz[age, :2])),
                            "z_over_R": float(xyz[age, 2])})
            continue
        a = art.arrays
        stations, x_over_c, mid = a["stations"], a["x_over_c"], a["strip_mid"]
        ct_meas = math.nan
        if measured_ct is not None and "CT" in measured_ct:
            match = measured_ct[np.isclose(measured_ct["theta_c_deg"].astype(float), pitch)]
            if len(match):
                ct_meas = float(match["CT"].iloc[0])
        for c, comp in enumerate(_COMPRESSIBILITY):
            tag = {"wake_model": wake_model, "compressibility": comp}
            rows["thrust"].append({"pitch_deg": pitch, "thrust_coefficient": float(a["thrust_coefficient"][c]),
                                   "torque_coefficient": float(a["torque_coefficient"][c]), **tag,
                                   "measured_thrust_coefficient": ct_meas})
            for j, r in enumerate(mid):
                rows["sectional_loads"].append({
                    "pitch_deg": pitch, "r_over_R": float(r), "normal_force_coefficient": float(a["normal_force"][c, j]),
                    "chord_force_coefficient": float(a["chord_force"][c, j]),
                    "moment_coefficient": float(a["moment"][c, j]), **tag})
            for s, station in enumerate(stations):
                for k, side in enumerate(("upper", "lower")):
                    cp = a["cp"][c, s, k]
                    for x, value in zip(x_over_c, cp):
                        rows["pressure"].append({"pitch_deg": pitch, "r_over_R": float(station), "surface": side,
                                                 "x_over_c": float(x), "cp": float(value), **tag})
                    if measured_cp is None:
                        continue
                    taps = measured_cp[np.isclose(measured_cp["r_over_R"], station)
                                       & (measured_cp["surface"] == side)
                                       & np.isclose(measured_cp["theta_c_deg"].astype(float), pitch)]
                    if not len(taps):
                        continue
                    x_taps, cp_taps = taps["x_over_c"].to_numpy(), taps["Cp"].to_numpy()
                    err = np.interp(x_taps, x_over_c, cp) - cp_taps
                    floor_key = (pitch, float(station), comp)
                    if floor_key not in floors:
                        at = measured_cp[np.isclose(measured_cp["theta_c_deg"].astype(float), pitch)]
                        mach = tip_mach * float(station) if comp == "prandtl_glauert" else 0.0
                        try:
                            floors[floor_key] = potential_flow_cp(measured_normal_force(at, station), mach,
                                                                  thickness_ratio)
                        except ValueError:                      # one surface without taps: no floor
                            floors[floor_key] = None
                    floor = floors[floor_key]
                    err_2d = floor(x_taps, side == "upper") - cp_taps if floor is not None else np.full(1, np.nan)
                    rows["pressure_error"].append({
                        "pitch_deg": pitch, "r_over_R": float(station), "surface": side, **tag,
                        "n_taps": int(len(taps)), "rms_error": float(np.sqrt(np.mean(err**2))),
                        "max_error": float(np.max(np.abs(err))),
                        "rms_error_2d_potential": float(np.sqrt(np.mean(err_2d**2)))})
    for row in rows["thrust"]:
        converged, station, iterations, last_change, window_change = wake_state.get(
            (row["pitch_deg"], row["wake_model"]), (True, None, 0, math.nan, math.nan))
        row["wake_converged"] = converged
        row["rollup_station"] = station
        row["wake_iterations"] = iterations
        row["wake_last_change"] = last_change
        row["wake_window_change"] = window_change
    return {name: pd.DataFrame(r, columns=HOVER_TABLES[name]) for name, r in rows.items()}


def _window_spread(history: np.ndarray, sweeps: int = 3) -> float:
    """Spread max - min of a free wake's C_T over its last ``sweeps`` sweeps over the smallest |C_T| among them:
    the quantity the "window" stopping rule holds below its tolerance (``bem.free_wake_window_spread``); nan for
    a shorter history or a zero C_T in the window."""
    from rotorcore.aero.bem import free_wake_window_spread

    return free_wake_window_spread(history, sweeps)


def _prescribed_residual(thrust: float, wake_thrust: float | None, floor: float | None) -> float:
    """Relative change of the wake's C_T that one more plain fixed-point step would make, C_w -> max(C_T, floor):
    |max(C_T, floor) - C_w| / |C_T| (0 on a floored wake the C_T stays under; nan without the wake's C_T, or
    for C_T = 0 on an unfloored wake, where a relative change means nothing)."""
    if wake_thrust is None or not math.isfinite(float(wake_thrust)):
        return math.nan
    target = max(thrust, float(floor)) if floor else thrust
    gap = abs(target - float(wake_thrust))
    return 0.0 if gap == 0.0 else (gap / abs(thrust) if thrust != 0.0 else math.nan)


# ----------------------------------------------------------------------------------------------- figures

def _cp_axes(ax, tables, measured, station, pitch, thickness_ratio=0.12):
    pressure = tables["pressure"]
    at = pressure[np.isclose(pressure["r_over_R"], station) & np.isclose(pressure["pitch_deg"], pitch)]
    styles = {"none": "-", "prandtl_glauert": "--"}
    for (wake_model, comp, side), group in at.groupby(["wake_model", "compressibility", "surface"], sort=False):
        colour = {("free", "upper"): "C0", ("free", "lower"): "C3", ("prescribed", "upper"): "C2",
                  ("prescribed", "lower"): "C1"}.get((wake_model, side), "C7")
        ax.plot(group["x_over_c"], group["cp"], styles.get(comp, "-"), lw=1.2, color=colour,
                label=f"{side}, {wake_model} wake, {'Prandtl-Glauert' if comp != 'none' else 'incompressible'}")
    if measured is not None:
        taps = measured[np.isclose(measured["r_over_R"], station)
                        & np.isclose(measured["theta_c_deg"].astype(float), pitch)]
        has_both = set(taps["surface"]) >= {"upper", "lower"}
        if has_both:           # exact 2-D potential flow at the measured section loading (pressure_error floor)
            section = potential_flow_cp(measured_normal_force(taps, station), 0.0, thickness_ratio)
            x = 0.5 * (1.0 - np.cos(np.linspace(0.0, np.pi, 200)))
            for side in ("upper", "lower"):
                ax.plot(x, section(x, side == "upper"), ":", lw=1.0, color="0.45",
                        label="2-D potential flow at the measured c_n, incompressible" if side == "upper" else None)
        for side, marker in (("upper", "o"), ("lower", "s")):
            t = taps[taps["surface"] == side]
            if len(t):
                ax.plot(t["x_over_c"], t["Cp"], marker, mfc="none", color="k", ms=5,
                        label=f"measured {side} (Caradonna-Tung 1981)")
    ax.invert_yaxis()
    ax.set_xlabel("chordwise position x/c [-] (0 = leading edge)")
    ax.set_ylabel("Cp = p / (½ρ(Ωr)²) [-] (axis inverted: suction up)")
    ax.set_title(f"r/R = {station:g}, θ = {pitch:g}°")
    ax.grid(alpha=0.3)


#: up to this many collectives the hover figures name each in the legend; beyond, a colour bar
LEGEND_PITCHES = 3


def _pitch_colours(pitches):
    """({pitch: colour}, None) for up to LEGEND_PITCHES collectives (one legend entry each), else the viridis
    colour of each and the ScalarMappable for a colour bar of the collective."""
    pitches = sorted(float(p) for p in pitches)
    if len(pitches) <= LEGEND_PITCHES:
        return {p: plt.cm.tab10(i) for i, p in enumerate(pitches)}, None
    norm = matplotlib.colors.Normalize(min(pitches), max(pitches))
    return ({p: plt.cm.viridis(norm(p)) for p in pitches},
            matplotlib.cm.ScalarMappable(norm=norm, cmap=plt.cm.viridis))


def _measured_normal_force_by_pitch(measured, pitches) -> dict[float, list[tuple[float, float]]]:
    """{pitch: [(r/R, c_n)]}: ``measured_normal_force`` (closed section) at each station with taps on both
    surfaces, for each computed collective the measured file has."""
    out = {}
    if measured is None:
        return out
    for pitch in pitches:
        at = measured[np.isclose(measured["theta_c_deg"].astype(float), pitch)]
        points = []
        for station, group in at.groupby("r_over_R"):
            if set(group["surface"]) >= {"upper", "lower"}:
                points.append((float(station), measured_normal_force(group, float(station))))
        if points:
            out[float(pitch)] = points
    return out


def write_hover_figures(tables, study_dir: Path, hover_cfg: dict[str, Any],
                        thickness_ratio: float = 0.12) -> list[Path]:
    measured, _ = read_reference(hover_cfg)
    pitches = sorted(tables["thrust"]["pitch_deg"].unique()) if len(tables["thrust"]) else []
    stations = sorted(tables["pressure"]["r_over_R"].unique()) if len(tables["pressure"]) else []
    pitch = 8.0 if 8.0 in pitches else (pitches[0] if pitches else None)
    files = []

    def save(fig, name):
        path = study_dir / f"{name}.png"
        fig.savefig(path, dpi=110, metadata=_METADATA)
        plt.close(fig)
        files.append(path)

    # Figs 2-3: r/R = 0.68 and 0.80
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8), constrained_layout=True)
    for ax, station in zip(axes, (0.68, 0.80)):
        if pitch is not None and any(np.isclose(stations, station)):
            _cp_axes(ax, tables, measured, station, pitch, thickness_ratio)
        else:
            ax.text(0.5, 0.5, f"r/R = {station:g} not computed", ha="center", transform=ax.transAxes)
    axes[0].legend(fontsize=6)
    fig.suptitle("Chordwise pressure, Caradonna-Tung rotor in hover (paper Figs 2-3)")
    save(fig, "cp_r068_r080")

    # one row for the figure's collective and one for each other computed collective with measured taps
    rows = [pitch] + [p for p in pitches if p != pitch and measured is not None
                      and np.isclose(measured["theta_c_deg"].astype(float), p).any()]
    fig, axes = plt.subplots(len(rows), max(1, len(stations)),
                             figsize=(4.2 * max(1, len(stations)), 4.5 * len(rows)),
                             constrained_layout=True, squeeze=False)
    for row, p in zip(axes, rows):
        for ax, station in zip(row, stations):
            _cp_axes(ax, tables, measured, station, p, thickness_ratio)
    axes[0, 0].legend(fontsize=5)
    fig.suptitle("Chordwise pressure at the measured stations" + (", one row per collective with measured taps"
                                                                 if len(rows) > 1 else ""))
    save(fig, "cp_stations")

    sweep = sorted(set(tables["thrust"]["pitch_deg"])) if len(tables["thrust"]) else []
    colour_of, bar = _pitch_colours(sweep)
    loads = tables["sectional_loads"]
    models = list(dict.fromkeys(loads["wake_model"])) or ["-"]
    measured_cn = _measured_normal_force_by_pitch(measured, sweep)
    fig, axes = plt.subplots(1, len(models), figsize=(6.5 * len(models), 4.8), constrained_layout=True,
                             squeeze=False, sharey=True)
    for ax, wake_model in zip(axes[0], models):
        for (p, comp), group in loads[loads["wake_model"] == wake_model].groupby(["pitch_deg", "compressibility"],
                                                                               sort=True):
            label = (f"θ={p:g}°, {'Prandtl-Glauert' if comp != 'none' else 'incompressible'}" if bar is None
                     else None)
            ax.plot(group["r_over_R"], group["normal_force_coefficient"], "--" if comp != "none" else "-",
                    marker=".", ms=4, color=colour_of[p], label=label)
        for p, points in measured_cn.items():
            ax.plot(*zip(*points), "o", mfc="none", mec=colour_of[p] if bar is not None else "k", ms=7,
                    label=(f"measured θ={p:g}°: taps' ∫(Cp_lower − Cp_upper) d(x/c)" if bar is None else None))
        if bar is not None:
            ax.plot([], [], "k-", label="incompressible")
            ax.plot([], [], "k--", label="Prandtl-Glauert")
            if measured_cn:
                ax.plot([], [], "ko", mfc="none", label="measured: taps' ∫(Cp_lower − Cp_upper) d(x/c)")
        ax.set_xlabel("radial station r/R [-]")
        ax.set_title(f"{wake_model} wake")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6)
    axes[0, 0].set_ylabel("section normal force c_n [-] (on ½ρ(Ωr)²c, up +)")
    if bar is not None:
        fig.colorbar(bar, ax=axes[0].tolist(), label="collective θ [deg]")
    fig.suptitle("Spanwise loading, blade 0")
    save(fig, "spanwise_loading")

    fig, ax = plt.subplots(figsize=(7.0, 4.8), constrained_layout=True)
    thrust = tables["thrust"]
    unsettled_label = "hover wake not converged (last iterate)"
    for (wake_model, comp), group in thrust.groupby(["wake_model", "compressibility"], sort=False):
        group = group.sort_values("pitch_deg")
        colour = plt.cm.tab10(list(dict.fromkeys(thrust["wake_model"])).index(wake_model))
        ax.plot(group["pitch_deg"], group["thrust_coefficient"], "--" if comp != "none" else "-",
                marker="^" if comp != "none" else "o", ms=4, color=colour,
                label=f"{wake_model} wake, {'Prandtl-Glauert' if comp != 'none' else 'incompressible'}")
        unsettled = group[~group["wake_converged"].astype(bool)]
        if len(unsettled):
            ax.plot(unsettled["pitch_deg"], unsettled["thrust_coefficient"], "x", color="r", ms=9, mew=1.5,
                    label=unsettled_label)
            unsettled_label = None                  # one legend entry for all of them
    _, measured_ct = read_reference(hover_cfg)
    if measured_ct is not None and "CT" in measured_ct and len(measured_ct):
        ax.plot(measured_ct["theta_c_deg"].astype(float), measured_ct["CT"].astype(float), "ks", mfc="none", ms=8,
                label=f"measured (hover.reference_thrust, M_tip {hover_cfg.get('tip_mach'):g})")
    shown = list(thrust["pitch_deg"]) + (list(measured_ct["theta_c_deg"].astype(float))
                                         if measured_ct is not None and "theta_c_deg" in measured_ct else [])
    if shown:                               # from zero collective, so that one computed pitch has its context
        ax.set_xlim(min(0.0, min(shown)) - 0.5, max(shown) + 0.5)
        values = list(thrust["thrust_coefficient"]) + (list(measured_ct["CT"].astype(float))
                                                      if measured_ct is not None and "CT" in measured_ct else [])
        if values and max(values) > 0.0:
            ax.set_ylim(min(0.0, min(values)), 1.08 * max(values))
    ax.set_xlabel("collective pitch θ [deg]")
    ax.set_ylabel("thrust coefficient C_T = T / (ρπR²(ΩR)²) [-]")
    ax.set_title("Thrust against collective")
    ax.grid(alpha=0.3)
    if len(thrust) or measured_ct is not None:
        ax.legend(fontsize=7)
    save(fig, "thrust_vs_collective")

    wake = tables["wake_geometry"]
    wake = wake[(wake["blade"] == 0)]
    models = list(dict.fromkeys(wake["wake_model"])) or ["-"]
    colours, bar = _pitch_colours(sorted(set(wake["pitch_deg"])))
    fig, axes = plt.subplots(len(models), 2, figsize=(12, 3.6 * len(models)), constrained_layout=True,
                             squeeze=False, sharex=True)
    for row, wake_model in enumerate(models):
        for (p, line), group in wake[wake["wake_model"] == wake_model].groupby(["pitch_deg", "line"], sort=True):
            kw = dict(color=colours[p], ls="-" if line == "tip" else ":", lw=1.6 if line == "tip" else 1.2,
                      label=f"{line} vortex, θ={p:g}°" if bar is None else None)
            axes[row, 0].plot(group["age_deg"], group["r_over_R"], **kw)
            axes[row, 1].plot(group["age_deg"], group["z_over_R"], **kw)
        axes[row, 0].set_ylabel(f"{wake_model} wake\nradial position r/R [-]")
        axes[row, 1].set_ylabel("axial position z/R [-] (up +)")
        if bar is not None:
            axes[row, 0].plot([], [], "k-", lw=1.6, label="tip vortex")
            axes[row, 0].plot([], [], "k:", lw=1.2, label="root vortex")
        axes[row, 0].legend(fontsize=7, ncol=2, loc="center right")
    for ax in axes.ravel():
        ax.grid(alpha=0.3)
    if bar is not None:
        fig.colorbar(bar, ax=axes.ravel().tolist(), label="collective θ [deg]")
    for ax in axes[-1]:
        ax.set_xlabel("wake age ψ_w [deg]")
    fig.suptitle("Wake geometry of blade 0: contraction and descent of the tip vortex (solid) and root vortex "
                 "(dotted) lines (paper Fig 4)\nsteps: markers kept wake.blade_clearance chords clear of the blade surfaces "
                 "(e.g. at wake age 180°, passing the next of two blades)", fontsize=10)
    save(fig, "wake_geometry")
    return files


def markdown(tables) -> list[str]:
    from .report import _md_table

    parts = ["## Hover (rigid rotor)", "",
             "Cp referenced to the local speed Ωr; `prandtl_glauert` divides the pressure by sqrt(1 - (M_tip r/R)^2).",
             "", _md_table(tables["thrust"], HOVER_TABLES["thrust"]), ""]
    if len(tables["pressure_error"]):
        parts += ["Cp error at the measured taps (computed curve interpolated to the tap x/c):", "",
                  _md_table(tables["pressure_error"], HOVER_TABLES["pressure_error"]), ""]
    return parts
