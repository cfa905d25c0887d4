"""The real smoke study (2-D strip model) end to end: the tables carry what rotorcore computes, with the
documented units and signs, and the command line runs it twice with the second run all cached."""

import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from pipeline.report import TABLES
from pipeline.run import run_study

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    from pipeline.app import compose_config

    outputs = tmp_path_factory.mktemp("smoke") / "outputs"
    cfg = compose_config([f"paths.root={outputs}", "cluster=sync", "+study=smoke"])
    manifest = run_study(cfg)
    from pipeline.analysis import load_results

    return cfg, manifest, load_results("smoke", root=outputs), outputs


def test_smoke_tables_match_direct_rotorcore_calls(smoke):
    from rotorcore.aero.strip import StripTheory
    from rotorcore.equilibrium import solve_equilibrium
    from rotorcore.params import RotorParameters
    from rotorcore.structure.beam import BladeModel

    cfg, _, tables, _ = smoke
    params = RotorParameters(**vars(cfg.rotor))
    blade = BladeModel(params, **vars(cfg.structure))
    aero = StripTheory(params)
    eq_table = tables["equilibrium"].set_index("pitch_deg")
    assert list(eq_table.index) == sorted(cfg.sweep.pitch_deg) and eq_table["converged"].all()
    for pitch_deg in cfg.sweep.pitch_deg:
        eq = solve_equilibrium(blade, aero, math.radians(pitch_deg), tol=cfg.solver.equilibrium_tol,
                               max_iter=cfg.solver.equilibrium_max_iter)
        row = eq_table.loc[pitch_deg]
        assert row["tip_flap"] == pytest.approx(eq.tip_flap, rel=1e-9, abs=1e-15)
        assert row["tip_lag"] == pytest.approx(eq.tip_lag, rel=1e-9, abs=1e-15)
        assert row["tip_torsion_deg"] == pytest.approx(math.degrees(eq.tip_torsion), rel=1e-9, abs=1e-13)
        assert row["thrust_coefficient"] == pytest.approx(eq.thrust_coefficient, rel=1e-9, abs=1e-15)


def test_smoke_tables_against_analytic_limits(smoke):
    cfg, _, tables, _ = smoke
    rotor = cfg.rotor
    sigma_a = rotor.n_blades * rotor.chord_over_R / math.pi * rotor.lift_slope
    eq = tables["equilibrium"].set_index("pitch_deg")
    for pitch_deg in cfg.sweep.pitch_deg:
        theta = math.radians(pitch_deg)
        inflow = sigma_a / 16 * (math.sqrt(1 + 64 * theta / (3 * sigma_a)) - 1)  # THEORY 3.1
        assert eq.loc[pitch_deg, "inflow_ratio"] == pytest.approx(inflow, rel=1e-9, abs=1e-15)
        # rigid-blade momentum thrust; the elastic nose-down twist lowers it a little
        thrust_rigid = 2 * inflow**2
        assert eq.loc[pitch_deg, "thrust_coefficient"] == pytest.approx(thrust_rigid, rel=0.15, abs=1e-12)
        if pitch_deg > 0:  # signs of the table columns: flap up, lag back (negative), torsion nose-down
            assert eq.loc[pitch_deg, "tip_flap"] > 0
            assert eq.loc[pitch_deg, "tip_lag"] < 0 and eq.loc[pitch_deg, "tip_torsion_deg"] < 0
    eig = tables["eigenvalues"]
    first = eig[(eig["pitch_deg"] == 0) & (eig["order"] == 1)].set_index("mode")
    # calibrated rotating frequencies at theta = 0 (aerodynamics shift them only slightly)
    assert first.loc["lag", "imag_per_rev"] == pytest.approx(rotor.omega_v, abs=5e-3)
    # lag damping at zero thrust is profile drag alone: -Re s ~ (gamma/8)(Cd0/a) (THEORY 3.2)
    profile = rotor.lock_number / 8 * rotor.cd0 / rotor.lift_slope
    assert -first.loc["lag", "real_per_rev"] == pytest.approx(profile, rel=0.1)
    assert np.allclose(eig["damping_ratio"], -eig["real_per_rev"] / np.hypot(eig["real_per_rev"],
                                                                             eig["imag_per_rev"]))
    assert eig["n_wake_states"].isna().all()  # strip theory has no wake states (the column stays empty)
    # kinetic-energy shares of each root's mode shape: rows sum to 1; at zero pitch (soft in-plane blade, the
    # bending directions far apart in frequency) each first root lives mostly in its own family
    shares = eig[["lag_energy_fraction", "flap_energy_fraction", "torsion_energy_fraction"]].to_numpy()
    assert np.all(shares >= 0) and np.allclose(shares.sum(axis=1), 1.0, rtol=0, atol=1e-12)
    assert first.loc["lag", "lag_energy_fraction"] > 0.99 and first.loc["flap", "flap_energy_fraction"] > 0.99


def test_smoke_time_response_starts_at_the_perturbed_equilibrium(smoke):
    cfg, _, tables, _ = smoke
    response, eq = tables["time_response"], tables["equilibrium"].set_index("pitch_deg")
    pitch = cfg.sweep.response_pitch_deg[0]
    start = response[(response["pitch_deg"] == pitch) & (response["psi_deg"] == 0)].iloc[0]
    for column in ("tip_lag", "tip_flap", "tip_torsion_deg"):
        assert start[column] == pytest.approx(cfg.solver.response_perturbation * eq.loc[pitch, column],
                                              rel=1e-9)
    assert response["psi_deg"].max() == pytest.approx(360 * cfg.solver.response_revolutions)
    assert np.allclose(np.diff(response["psi_deg"]), cfg.solver.dpsi_deg)


def test_smoke_leaves_tables_figures_and_report(smoke):
    _, manifest, tables, outputs = smoke
    folder = outputs / "studies" / "smoke"
    for name, columns in TABLES.items():
        assert list(tables[name].columns[: len(columns)]) == columns
    figures = sorted(p.name for p in folder.glob("*.png"))
    assert {"tip_deflections.png", "lag_damping.png", "root_locus.png", "time_response.png",
            "mode_composition.png"} <= set(figures)
    report = (folder / "report.md").read_text()
    assert all(f"]({name})" in report for name in figures)
    assert set(pd.read_csv(folder / "flutter_boundary.csv")["mode"]) == {"lag"}


def test_command_line_twice_second_run_all_cached(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    cmd = [sys.executable, "-m", "pipeline", "+study=smoke", "cluster=sync", "sweep.pitch_deg=[0,6]",
           "sweep.response_pitch_deg=[]", "sweep.flutter_modes=[]", f"paths.root={tmp_path / 'out'}"]
    first = subprocess.run(cmd, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300)
    assert first.returncode == 0, first.stderr
    csv = {n: (tmp_path / "out" / "studies" / "smoke" / f"{n}.csv").read_bytes() for n in TABLES}
    second = subprocess.run(cmd, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300)
    assert second.returncode == 0, second.stderr
    assert "0 computed" in second.stdout
    import json

    manifest = json.loads((tmp_path / "out" / "studies" / "smoke" / "manifest.json").read_text())
    assert {e["status"] for e in manifest["stages"]} == {"cached"}
    assert csv == {n: (tmp_path / "out" / "studies" / "smoke" / f"{n}.csv").read_bytes() for n in TABLES}
    assert list((tmp_path / "out" / "hydra" / "smoke").iterdir())  # Hydra's run logs


def test_a_newton_failure_names_the_point_exits_3_and_keeps_the_rest(tmp_path):
    """Equilibria that do not converge (here one Newton iteration allowed: the 0 deg point reaches 4e-9, not the
    1e-10 tolerance) are named with the solver's message on stderr and in report.md and manifest.json, the run
    still writes its tables (converged = False rows) and exits 3; with the default iterations the same study
    exits 0 and the warning is gone."""
    import json

    import pandas as pd

    env = {**os.environ, "PYTHONPATH": str(REPO)}
    base = [sys.executable, "-m", "pipeline", "+study=smoke", "cluster=sync", "sweep.pitch_deg=[0,6]",
            "sweep.response_pitch_deg=[]", "sweep.flutter_modes=[]", f"paths.root={tmp_path / 'out'}"]
    study = tmp_path / "out" / "studies" / "smoke"
    run = subprocess.run(base + ["solver.equilibrium_max_iter=1"], cwd=tmp_path, env=env, capture_output=True,
                         text=True, timeout=300)
    assert run.returncode == 3, run.stderr
    errors = [line for line in run.stderr.splitlines() if line.startswith("error: ")]
    assert len(errors) == 1 and "did not converge" in errors[0] and "pitch_deg=0" in errors[0], run.stderr
    assert "solver.equilibrium_max_iter" in errors[0]
    eq = pd.read_csv(study / "equilibrium.csv")
    assert not eq["converged"].any()
    manifest = json.loads((study / "manifest.json").read_text())
    assert [p["pitch_deg"] for p in manifest["unconverged_equilibria"]] == [0.0, 6.0]
    text = (study / "report.md").read_text()
    assert "## Warning: equilibrium not converged" in text and "2 of 2 equilibrium solutions failed" in text

    fixed = subprocess.run(base, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300)
    assert fixed.returncode == 0, fixed.stderr
    eq = pd.read_csv(study / "equilibrium.csv")
    assert eq["converged"].all()
    assert "Warning: equilibrium not converged" not in (study / "report.md").read_text()
    assert json.loads((study / "manifest.json").read_text())["unconverged_equilibria"] == []


def test_flutter_figure_names_configurations_and_the_points_that_never_cross():
    """With several configurations (flutter_sensitivity's values of R) every crossing is labelled with its
    configuration, and the configuration / model pairs without a crossing are listed in the legend."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pipeline.figures import flutter_boundary

    rows = [("panel3d", "R0", 2.79), ("strip2d", "R0", 3.34), ("panel3d", "R1", math.nan),
            ("strip2d", "R1", math.nan)]
    table = pd.DataFrame([{"aero_model": m, "omega_v": 1.2, "omega_w": 1.15, "omega_phi": 2.5, "method": "direct",
                           "n_modes": 0, "mode": "lag", "critical_pitch_deg": p, "configuration": c}
                          for m, c, p in rows])
    fig = flutter_boundary({"flutter_boundary": table})
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    plt.close(fig)
    assert [lab.split(":")[0] for lab in labels[:2]] == ["R0", "R0"]
    assert "panel3d" in labels[0] and "strip2d" in labels[1]
    assert labels[2].startswith("no crossing") and "R1 (panel3d)" in labels[2] and "R1 (strip2d)" in labels[2]
    assert "R0 (" not in labels[2]
    assert labels[3].startswith("paper, 3-D lag flutter onset")     # the paper's 11 deg for this blade
    # a reduced wake that misses the direct wake's crossing is listed with its method
    table = pd.concat([table, table.iloc[[0]].assign(method="mrom", n_modes=4, critical_pitch_deg=math.nan)])
    fig = flutter_boundary({"flutter_boundary": table})
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    plt.close(fig)
    missed = next(lab for lab in labels if lab.startswith("no crossing"))
    assert "R0 (panel3d mrom-4)" in missed and "R0 (panel3d direct)" not in missed


def test_damping_overlay_is_drawn_only_for_variants_of_one_blade():
    """damping_by_configuration overlays the configurations that share the blade frequencies (lag and flap
    axes, one curve per configuration, a single 2-D curve drawn once in black); with one configuration per
    blade there is nothing to overlay."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pipeline.figures import damping_by_configuration

    def rows(config, model, omega_v, sign):
        return [{"aero_model": model, "configuration": config, "omega_v": omega_v, "omega_w": 1.15,
                 "omega_phi": 2.5, "pitch_deg": p, "method": "direct", "n_modes": 0, "mode": mode,
                 "order": 1, "real_per_rev": sign * 0.01 * p, "imag_per_rev": 1.2}
                for p in (1.0, 2.0, 3.0) for mode in ("lag", "flap")]

    variants = pd.DataFrame(rows("all", "panel3d", 1.2, -1) + rows("all", "strip2d", 1.2, -2)
                            + rows("none", "panel3d", 1.2, 1))
    fig = damping_by_configuration({"eigenvalues": variants})
    assert len(fig.axes) == 2
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    colours = [line.get_color() for line in fig.axes[0].get_lines() if line.get_label() == "2-D strip theory"]
    plt.close(fig)
    assert labels == ["all: 3-D panel, direct wake", "2-D strip theory", "none: 3-D panel, direct wake"]
    assert colours == ["k"]
    # two blades with one configuration each (the paper study's soft / stiff / flutter blades): no overlay
    separate = pd.DataFrame(rows("soft", "panel3d", 0.7, -1) + rows("stiff", "panel3d", 1.5, -1))
    assert damping_by_configuration({"eigenvalues": separate}) is None


def test_flutter_rows_say_whether_a_root_without_crossing_is_stable_or_unstable_throughout():
    """An empty critical pitch means either 'stable at every swept pitch' or 'unstable at every swept pitch'
    (the paper's printed equations, aero.blade_velocity=none, give the second): swept_range_state tells them
    apart from the eigenvalues of the same point and wake, and the flutter figure names the unstable ones."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pipeline.figures import flutter_boundary
    from pipeline.report import _range_states

    point = {"aero_model": "panel3d", "omega_v": 1.2, "omega_w": 1.15, "omega_phi": 2.5, "method": "direct",
             "n_modes": 0}
    reals = {("all", "lag"): [-0.01, 0.02], ("all", "flap"): [-0.1, -0.2], ("none", "lag"): [0.01, 0.03],
             ("none", "flap"): [-0.1, -0.1], ("odd", "lag"): [-0.01, 0.01, -0.01]}
    eig = [{**point, "configuration": c, "mode": m, "order": 1, "imag_per_rev": 1.2, "real_per_rev": r,
            "pitch_deg": float(i)} for (c, m), values in reals.items() for i, r in enumerate(values)]
    eig.append({**point, "configuration": "none", "mode": "lag", "order": 2, "imag_per_rev": 4.0,
                "real_per_rev": -5.0, "pitch_deg": 0.0})                       # a higher root: not the family's
    flutter = [{**point, "configuration": c, "mode": m, "critical_pitch_deg": 0.5 if (c, m) == ("all", "lag")
                else math.nan} for c, m in reals]
    _range_states(flutter, eig)
    assert [f["swept_range_state"] for f in flutter] == ["crossing", "stable", "unstable", "stable", "mixed"]
    fig = flutter_boundary({"flutter_boundary": pd.DataFrame(flutter)})
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    plt.close(fig)
    missed = next(lab for lab in labels if lab.startswith("no crossing"))
    assert "none (panel3d) [lag unstable throughout]" in missed and "odd (panel3d)," in missed + ","


def test_key_results_list_configurations_that_share_another_ones_equilibrium():
    """Blade-velocity variants share one equilibrium per pitch (listed under the first configuration): the key
    results still give each variant its row, with that blade's deflections and its own lag damping."""
    from pipeline.report import _key_results

    point = {"aero_model": "panel3d", "omega_v": 1.2, "omega_w": 1.15, "omega_phi": 2.5}
    eq = pd.DataFrame([{**point, "configuration": "all", "pitch_deg": p, "tip_flap": 0.01 * p, "tip_lag": -0.001,
                        "tip_torsion_deg": -1.0, "thrust_coefficient": 0.001 * p, "converged": True}
                       for p in (1.0, 2.0)])
    eig = pd.DataFrame([{**point, "configuration": c, "pitch_deg": p, "method": "direct", "mode": "lag",
                         "order": 1, "real_per_rev": r * p, "imag_per_rev": 1.2}
                        for c, r in (("all", -0.01), ("none", 0.02)) for p in (1.0, 2.0)])
    key = _key_results({"equilibrium": eq, "eigenvalues": eig}).set_index("configuration")
    assert list(key.index) == ["all", "none"]
    assert key.loc["none", "tip_flap"] == key.loc["all", "tip_flap"] == pytest.approx(0.02)
    assert key.loc["none", "min_lag_damping"] == pytest.approx(-0.04)
    assert key.loc["all", "min_lag_damping"] == pytest.approx(0.01)


def test_long_reduced_wake_tables_are_summarised_per_reduced_wake():
    """reduced_wake_error.csv beyond REDUCED_TABLE_ROWS rows (flutter_boundary: 168) goes into report.md as one
    row per reduced wake: the worst root errors over the pitches, where the worst real part is, and how many
    points meet issue 6's 0.002 per rev / 2 %; the tip-history errors where histories exist."""
    from pipeline.report import REDUCED_TABLE_ROWS, _reduced_wake_summary

    rows = [{"configuration": "rotor", "omega_v": 1.2, "pitch_deg": float(p), "method": "mrom", "n_modes": n,
             "max_real_error_per_rev": (0.001 if p < 3 else 0.01 * p) / n, "max_frequency_rel_error": 0.001 * p,
             "worst_root": "torsion1", "tip_lag_error": 0.05 if p == 11 else math.nan}
            for n in (4, 20) for p in range(0, 26)]
    frame = pd.DataFrame(rows)
    assert len(frame) > REDUCED_TABLE_ROWS
    summary = _reduced_wake_summary(frame).set_index("n_modes")
    assert list(summary.index) == [4, 20]
    assert summary.loc[4, "pitch_range_deg"] == "0-25" and summary.loc[4, "at_pitch_deg"] == 25.0
    assert summary.loc[4, "max_real_error_per_rev"] == pytest.approx(0.25 / 4)
    assert summary.loc[20, "max_frequency_rel_error"] == pytest.approx(0.025)
    # 4 modes: only 0-2 deg within 0.002 per rev; 20 modes: 0-4 deg (0.01 p / 20 <= 0.002 up to p = 4), and the
    # frequency error 0.001 p stays within 2 % to 20 deg
    assert summary.loc[4, "within_criterion"] == "3 of 26" and summary.loc[20, "within_criterion"] == "5 of 26"
    assert summary.loc[4, "tip_lag_error"] == 0.05


def test_dry_run_lists_what_would_be_computed_and_writes_nothing(tmp_path):
    """dry_run=true on an empty cache: every task to compute, nothing written but Hydra's log folder; after
    the run: everything cached and the report current; after editing one rotor parameter: the stages that
    depend on it to compute again."""
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "pipeline", "+study=smoke", "cluster=sync", "sweep.pitch_deg=[0,6]",
           "sweep.response_pitch_deg=[]", "sweep.flutter_modes=[]", f"paths.root={out}"]

    def dry(*extra):
        done = subprocess.run([*cmd, *extra, "dry_run=true"], cwd=tmp_path, env=env, capture_output=True,
                              text=True, timeout=300)
        assert done.returncode == 0, done.stderr
        rows = {}
        for line in done.stdout.splitlines()[2:]:
            stage, tasks, cached, to_compute = line.split()[:4]
            rows[stage] = (int(tasks), int(cached), int(to_compute))
        return done.stdout.splitlines()[0], rows

    head, rows = dry()
    assert "nothing computed, no result written" in head and "report to write" in head
    assert rows and all(cached == 0 and to_compute == tasks for tasks, cached, to_compute in rows.values())
    assert not (out / "studies").exists() and not (out / "cache").exists()
    first = subprocess.run(cmd, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300)
    assert first.returncode == 0, first.stderr
    last = first.stdout.strip().splitlines()[-1]                 # "study smoke: N computed, 0 cached; ..."
    n_computed = int(last.split(": ", 1)[1].split(" computed")[0])
    assert n_computed == sum(tasks for tasks, _, _ in rows.values()) + 1      # + the report
    head, rows = dry()
    assert "report current" in head
    assert all(cached == tasks and to_compute == 0 for tasks, cached, to_compute in rows.values())
    head, edited = dry("rotor.omega_phi=4.0")
    assert "report to write" in head
    assert edited["equilibrium"][2] == edited["equilibrium"][0] > 0 and edited["eigen"][2] > 0


def test_mode_composition_plots_the_lag_and_flap_shares_of_the_direct_and_strip_roots():
    """mode_composition: one row per configuration, the first lag and first flap roots; per model the lag and
    flap shares from the table (reduced wakes left out); None for a table without the energy columns."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pipeline.figures import mode_composition

    rows = [{"aero_model": model, "configuration": "rotor", "omega_v": 1.2, "omega_w": 1.15, "omega_phi": 2.5,
             "pitch_deg": p, "method": method, "n_modes": n, "mode": mode, "order": 1, "real_per_rev": -0.01,
             "imag_per_rev": 1.2, "lag_energy_fraction": lag, "flap_energy_fraction": 1.0 - lag - 0.01,
             "torsion_energy_fraction": 0.01}
            for model, method, n in (("panel3d", "direct", 0), ("panel3d", "mrom", 4), ("strip2d", "direct", 0))
            for p in (2.0, 0.0, 4.0) for mode, lag in (("lag", 0.9 - 0.1 * p), ("flap", 0.02 * p))]
    fig = mode_composition({"eigenvalues": pd.DataFrame(rows)})
    assert len(fig.axes) == 2
    lines = {line.get_label(): line for line in fig.axes[0].get_lines()}
    plt.close(fig)
    assert sorted(lines) == ["2-D strip: flap share", "2-D strip: lag share", "3-D direct: flap share",
                             "3-D direct: lag share"]
    lag = lines["3-D direct: lag share"]
    assert list(lag.get_xdata()) == [0.0, 2.0, 4.0] and np.allclose(lag.get_ydata(), [0.9, 0.7, 0.5])
    without = pd.DataFrame(rows).drop(columns=["lag_energy_fraction", "flap_energy_fraction"])
    assert mode_composition({"eigenvalues": without}) is None
