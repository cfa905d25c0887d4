"""Table and figures of the MROM convergence part (issue 5): ``mrom_error.csv``, ``mrom_error.png``
(relative error vs mode count) and ``wake_spectrum.png`` (multipliers z of the stored bases against the unit
circle), built from the ``mrom_error`` and ``mrom`` artifacts only."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

MROM_TABLES = {"mrom_error": ["pitch_deg", "motion", "frequency_per_rev", "n_modes", "static_correction",
                              "rel_error", "n_kept", "omega_v", "configuration"]}
MROM_FIGURES = ("mrom_error", "wake_spectrum")
_METADATA = {"Software": None}


def build_mrom_tables(plan, store) -> dict[str, pd.DataFrame]:
    rows, spectra = [], []
    for task in plan.ordered():
        if task.stage == "mrom_error":
            art = store.read(task.stage, task.key)
            if not art.meta.get("available", True):
                continue
            err, n_kept = art.arrays["rel_error"], art.arrays["n_kept"]
            lift_err = art.arrays.get("lift_rel_error", np.full(np.shape(err), np.nan))
            for a, motion in enumerate(art.meta["motions"]):
                for b, k in enumerate(task.config["frequencies_per_rev"]):
                    for c, n in enumerate(task.config["n_modes"]):
                        for d, static in enumerate(task.config["static_corrections"]):
                            rows.append({"pitch_deg": task.labels["pitch_deg"], "motion": motion,
                                         "frequency_per_rev": float(k), "n_modes": int(n),
                                         "static_correction": bool(static), "rel_error": float(err[a, b, c, d]),
                                         "n_kept": int(n_kept[c]), "omega_v": task.labels.get("omega_v"),
                                         "configuration": task.labels.get("configuration"),
                                         "method": task.labels.get("method", "mrom"),
                                         "lift_rel_error": float(lift_err[a, b, c, d])})
        elif task.stage == "mrom":
            art = store.read(task.stage, task.key)
            if "multipliers_real" in art.arrays:
                z = art.arrays["multipliers_real"] + 1j * art.arrays["multipliers_imag"]
                kind = "mrom"
            else:                       # balanced basis: the multipliers of its reduced transition
                z = np.linalg.eigvals(np.asarray(art.arrays["transition"]))
                kind = "balanced"
            spectra += [{"pitch_deg": task.labels["pitch_deg"], "real": float(v.real), "imag": float(v.imag),
                         "basis": kind} for v in z]
    return {"mrom_error": pd.DataFrame(rows, columns=MROM_TABLES["mrom_error"] + ["method", "lift_rel_error"]),
            "_spectrum": pd.DataFrame(spectra, columns=["pitch_deg", "real", "imag", "basis"])}


def markdown(tables) -> list[str]:
    """Report section: per reduced wake, collective and state count, the worst wake-dependent generalised-force
    and sectional-lift errors over the motions and frequencies, with the static correction (issue 5's case)."""
    err = tables["mrom_error"]
    err = err[err["static_correction"].astype(bool)]
    if not len(err):
        return []
    worst = (err.groupby(["method", "pitch_deg", "n_modes", "n_kept"], sort=False)[["rel_error", "lift_rel_error"]]
             .max().reset_index())
    worst["within_2_percent"] = worst[["rel_error", "lift_rel_error"]].max(axis=1) <= 0.02
    freqs = ", ".join(f"{k:g}" for k in sorted(err["frequency_per_rev"].unique()))
    lines = ["## Reduced wakes for prescribed harmonic motion", "",
             f"Worst relative error over the motions ({', '.join(dict.fromkeys(err['motion']))}) and the frequencies "
             f"({freqs} per rev), with the static correction, of the wake-dependent generalised force "
             "(`rel_error`) and sectional lift (`lift_rel_error`, max over strips); every case is in "
             "`mrom_error.csv`.", "",
             "| method | pitch_deg | n_modes | n_kept | rel_error | lift_rel_error | within_2_percent |",
             "|---|---|---|---|---|---|---|"]
    for _, r in worst.iterrows():
        lines.append(f"| {r['method']} | {r['pitch_deg']:g} | {int(r['n_modes'])} | {int(r['n_kept'])} | "
                     f"{r['rel_error']:.4g} | {r['lift_rel_error']:.4g} | {'yes' if r['within_2_percent'] else 'no'} |")
    return lines + [""]


_METHOD_TITLES = {"mrom": "paper's MROM (wake eigenmodes, largest |z|)",
                  "balanced": "balanced truncation (Kutta input -> body potential)",
                  "band_balanced": "band-balanced (blade ports, band 0..mrom.band_per_rev)"}


def write_mrom_figures(tables, study_dir: Path) -> list[Path]:
    """``mrom_error.png``: per reduced wake (columns) and metric (rows), the worst error over the motions
    (pitch, plunge) and the frequencies of the study against the states kept, one colour per collective,
    solid with and dotted without static correction; the 2 % line of issue 5.  ``wake_spectrum.png``."""
    files = []
    err = tables["mrom_error"]
    metrics = [("rel_error", "worst ||Q_red − Q_direct|| / ||Q_direct|| [-]\n(wake part of generalised force)")]
    if "lift_rel_error" in err and err["lift_rel_error"].notna().any():
        metrics.append(("lift_rel_error", "worst max|L_red − L_direct| / max|L_direct| [-]\n"
                                          "(wake part of sectional lift, over strips)"))
    methods = list(dict.fromkeys(err["method"])) or ["mrom"]
    pitches = sorted(err["pitch_deg"].unique())
    freqs = ", ".join(f"{k:g}" for k in sorted(err["frequency_per_rev"].unique()))
    motions = " and ".join(dict.fromkeys(err["motion"]))
    fig, axes = plt.subplots(len(metrics), len(methods), figsize=(4.6 * len(methods), 3.9 * len(metrics)),
                             constrained_layout=True, squeeze=False, sharey="row")
    for row, (metric, ylabel) in enumerate(metrics):
        for col, method in enumerate(methods):
            ax = axes[row][col]
            g = err[err["method"] == method]
            worst = g.groupby(["pitch_deg", "static_correction", "n_kept"])[metric].max().reset_index()
            for (pitch, static), w in worst.groupby(["pitch_deg", "static_correction"], sort=True):
                color = plt.cm.viridis(pitches.index(pitch) / max(1, len(pitches) - 1))
                ax.semilogy(w["n_kept"], w[metric], "-o" if static else ":s", ms=4, color=color,
                            label=f"θ = {pitch:g}°, {'with' if static else 'without'} static correction")
            ax.axhline(0.02, color="r", lw=0.8, ls="--", label="2 % (issue 5)")
            ax.set_xlabel("wake states kept [-] (eigenmodes: conjugate pairs whole)")
            if col == 0:
                ax.set_ylabel(ylabel)
            if row == 0:
                ax.set_title(_METHOD_TITLES.get(method, method), fontsize=9)
            ax.grid(alpha=0.3, which="both")
    axes[0][0].legend(fontsize=6, loc="lower left")
    fig.suptitle(f"Reduced wake vs the direct wake, unit harmonic {motions} (first torsion / flap mode) at "
                 f"{freqs} per rev: worst over motions and frequencies (all cases in mrom_error.csv)", fontsize=9)
    path = study_dir / "mrom_error.png"
    fig.savefig(path, dpi=110, metadata=_METADATA)
    plt.close(fig)
    files.append(path)

    fig, ax = plt.subplots(figsize=(6, 6), constrained_layout=True)
    t = np.linspace(0, 2 * np.pi, 400)
    ax.plot(np.cos(t), np.sin(t), "k-", lw=0.8, label="unit circle |z| = 1")
    for (kind, pitch), g in tables["_spectrum"].groupby(["basis", "pitch_deg"]):
        ax.plot(g["real"], g["imag"], "o" if kind == "mrom" else "x", ms=4, mfc="none",
                label=f"θ={pitch:g}° ({'stored eigenbasis' if kind == 'mrom' else 'balanced reduced model'})")
    ax.set_xlabel("Re z [-] (multiplier per time step)")
    ax.set_ylabel("Im z [-]")
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="center")
    # zoom on z = 1, where the slow (accumulated last row) multipliers sit and stability is decided
    zoom = ax.inset_axes([0.04, 0.04, 0.38, 0.38])
    zoom.plot(np.cos(t), np.sin(t), "k-", lw=0.8)
    for i, ((kind, pitch), g) in enumerate(tables["_spectrum"].groupby(["basis", "pitch_deg"])):
        zoom.plot(g["real"], g["imag"], "o" if kind == "mrom" else "x", ms=3, mfc="none", color=f"C{i}")
    zoom.set_xlim(0.996, 1.001)
    zoom.set_ylim(-0.0025, 0.0025)
    zoom.set_title("near z = 1", fontsize=7)
    zoom.tick_params(labelsize=5)
    zoom.grid(alpha=0.3)
    ax.set_title("Wake-only multipliers (largest |z| kept) and\nbalanced-model multipliers, rigid geometry",
                 fontsize=9)
    path = study_dir / "wake_spectrum.png"
    fig.savefig(path, dpi=110, metadata=_METADATA)
    plt.close(fig)
    files.append(path)
    return files
