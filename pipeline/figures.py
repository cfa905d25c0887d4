"""Matplotlib figures of a study, laid out like the paper's (Agg backend, PNG, deterministic bytes).

- ``tip_deflections.png``: tip flap, lag and torsion at equilibrium vs collective (paper Figs 5-7)
- ``lag_damping.png``: lag damping -Re(s)/Omega of the first lag mode vs collective (Fig 8)
- ``eigenvalues_vs_pitch.png``: Re and Im of the first lag/flap/torsion roots vs collective (Figs 9-10)
- ``root_locus.png``: the same roots in the complex plane, collective increasing along each line
- ``time_response.png``: tip perturbations vs azimuth (Figs 11-16)
- ``flutter_boundary.png``: critical collective vs omega_v per mode family
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

_FAMILIES = ("lag", "flap", "torsion")
_METADATA = {"Software": None}  # no version string in the PNG: identical data give identical bytes


def _curve_label(row) -> str:
    name = row["configuration"]
    freq = f"ω_v={row['omega_v']:g}, ω_w={row['omega_w']:g}, ω_φ={row['omega_phi']:g}"
    return f"{name}: {freq}" if name not in ("rotor", None) else freq


def _curves(frame: pd.DataFrame, extra: tuple[str, ...] = ()):
    keys = ["aero_model", "configuration", "omega_v", "omega_w", "omega_phi", *extra]
    for _, group in frame.groupby(keys, sort=False, dropna=False):
        first = group.iloc[0]
        label = _curve_label(first)
        if "aero_model" in first and len(frame["aero_model"].unique()) > 1:
            label = f"{first['aero_model']} {label}"
        for name in extra:
            label += f", {name}={first[name]}"
        yield label, group


def _save(fig, path: Path) -> Path:
    fig.savefig(path, dpi=110, metadata=_METADATA)
    plt.close(fig)
    return path


def _first_roots(eig: pd.DataFrame) -> pd.DataFrame:
    upper = eig[(eig["imag_per_rev"] >= 0) & eig["mode"].isin(_FAMILIES)]
    if "order" in upper.columns:
        upper = upper[upper["order"] == 1]
    return upper


def write_figures(tables: dict[str, pd.DataFrame], study_dir: Path) -> list[Path]:
    files: list[Path] = []
    eq = tables["equilibrium"]
    eq = eq[eq["converged"]] if len(eq) else eq
    if len(eq):
        fig, axes = plt.subplots(1, 3, figsize=(13, 4), constrained_layout=True)
        specs = [("tip_flap", "tip flap w/R [-] (up +)"), ("tip_lag", "tip lag v/R [-] (lead +)"),
                 ("tip_torsion_deg", "tip torsion φ [deg] (nose-up +)")]
        for ax, (column, ylabel) in zip(axes, specs):
            for label, group in _curves(eq):
                ax.plot(group["pitch_deg"], group[column], marker="o", ms=3, label=label)
            ax.set_xlabel("collective pitch θ [deg] (nose-up +)")
            ax.set_ylabel(ylabel)
            ax.axhline(0.0, color="0.6", lw=0.6)
            ax.grid(alpha=0.3)
        axes[0].legend(fontsize=7)
        fig.suptitle("Tip deflections at equilibrium")
        files.append(_save(fig, study_dir / "tip_deflections.png"))

    eig = tables["eigenvalues"]
    roots = _first_roots(eig) if len(eig) else eig
    if len(roots):
        lag = roots[roots["mode"] == "lag"]
        if len(lag):
            fig, ax = plt.subplots(figsize=(6.5, 4.5), constrained_layout=True)
            for label, group in _curves(lag, ("method", "n_modes")):
                ax.plot(group["pitch_deg"], -group["real_per_rev"], marker="o", ms=3, label=label)
            ax.axhline(0.0, color="k", lw=0.8)
            ax.set_xlabel("collective pitch θ [deg] (nose-up +)")
            ax.set_ylabel("lag damping −Re(s)/Ω [per rev] (+ = stable)")
            ax.set_title("Lead-lag damping of the first lag mode")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
            files.append(_save(fig, study_dir / "lag_damping.png"))

        fig, axes = plt.subplots(2, 3, figsize=(13, 7), sharex=True, constrained_layout=True)
        for j, family in enumerate(_FAMILIES):
            fam = roots[roots["mode"] == family]
            for label, group in _curves(fam, ("method", "n_modes")):
                axes[0, j].plot(group["pitch_deg"], group["real_per_rev"], marker="o", ms=3, label=label)
                axes[1, j].plot(group["pitch_deg"], group["imag_per_rev"], marker="o", ms=3, label=label)
            axes[0, j].set_title(f"first {family} mode")
            axes[0, j].axhline(0.0, color="k", lw=0.8)
            axes[0, j].set_ylabel("Re(s)/Ω [per rev] (> 0 unstable)")
            axes[1, j].set_ylabel("Im(s)/Ω [per rev]")
            axes[1, j].set_xlabel("collective pitch θ [deg] (nose-up +)")
            for ax in axes[:, j]:
                ax.grid(alpha=0.3)
        axes[0, 0].legend(fontsize=7)
        fig.suptitle("Aeroelastic eigenvalues vs collective pitch")
        files.append(_save(fig, study_dir / "eigenvalues_vs_pitch.png"))

        fig, axes = plt.subplots(1, 3, figsize=(13, 4.2), constrained_layout=True)
        for ax, family in zip(axes, _FAMILIES):
            fam = roots[roots["mode"] == family]
            for label, group in _curves(fam, ("method", "n_modes")):
                line, = ax.plot(group["real_per_rev"], group["imag_per_rev"], marker="o", ms=3, label=label)
                first = group.iloc[0]
                ax.annotate(f"θ={first['pitch_deg']:g}°", (first["real_per_rev"], first["imag_per_rev"]),
                            fontsize=7, color=line.get_color())
            ax.axvline(0.0, color="k", lw=0.8)
            ax.set_xlabel("Re(s)/Ω [per rev] (> 0 unstable)")
            ax.set_ylabel("Im(s)/Ω [per rev]")
            ax.set_title(f"first {family} mode, θ increasing along the line")
            ax.grid(alpha=0.3)
        axes[0].legend(fontsize=7)
        fig.suptitle("Root locus with collective pitch")
        files.append(_save(fig, study_dir / "root_locus.png"))

    response = tables["time_response"]
    if len(response):
        fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True, constrained_layout=True)
        specs = [("tip_lag", "tip lag perturbation v̂/R [-] (lead +)"),
                 ("tip_flap", "tip flap perturbation ŵ/R [-] (up +)"),
                 ("tip_torsion_deg", "tip torsion perturbation φ̂ [deg] (nose-up +)")]
        for ax, (column, ylabel) in zip(axes, specs):
            for label, group in _curves(response, ("pitch_deg", "method", "n_modes")):
                ax.plot(group["psi_deg"] / 360.0, group[column], lw=1.0, label=label)
            ax.set_ylabel(ylabel)
            ax.grid(alpha=0.3)
        axes[-1].set_xlabel("azimuth ψ [rev]")
        axes[0].legend(fontsize=7)
        fig.suptitle("Time response of the perturbation about equilibrium")
        files.append(_save(fig, study_dir / "time_response.png"))

    flutter = tables["flutter_boundary"]
    if len(flutter):
        fig, ax = plt.subplots(figsize=(6.5, 4.5), constrained_layout=True)
        found = flutter.dropna(subset=["critical_pitch_deg"])
        for (mode, omega_phi), group in found.groupby(["mode", "omega_phi"], sort=False):
            group = group.sort_values("omega_v")
            ax.plot(group["omega_v"], group["critical_pitch_deg"], marker="o", label=f"{mode}, ω_φ={omega_phi:g}")
        if not len(found):
            ax.text(0.5, 0.5, "no damping zero crossing in the swept pitch range", ha="center", va="center",
                    transform=ax.transAxes)
        ax.set_xlabel("lag frequency ω_v [per rev]")
        ax.set_ylabel("critical collective θ [deg] (nose-up +)")
        ax.set_title("Flutter boundary")
        ax.grid(alpha=0.3)
        if len(found):
            ax.legend(fontsize=7)
        files.append(_save(fig, study_dir / "flutter_boundary.png"))
    return files


