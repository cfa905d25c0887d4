"""Matplotlib figures of a study, laid out like the paper's (Agg backend, PNG, deterministic bytes).

Every study writes the same set of files (a figure without data says so), so DVC can list them as outs:

- ``tip_deflections.png``: tip flap, lag and torsion at equilibrium vs collective (paper Figs 5-7)
- ``lag_damping.png``: lag damping -Re(s)/Omega of the first lag mode vs collective (Fig 8)
- ``eigenvalues_vs_pitch.png``: Re and Im of the first lag/flap/torsion roots vs collective (Figs 9-10)
- ``root_locus.png``: the same roots in the complex plane, collective increasing along each line
- ``mode_composition.png``: lag and flap kinetic-energy shares of the first lag and flap roots vs collective
- ``time_response.png``: tip perturbations vs azimuth (Figs 11-16); with several blade configurations also
  ``time_response_<configuration>.png``, one per configuration
- ``flutter_boundary.png``: critical collective vs omega_v per mode family

and, when several configurations are variants of one blade (same omega_v, omega_w, omega_phi: the values of
R in ``flutter_sensitivity``, the blade-velocity terms in ``flutter_velocity_terms``),
``damping_by_configuration.png``: the lag and flap damping of those variants on common axes.
"""

from __future__ import annotations

import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

FAMILIES = ("lag", "flap", "torsion")
_METADATA = {"Software": None}  # no version string in the PNG: identical data give identical bytes
PITCH_LABEL = "collective pitch θ [deg] (nose-up +)"
_POINT = ["aero_model", "configuration", "omega_v", "omega_w", "omega_phi"]


def _curves(frame: pd.DataFrame, extra: tuple[str, ...] = ()):
    """(legend label, rows) per curve: one curve per configuration (and per ``extra`` column value).

    Columns that take a single value in the whole frame are left out of the labels.
    """
    varying = [c for c in extra if frame[c].nunique(dropna=False) > 1]
    show_model = frame["aero_model"].nunique() > 1
    for _, group in frame.groupby(_POINT + list(extra), sort=False, dropna=False):
        row = group.iloc[0]
        label = f"ω_v={row['omega_v']:g}, ω_w={row['omega_w']:g}, ω_φ={row['omega_phi']:g}"
        if row["configuration"] not in ("rotor", None):
            label = f"{row['configuration']} ({label})"
        if show_model:
            label = f"{row['aero_model']}: {label}"
        for name in varying:
            label += f", {name}={row[name]:g}" if isinstance(row[name], float) else f", {name}={row[name]}"
        yield label, group


_METHOD_COLORS = {"direct": "tab:blue", "mrom": "tab:orange", "balanced": "tab:green", "root_matched": "tab:red",
                  "band_balanced": "tab:purple"}
_METHOD_NAMES = {"mrom": "MROM", "balanced": "balanced", "root_matched": "root-matched",
                 "band_balanced": "band-balanced"}


def _model_label(row) -> str:
    """'2-D strip', '3-D direct', '3-D MROM-20', '3-D balanced-4'."""
    if row["aero_model"] == "strip2d":
        return "2-D strip theory"
    method = row.get("method", "direct")
    if method == "direct":
        return "3-D panel, direct wake"
    name = _METHOD_NAMES.get(method, method)
    if method == "root_matched":            # n_modes directions of its starting basis + 4 states per root
        return f"3-D panel, {name} on {int(row['n_modes'])} directions"
    return f"3-D panel, {name}-{int(row['n_modes'])}"


def _style(row) -> dict:
    """Line style of a wake model: 2-D black dashed; direct blue; MROM orange, balanced green (solid for the
    largest state count of the frame, dotted below it)."""
    if row["aero_model"] == "strip2d":
        return {"color": "k", "ls": "--", "marker": "x"}
    method = row.get("method", "direct")
    style = {"color": _METHOD_COLORS.get(method, "tab:brown"), "ls": "-", "marker": "o"}
    if method != "direct" and int(row.get("n_modes", 0)) < int(row.get("_max_modes", 0)):
        style.update(ls=":", marker="s")
    return style


def _by_configuration(frame: pd.DataFrame):
    """(title, rows) per structural configuration, in table order."""
    for _, group in frame.groupby(["configuration", "omega_v", "omega_w", "omega_phi"], sort=False, dropna=False):
        row = group.iloc[0]
        title = f"ω_v={row['omega_v']:g}, ω_w={row['omega_w']:g}, ω_φ={row['omega_phi']:g}"
        if row["configuration"] not in ("rotor", None) and isinstance(row["configuration"], str):
            title = f"{row['configuration']}: {title}"
        yield title, group


def _model_curves(frame: pd.DataFrame):
    """(label, style, rows) per wake model (aero_model, method, n_modes) within one configuration."""
    keys = [k for k in ("aero_model", "method", "n_modes") if k in frame.columns]
    max_modes = int(frame["n_modes"].max()) if "n_modes" in frame.columns and len(frame) else 0
    for _, group in frame.groupby(keys, sort=False, dropna=False):
        row = dict(group.iloc[0])
        row["_max_modes"] = max_modes
        yield _model_label(row), _style(row), group


def _first_roots(eig: pd.DataFrame) -> pd.DataFrame:
    if not len(eig) or "order" not in eig.columns:
        return eig.iloc[0:0]
    return eig[(eig["imag_per_rev"] >= 0) & eig["mode"].isin(FAMILIES) & (eig["order"] == 1)]


def tip_deflections(tables):
    eq = tables["equilibrium"]
    eq = eq[eq["converged"].astype(bool)]
    if not len(eq):
        return None
    sharers: dict[str, list[str]] = {}
    if "shared_equilibrium" in eq.columns:     # one curve per equilibrium, naming the variants that share it
        shared = eq["shared_equilibrium"].fillna("").astype(str) != ""
        for first, group in eq[shared].groupby(eq.loc[shared, "shared_equilibrium"].astype(str), sort=False):
            sharers[first] = list(dict.fromkeys(group["configuration"].astype(str)))
        eq = eq[~shared]
    fig, axes = plt.subplots(1, 3, figsize=(13, 4), constrained_layout=True)
    specs = [("tip_flap", "tip flap w/R [-] (up +)"), ("tip_lag", "tip lag v/R [-] (lead +)"),
             ("tip_torsion_deg", "tip torsion φ [deg] (nose-up +)")]
    for ax, (column, ylabel) in zip(axes, specs):
        for label, group in _curves(eq):
            others = sharers.get(str(group["configuration"].iloc[0]))
            if others:
                label += f"; also {', '.join(others)}"
            ax.plot(group["pitch_deg"], group[column], marker="o", ms=3, label=label)
        ax.set_xlabel(PITCH_LABEL)
        ax.set_ylabel(ylabel)
        ax.axhline(0.0, color="0.6", lw=0.6)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle("Tip deflections at equilibrium")
    return fig


def lag_damping(tables):
    """One panel per configuration (paper Fig. 8): 2-D strip theory and the 3-D wake models."""
    eig = tables["eigenvalues"]
    lag = _first_roots(eig)
    lag = lag[lag["mode"] == "lag"]
    if not len(lag):
        return None
    configs = list(_by_configuration(lag))
    fig, axes = plt.subplots(1, len(configs), figsize=(5.2 * len(configs), 4.3), squeeze=False,
                             constrained_layout=True)
    for ax, (title, group) in zip(axes[0], configs):
        for label, style, curve in _model_curves(group):
            ax.plot(curve["pitch_deg"], -curve["real_per_rev"], ms=3, lw=1.2, label=label, **style)
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_xlabel(PITCH_LABEL)
        ax.set_ylabel("lag damping −Re(s)/Ω [per rev] (+ = stable)")
        ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("Lead-lag damping of the first lag mode")
    return fig


_BLADE = ["omega_v", "omega_w", "omega_phi"]


def damping_by_configuration(tables):
    """Lag and flap damping of the first roots vs collective, the configurations of one blade (same
    frequencies) overlaid: 3-D direct solid, 2-D strip dashed, one colour per configuration; one row of axes
    per blade that has at least two configurations.  None when no blade has."""
    roots = _first_roots(tables["eigenvalues"])
    if not len(roots) or "configuration" not in roots.columns:
        return None
    roots = roots[(roots["method"] == "direct") & roots["mode"].isin(("lag", "flap"))]
    blades = [(key, group) for key, group in roots.groupby(_BLADE, sort=False)
              if group["configuration"].nunique() > 1]
    if not blades:
        return None
    fig, axes = plt.subplots(len(blades), 2, figsize=(12, 4.4 * len(blades)), squeeze=False,
                             constrained_layout=True)
    for row, (key, group) in zip(axes, blades):
        colours = {c: f"C{i}" for i, c in enumerate(pd.unique(group["configuration"]))}
        # one 2-D curve for the blade (the variants differ in the 3-D model only): black, not a configuration's
        single_strip = group.loc[group["aero_model"] == "strip2d", "configuration"].nunique() == 1
        for ax, mode in zip(row, ("lag", "flap")):
            for (config, model), curve in group[group["mode"] == mode].groupby(["configuration", "aero_model"],
                                                                               sort=False):
                curve = curve.sort_values("pitch_deg")
                strip = model == "strip2d"
                label = f"{config}: {'2-D strip theory' if strip else '3-D panel, direct wake'}"
                colour = colours[config]
                if strip and single_strip:
                    label, colour = "2-D strip theory", "k"
                ax.plot(curve["pitch_deg"], -curve["real_per_rev"], color=colour, ls="--" if strip else "-",
                        marker="x" if strip else "o", ms=3, lw=1.2, label=label)
            ax.axhline(0.0, color="k", lw=0.8)
            ax.set_xlabel(PITCH_LABEL)
            ax.set_ylabel(f"{mode} damping −Re(s)/Ω [per rev] (+ = stable)")
            ax.set_title(f"first {mode} root, ω_v={key[0]:g}, ω_w={key[1]:g}, ω_φ={key[2]:g}", fontsize=10)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    fig.suptitle("Damping of the first lag and flap roots, configurations of one blade overlaid")
    return fig


def eigenvalues_vs_pitch(tables):
    """Rows: Re and Im of the first lag/flap/torsion roots, two rows per configuration (paper Figs 9-10)."""
    roots = _first_roots(tables["eigenvalues"])
    if not len(roots):
        return None
    configs = list(_by_configuration(roots))
    fig, axes = plt.subplots(2 * len(configs), 3, figsize=(13, 3.4 * 2 * len(configs)), sharex=True,
                             squeeze=False, constrained_layout=True)
    for c, (title, config_rows) in enumerate(configs):
        for j, family in enumerate(FAMILIES):
            ax_re, ax_im = axes[2 * c, j], axes[2 * c + 1, j]
            for label, style, curve in _model_curves(config_rows[config_rows["mode"] == family]):
                ax_re.plot(curve["pitch_deg"], curve["real_per_rev"], ms=3, lw=1.1, label=label, **style)
                ax_im.plot(curve["pitch_deg"], curve["imag_per_rev"], ms=3, lw=1.1, label=label, **style)
            ax_re.set_title(f"{title}\nfirst {family} mode", fontsize=9)
            ax_re.axhline(0.0, color="k", lw=0.8)
            ax_re.set_ylabel("Re(s)/Ω [per rev] (> 0 unstable)")
            ax_im.set_ylabel("Im(s)/Ω [per rev]")
            for ax in (ax_re, ax_im):
                ax.grid(alpha=0.3)
        axes[2 * c, 0].legend(fontsize=7)
    for j in range(3):
        axes[-1, j].set_xlabel(PITCH_LABEL)
    fig.suptitle("Aeroelastic eigenvalues vs collective pitch")
    return fig


def root_locus(tables):
    """One row per configuration, one column per mode family; collective increasing along each line."""
    roots = _first_roots(tables["eigenvalues"])
    if not len(roots):
        return None
    configs = list(_by_configuration(roots))
    fig, axes = plt.subplots(len(configs), 3, figsize=(13, 4.2 * len(configs)), squeeze=False,
                             constrained_layout=True)
    for c, (title, config_rows) in enumerate(configs):
        for ax, family in zip(axes[c], FAMILIES):
            for label, style, curve in _model_curves(config_rows[config_rows["mode"] == family]):
                ax.plot(curve["real_per_rev"], curve["imag_per_rev"], ms=3, lw=1.1, label=label, **style)
                first, last = curve.iloc[0], curve.iloc[-1]
                ax.plot(first["real_per_rev"], first["imag_per_rev"], marker="s", ms=6, mfc="none",
                        color=style["color"], ls="none")
                ax.annotate(f"{last['pitch_deg']:g}°", (last["real_per_rev"], last["imag_per_rev"]),
                            fontsize=7, color=style["color"], xytext=(3, 3), textcoords="offset points")
            ax.axvline(0.0, color="k", lw=0.8)
            ax.set_xlabel("Re(s)/Ω [per rev] (> 0 unstable)")
            ax.set_ylabel("Im(s)/Ω [per rev]")
            ax.set_title(f"{title}\nfirst {family} mode", fontsize=9)
            ax.grid(alpha=0.3)
        axes[c, 0].legend(fontsize=7)
    fig.suptitle("Root locus with collective pitch (square: lowest pitch, label: highest)")
    return fig


SHARE_COLUMNS = {"lag": "lag_energy_fraction", "flap": "flap_energy_fraction"}


def mode_composition(tables):
    """Lag and flap kinetic-energy shares of the first lag and first flap roots vs collective: one row per
    configuration, 3-D direct wake solid, 2-D strip dashed (the reduced wakes would repeat the direct one).
    None without the energy columns."""
    roots = _first_roots(tables["eigenvalues"])
    if not len(roots) or not set(SHARE_COLUMNS.values()) <= set(roots.columns):
        return None
    roots = roots[(roots["method"] == "direct") & roots["mode"].isin(("lag", "flap"))]
    roots = roots[roots[list(SHARE_COLUMNS.values())].notna().all(axis=1)]
    if not len(roots):
        return None
    configs = list(_by_configuration(roots))
    fig, axes = plt.subplots(len(configs), 2, figsize=(12, 3.8 * len(configs)), squeeze=False,
                             constrained_layout=True)
    for row, (title, config_rows) in zip(axes, configs):
        for ax, mode in zip(row, ("lag", "flap")):
            for model, curve in config_rows[config_rows["mode"] == mode].groupby("aero_model", sort=False):
                curve = curve.sort_values("pitch_deg")
                strip = model == "strip2d"
                name = "2-D strip" if strip else "3-D direct"
                for k, (family, column) in enumerate(SHARE_COLUMNS.items()):
                    ax.plot(curve["pitch_deg"], curve[column], color=f"C{k}", ls="--" if strip else "-",
                            marker="x" if strip else "o", ms=3, lw=1.1, label=f"{name}: {family} share")
            ax.set_ylim(-0.03, 1.03)
            ax.set_xlabel(PITCH_LABEL)
            ax.set_ylabel("kinetic-energy share [-]")
            ax.set_title(f"{title}\nfirst {mode} root (label by continuation from the structure)", fontsize=9)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    fig.suptitle("What the first lag and flap roots move: lag and flap shares of their kinetic energy")
    return fig


def time_response(tables):
    """Rows: lag, flap, torsion; one column per configuration and collective (the paper's Figs 11-16)."""
    response = tables["time_response"]
    if not len(response):
        return None
    if "configuration" not in response.columns:            # tables written before the point columns
        columns = [("", pitch, response[response["pitch_deg"] == pitch])
                   for pitch in sorted(response["pitch_deg"].unique())]
    else:
        columns = [(title, pitch, group[group["pitch_deg"] == pitch])
                   for title, group in _by_configuration(response)
                   for pitch in sorted(group["pitch_deg"].unique())]
    fig, axes = plt.subplots(3, len(columns), figsize=(5.5 * len(columns), 8), sharex=True, squeeze=False,
                             constrained_layout=True)
    specs = [("tip_lag", "tip lag v̂/R [-] (lead +)"), ("tip_flap", "tip flap ŵ/R [-] (up +)"),
             ("tip_torsion_deg", "tip torsion φ̂ [deg] (nose-up +)")]
    for j, (title, pitch, at) in enumerate(columns):
        for i, (column, ylabel) in enumerate(specs):
            ax = axes[i, j]
            curves = list(_model_curves(at))
            # frame on the curves within 3x the direct wake's peak: a reduced model that diverges is drawn to
            # the edge and marked, instead of squashing every other curve flat
            reference = [c[column].abs().max() for lab, _, c in curves if "direct" in lab]
            limit = None
            if reference and max(reference) > 0:
                peaks = [c[column].abs().max() for _, _, c in curves]
                limit = 1.1 * max(p for p in peaks if p <= 3 * max(reference))
            for label, style, curve in curves:
                style = {**style, "marker": None}
                if limit is not None and curve[column].abs().max() > limit:
                    label += " (leaves the frame)"
                ax.plot(curve["psi_deg"] / 360.0, curve[column], lw=1.0, label=label, **style)
            if limit is not None:
                ax.set_ylim(-limit, limit)
            ax.set_ylabel(ylabel)
            ax.axhline(0.0, color="0.6", lw=0.6)
            ax.grid(alpha=0.3)
        axes[0, j].set_title(f"{title}\nθ = {pitch:g}°" if title else f"θ = {pitch:g}°", fontsize=9)
        axes[-1, j].set_xlabel("azimuth ψ [rev]")
        axes[0, j].legend(fontsize=7, loc="upper right")
    fig.suptitle("Time response of the perturbation about equilibrium (10 % of the equilibrium at ψ = 0)")
    return fig


#: the paper's flutter onsets (critical collective, deg) by blade (omega_v, omega_w, omega_phi): Figs 9-10 and
#: the text ("flutter occurs at a collective pitch angle of 11 deg"), 3-D panel model, direct wake
PAPER_ONSETS = {(1.2, 1.15, 2.5): 11.0}


def flutter_boundary(tables):
    flutter = tables["flutter_boundary"]
    if not len(flutter):
        return None
    fig, ax = plt.subplots(figsize=(6.5, 6.0), constrained_layout=True)
    found = flutter.dropna(subset=["critical_pitch_deg"])
    keys = ["mode", "configuration", "omega_w", "omega_phi", "aero_model", "method", "n_modes"]
    show_model = flutter["aero_model"].nunique() > 1 or flutter["method"].nunique() > 1
    show_config = flutter["configuration"].nunique() > 1
    markers = {"lag": "o", "flap": "s", "torsion": "^"}
    for (mode, config, omega_w, omega_phi, model, method, n_modes), group in found.groupby(keys, sort=False):
        group = group.sort_values("omega_v")
        label = (f"{config}: " if show_config else "") + f"{mode} mode, ω_w={omega_w:g}, ω_φ={omega_phi:g}"
        if show_model:
            label += f", {model} {method}" + (f"-{int(n_modes)}" if method in _METHOD_NAMES else "")
        line, = ax.plot(group["omega_v"], group["critical_pitch_deg"], marker=markers.get(mode, "o"),
                        ls="-" if len(group) > 1 else "none", label=label)
        if "onset_kind" in group:        # a jump of Re s across zero: open marker (docs/VALIDATION.md, flutter search)
            jumps = group[group["onset_kind"] == "jump"]
            ax.plot(jumps["omega_v"], jumps["critical_pitch_deg"], ls="none", marker=markers.get(mode, "o"),
                    mfc="white", mec=line.get_color(), mew=1.5)
    if "onset_kind" in found and (found["onset_kind"] == "jump").any():
        ax.plot([], [], ls="none", marker="o", mfc="white", mec="0.3", mew=1.5,
                label="open marker: Re s jumps across zero there (onset_kind = jump), no continuous crossing")
    if len(found):
        # the points that never cross say as much as the ones that do: name them in the legend
        # (per configuration, aero model and wake method: a reduced wake may miss a crossing the direct one has)
        def pair(row):
            method = "" if flutter["method"].nunique() == 1 else f" {row.method}" + (
                f"-{int(row.n_modes)}" if row.method in _METHOD_NAMES else "")
            return f"{row.configuration} ({row.aero_model}{method})"

        crossed = {pair(r) for r in found.itertuples(index=False)}
        unstable: dict[str, list[str]] = {}         # families unstable at every swept pitch, per pair
        if "swept_range_state" in flutter.columns:
            for r in flutter.itertuples(index=False):
                if r.swept_range_state == "unstable":
                    unstable.setdefault(pair(r), []).append(r.mode)
        stable = list(dict.fromkeys(pair(r) + (f" [{'/'.join(unstable[pair(r)])} unstable throughout]"
                                               if pair(r) in unstable else "")
                                    for r in flutter.itertuples(index=False) if pair(r) not in crossed))
        if stable:
            lines = [", ".join(stable[i:i + 3]) for i in range(0, len(stable), 3)]
            ax.plot([], [], ls="none", label="no crossing in the swept pitch range:\n" + ",\n".join(lines))
    blades = {(round(float(r.omega_v), 6), round(float(r.omega_w), 6), round(float(r.omega_phi), 6))
              for r in flutter.itertuples(index=False)}
    for blade, onset in PAPER_ONSETS.items():
        if blade in blades:
            ax.plot([blade[0]], [onset], ls="none", marker="*", ms=12, color="k",
                    label=f"paper, 3-D lag flutter onset (Figs 9-10), ω_w={blade[1]:g}, ω_φ={blade[2]:g}")
    if ax.get_legend_handles_labels()[0]:
        # below the axes: a single-omega_v study puts every point on one vertical line under an inset legend
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.13))
    if not len(found):
        swept = ", ".join(sorted(flutter["mode"].unique()))
        eig = tables.get("eigenvalues")
        span = ""
        if eig is not None and len(eig):          # the axis shows the swept pitch range
            low, high = float(eig["pitch_deg"].min()), float(eig["pitch_deg"].max())
            ax.set_ylim(low - 0.5, high + 0.5)
            span = f" {low:g}-{high:g} deg"
        ax.text(0.5, 0.9, f"no damping zero crossing in the swept pitch range{span}\n(modes searched: {swept})",
                ha="center", va="top", transform=ax.transAxes)
    ax.set_xlabel("lag frequency ω_v [per rev]")
    ax.set_ylabel("critical collective θ [deg] (nose-up +)")
    ax.set_title("Flutter boundary")
    ax.grid(alpha=0.3)
    return fig


FIGURES = {"tip_deflections": tip_deflections, "lag_damping": lag_damping,
           "eigenvalues_vs_pitch": eigenvalues_vs_pitch, "root_locus": root_locus,
           "mode_composition": mode_composition,
           "time_response": time_response, "flutter_boundary": flutter_boundary}


def _no_data(name: str):
    fig, ax = plt.subplots(figsize=(5, 2), constrained_layout=True)
    ax.axis("off")
    ax.text(0.5, 0.5, f"{name.replace('_', ' ')}: not part of this study", ha="center", va="center")
    return fig


def write_figures(tables: dict[str, pd.DataFrame], study_dir: Path) -> tuple[list[Path], list[Path]]:
    """Write every figure of ``FIGURES`` as ``<name>.png`` in ``study_dir`` (a "not part of this study" card
    where the study has no data for it, so that every study leaves the same files); return (all the paths, the
    paths of figures drawn from data: the ones report.md shows)."""
    files, drawn = [], []
    for name, draw in FIGURES.items():
        fig = draw(tables)
        has_data = fig is not None
        fig = fig or _no_data(name)
        path = study_dir / f"{name}.png"
        fig.savefig(path, dpi=110, metadata=_METADATA)
        plt.close(fig)
        files.append(path)
        if has_data:
            drawn.append(path)
    fig = damping_by_configuration(tables)            # only when configurations are variants of one blade
    if fig is not None:
        path = study_dir / "damping_by_configuration.png"
        fig.savefig(path, dpi=110, metadata=_METADATA)
        plt.close(fig)
        files.append(path)
        drawn.append(path)
    response = tables.get("time_response")
    if response is not None and "configuration" in response.columns and response["configuration"].nunique() > 1:
        for label, group in response.groupby("configuration", sort=False):   # one readable file per blade
            fig = time_response({**tables, "time_response": group})
            path = study_dir / f"time_response_{re.sub(r'[^A-Za-z0-9_.-]', '_', str(label))}.png"
            fig.savefig(path, dpi=110, metadata=_METADATA)
            plt.close(fig)
            files.append(path)
            drawn.append(path)
    return files, drawn
