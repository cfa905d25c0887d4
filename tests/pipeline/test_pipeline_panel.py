"""The 3-D panel stages end to end on a coarse rotor (8 x 4 panels, 15 deg step, 1-revolution prescribed wake):
artifacts hold what rotorcore computes, the tables carry it with the issue's columns, the MROM with every wake
mode reproduces the direct roots, and the reuse rules of the stage graph hold with the real stages."""

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from manifest_helpers import statuses

from pipeline.report import TABLES
from pipeline.run import run_study
from pipeline.store import ArtifactStore

COARSE = ("+study=smoke", "aero=panel3d", "aero.n_chordwise=8", "aero.n_spanwise=4", "solver.dpsi_deg=15",
          "wake=prescribed", "wake.revolutions=1", "sweep.pitch_deg=[6]", "sweep.response_pitch_deg=[6]",
          "solver.response_revolutions=1", "sweep.flutter_modes=[]", "sweep.methods=[direct,mrom]",
          "sweep.n_modes=[4]")
REFERENCE = Path(__file__).resolve().parents[1] / ".." / ".." / "shared" / "reference"


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    from pipeline.app import compose_config

    outputs = tmp_path_factory.mktemp("panel") / "outputs"

    def compose(*overrides):
        return compose_config([f"paths.root={outputs}", "cluster=sync", *COARSE, *overrides])

    manifest = run_study(compose())
    from pipeline.analysis import load_results

    return {"compose": compose, "manifest": manifest, "tables": load_results("smoke", root=outputs),
            "outputs": outputs, "store": ArtifactStore(outputs / "cache")}


def _assert_reuse(manifest, cached=(), computed=()):
    """Every task of the ``cached`` stages was read from the cache, every one of ``computed`` recomputed."""
    st = statuses(manifest)
    for stage in cached:
        assert set(st[stage]) == {"cached"}, stage
    for stage in computed:
        assert set(st[stage]) == {"computed"}, stage
    return st


def _artifact(run, stage, **labels):
    from pipeline.plan import build_plan
    from pipeline.stages import default_registry

    plan = build_plan(run["compose"](), default_registry())
    task = next(t for t in plan.by_stage(stage) if all(t.labels.get(k) == v for k, v in labels.items()))
    return run["store"].read(stage, task.key)


def test_every_panel_stage_runs_and_stores_its_arrays(run):
    st = statuses(run["manifest"])
    assert {k: len(v) for k, v in st.items()} == {"geometry": 1, "influence": 1, "mrom": 1, "equilibrium": 1,
                                                  "linearize": 1, "eigen": 2, "response": 2, "report": 1}
    assert all(set(v) == {"computed"} for v in st.values())
    geometry = _artifact(run, "geometry")
    markers = geometry.arrays["markers"]
    n_rows = markers.shape[1] - 2
    assert markers.shape == (2, n_rows + 2, 5, 3) and n_rows == round(360 / 15)
    assert float(geometry.arrays["dpsi"]) == pytest.approx(math.radians(15))
    # blade 0's trailing edge spans root cut-out to tip along x, behind the leading edge (y towards the
    # leading edge); the oldest wake row lies below the rotor (z up)
    assert markers[0, 0, 0, 0] == pytest.approx(0.1) and markers[0, 0, -1, 0] == pytest.approx(1.0)
    assert np.all(markers[0, 0, :, 1] < 0.0) and np.all(markers[:, -1, :, 2] < 0.0)
    influence = _artifact(run, "influence")
    n_strips, n_body = 2 * 4, influence.arrays["S"].shape[0]
    assert int(influence.arrays["n_strips"]) == n_strips and int(influence.arrays["n_rows"]) == n_rows
    assert influence.arrays["A11"].shape == (n_body + n_strips,) * 2
    assert influence.arrays["A12"].shape == (n_body + n_strips, n_strips * n_rows)
    basis = _artifact(run, "mrom")
    z = basis.arrays["multipliers_real"] + 1j * basis.arrays["multipliers_imag"]
    assert basis.arrays["right_real"].shape == (n_strips * n_rows, z.size) == basis.arrays["left_imag"].shape
    assert z.size >= 4 and np.all(np.diff(np.abs(z)) <= 1e-12)  # largest |z| first
    # they are eigen-triplets of the wake-only T of the stored influence matrices: T X = X diag(z), Y^T X = I
    from rotorcore.mrom import wake_only_system

    from pipeline.stages._panel import system_from_arrays
    from pipeline.stages._wakes import basis_from_arrays

    wake = wake_only_system(system_from_arrays(influence.arrays))
    assert basis.meta["method"] == "resolvent"               # rotorcore.mrom_resolvent, not the full eig
    assert basis.config["n_blades"] == 2                      # its multipliers from the blade-phasing blocks
    b = basis_from_arrays(basis.arrays, basis.meta["method"])
    tx = np.column_stack([wake.apply(b.right[:, k].real) + 1j * wake.apply(b.right[:, k].imag) for k in range(z.size)])
    assert np.abs(tx - b.right * z).max() < 1e-9 * np.abs(b.right).max()
    assert np.abs(b.left.T @ b.right - np.eye(z.size)).max() < 1e-9
    eq = _artifact(run, "equilibrium")
    assert eq.meta["converged"] and eq.arrays["step_norms"][-1] < 1e-6
    lin = _artifact(run, "linearize")
    n_dof = eq.arrays["q"].size
    assert lin.arrays["M"].shape == (n_dof, n_dof) and lin.arrays["force_phi"].shape == (n_dof, n_body + n_strips)
    assert lin.arrays["eq_A12"].shape == influence.arrays["A12"].shape
    # the deflected blade's matrices differ from the rigid ones, the layout does not
    assert not np.allclose(lin.arrays["eq_A11"], influence.arrays["A11"])


def test_tables_hold_the_rotorcore_chain(run):
    from rotorcore.aero.panel_aero import PanelAerodynamics, PanelSettings, hover_wake
    from rotorcore.aeroelastic3d import direct_wake_space, linearize_panel, panel_roots, solve_panel_equilibrium
    from rotorcore.params import RotorParameters
    from rotorcore.structure.beam import BladeModel

    cfg = run["compose"]()
    params = RotorParameters(**vars(cfg.rotor))
    blade = BladeModel(params, **vars(cfg.structure))
    settings = PanelSettings(n_chord=8, n_span=4, root_cutout=cfg.aero.root_cutout, dpsi=math.radians(15),
                             n_revolutions=1.0, wake_model="prescribed", last_row_factor=1 - cfg.wake.last_row_decay,
                             last_row_margin=cfg.wake.last_row_margin,
                             blend_age=math.radians(cfg.wake.near_wake_blend_deg))
    pitch = math.radians(6)
    aero = PanelAerodynamics(params, settings, pitch, hover_wake(params, settings, pitch).model.wake)
    peq = solve_panel_equilibrium(blade, aero)
    row = run["tables"]["equilibrium"].iloc[0]
    assert row["aero_model"] == "panel3d" and bool(row["converged"])
    assert row["tip_flap"] == pytest.approx(peq.equilibrium.tip_flap, rel=1e-9)
    assert row["tip_lag"] == pytest.approx(peq.equilibrium.tip_lag, rel=1e-9)
    assert row["tip_torsion_deg"] == pytest.approx(math.degrees(peq.equilibrium.tip_torsion), rel=1e-9)
    assert row["thrust_coefficient"] == pytest.approx(peq.equilibrium.thrust_coefficient, rel=1e-9)
    # the rigid hover wake behind it, from the geometry artifact
    geometry = _artifact(run, "geometry")
    assert row["hover_thrust_coefficient"] == pytest.approx(float(geometry.arrays["thrust_coefficient"]), rel=1e-12)
    assert bool(row["wake_converged"]) == geometry.meta["wake_converged"]
    # 6 deg: the wake is the fixed point (its C_T = the C_T on it, to the iteration's tolerance), no floor
    assert row["wake_thrust_coefficient"] == pytest.approx(row["hover_thrust_coefficient"], rel=2e-3)
    # signs at positive collective: flap up, lag back
    assert row["tip_flap"] > 0 and row["tip_lag"] < 0
    roots = panel_roots(lin := linearize_panel(blade, aero, peq), blade, direct_wake_space(lin))
    eig = run["tables"]["eigenvalues"]
    direct = eig[eig["method"] == "direct"]
    assert len(direct) == len(roots)
    from rotorcore.aeroelastic3d import root_energy_fractions
    energy = root_energy_fractions(lin, blade, roots)
    shares = ["lag_energy_fraction", "flap_energy_fraction", "torsion_energy_fraction"]
    for r, e in zip(roots, energy):
        match = direct[(direct["mode"] == r.mode) & (direct["order"] == r.order)].iloc[0]
        assert complex(match["real_per_rev"], match["imag_per_rev"]) == pytest.approx(r.s, abs=1e-7)
        np.testing.assert_allclose(match[shares].to_numpy(dtype=float), e, rtol=0, atol=1e-7)
    # MROM-4: basis of the rigid geometry's wake-only system, projected onto the equilibrium transition
    from rotorcore.aeroelastic3d import modal_wake_space
    from rotorcore.aero.panel_aero import dynamic_system
    from rotorcore.mrom import wake_eigenbasis, wake_only_system

    rigid = dynamic_system(hover_wake(params, settings, pitch).model.system, settings)   # as the influence stage
    basis = wake_eigenbasis(wake_only_system(rigid), n_modes=4)
    modal = panel_roots(lin, blade, modal_wake_space(lin, basis, 4, static_correction=True))
    mrom = eig[eig["method"] == "mrom"]
    assert len(mrom) == len(modal)
    for r in modal:
        match = mrom[(mrom["mode"] == r.mode) & (mrom["order"] == r.order)].iloc[0]
        assert complex(match["real_per_rev"], match["imag_per_rev"]) == pytest.approx(r.s, abs=1e-7)
    for name, columns in TABLES.items():
        assert list(run["tables"][name].columns[: len(columns)]) == columns, name
    assert set(eig["method"]) == {"direct", "mrom"} and set(eig.loc[eig["method"] == "mrom", "n_modes"]) == {4}
    assert {"lag", "flap", "torsion"} <= set(eig["mode"])
    # first lag root near the rotating lag frequency, damped
    lag = direct[(direct["mode"] == "lag") & (direct["order"] == 1)].iloc[0]
    assert lag["imag_per_rev"] == pytest.approx(cfg.rotor.omega_v, abs=0.05) and lag["real_per_rev"] < 0


def test_time_response_starts_at_the_perturbed_equilibrium_for_both_methods(run):
    cfg = run["compose"]()
    response, eq = run["tables"]["time_response"], run["tables"]["equilibrium"].iloc[0]
    assert set(zip(response["method"], response["n_modes"])) == {("direct", 0), ("mrom", 4)}
    for _, history in response.groupby("method"):
        start = history[history["psi_deg"] == 0].iloc[0]
        for column in ("tip_lag", "tip_flap", "tip_torsion_deg"):
            assert start[column] == pytest.approx(cfg.solver.response_perturbation * eq[column], rel=1e-9)
        assert np.allclose(np.diff(history["psi_deg"]), 15.0) and history["psi_deg"].max() == pytest.approx(360)
    cpu = run["tables"]["cpu_time"]
    rows = cpu[cpu["stage"] == "response"].set_index("method")
    assert rows.loc["direct", "ratio_to_direct"] == pytest.approx(1.0)
    assert rows.loc["mrom", "march_cpu_s"] > 0 and np.isfinite(rows.loc["mrom", "march_ratio_to_direct"])


def test_changing_n_modes_within_the_basis_reuses_everything_up_to_linearize(run):
    manifest = run_study(run["compose"]("sweep.n_modes=[2,4]"))
    st = _assert_reuse(manifest, cached=("geometry", "influence", "mrom", "equilibrium", "linearize"))
    # direct and MROM-4 reused, MROM-2 new (eigen and response)
    assert sorted(st["eigen"]) == sorted(st["response"]) == ["cached", "cached", "computed"]
    eig = pd.read_csv(run["outputs"] / "studies" / "smoke" / "eigenvalues.csv")
    assert set(eig.loc[eig["method"] == "mrom", "n_modes"]) == {2, 4}


def test_mrom_with_every_wake_mode_reproduces_the_direct_roots(run):
    # 10_000 exceeds the wake size: the whole rigid-geometry basis is kept; projected onto the deflected
    # blade's transition (Z = Y^T T X) it is a similarity transform (X Y^T = I), so the roots are the direct ones
    manifest = run_study(run["compose"]("sweep.n_modes=[4,10000]", "sweep.response_pitch_deg=[]"))
    assert statuses(manifest)["mrom"] == ["computed"]  # a larger basis (largest n_modes of the sweep)
    eig = pd.read_csv(run["outputs"] / "studies" / "smoke" / "eigenvalues.csv")
    direct = eig[eig["method"] == "direct"].set_index(["mode", "order"])
    full = eig[(eig["method"] == "mrom") & (eig["n_modes"] == 10000)].set_index(["mode", "order"])
    assert len(full) == len(direct)
    # the state count each row's wake has: the whole wake for direct and for MROM-10000 (labelled with the number
    # asked for), the 4 modes kept (a conjugate pair is never split, so 4 or 5) for MROM-4
    states = eig.groupby(["method", "n_modes"])["n_wake_states"].agg(["min", "max"])
    assert (states["min"] == states["max"]).all()
    n_wake = int(states.loc[("direct", 0), "min"])
    assert n_wake > 100 and int(states.loc[("mrom", 10000), "min"]) == n_wake
    assert int(states.loc[("mrom", 4), "min"]) in (4, 5)
    for key, row in direct.iterrows():
        assert full.loc[key, "real_per_rev"] == pytest.approx(row["real_per_rev"], abs=1e-6)
        assert full.loc[key, "imag_per_rev"] == pytest.approx(row["imag_per_rev"], abs=1e-6)


def test_changing_blade_phasing_reuses_the_equilibrium(run):
    """aero.phasing changes the perturbation model only: the steady equilibrium (and the rigid wake, its
    eigenbasis) are reused, linearize and the roots recomputed, and they differ from the collective ones."""
    manifest = run_study(run["compose"]("aero.phasing=differential"))
    _assert_reuse(manifest, cached=("geometry", "influence", "mrom", "equilibrium"),
                  computed=("linearize", "eigen", "response"))
    eig = pd.read_csv(run["outputs"] / "studies" / "smoke" / "eigenvalues.csv")
    collective = run["tables"]["eigenvalues"]
    pick = lambda t: t[(t["method"] == "direct") & (t["mode"] == "flap") & (t["order"] == 1)].iloc[0]
    assert abs(pick(eig)["real_per_rev"] - pick(collective)["real_per_rev"]) > 1e-3
    run_study(run["compose"]())                     # the module's outputs back to the collective run (cached)


def test_blade_velocity_ablation_reuses_the_equilibrium_and_reaches_the_flutter_chain(run):
    """aero.blade_velocity=none (the paper's printed Eqs. 10, 13, 14) changes the perturbation loads only: the
    equilibrium and the wake basis are reused; the stored linear model has no blade-velocity sensitivities; the
    roots differ; and the flutter search's in-process chain builds the same model as the stage."""
    from pipeline.plan import build_plan
    from pipeline.stages import default_registry
    from pipeline.stages._wakes import equilibrium_chain

    manifest = run_study(run["compose"]("aero.blade_velocity=none"))
    _assert_reuse(manifest, cached=("geometry", "influence", "mrom", "equilibrium"),
                  computed=("linearize", "eigen", "response"))
    plan = build_plan(run["compose"]("aero.blade_velocity=none"), default_registry())
    task = plan.by_stage("linearize")[0]
    art = run["store"].read("linearize", task.key)
    assert art.meta["blade_velocity"] == "none"
    assert not np.any(art.arrays["rhs_y"]) and not np.any(art.arrays["force_y"])
    assert np.any(_artifact(run, "linearize").arrays["rhs_y"])          # the default keeps them
    _, lin, _ = equilibrium_chain(task.config, 6.0)
    assert lin.blade_velocity == "none" and not np.any(lin.loads.rhs_y) and not np.any(lin.loads.force_y)
    np.testing.assert_allclose(lin.loads.force_q, art.arrays["force_q"], rtol=1e-9, atol=1e-12)
    eig = pd.read_csv(run["outputs"] / "studies" / "smoke" / "eigenvalues.csv")
    pick = lambda t: t[(t["method"] == "direct") & (t["mode"] == "flap") & (t["order"] == 1)].iloc[0]
    assert pick(eig)["real_per_rev"] > pick(run["tables"]["eigenvalues"])["real_per_rev"] + 1e-2  # less damped
    run_study(run["compose"]())                     # the module's outputs back to the default run (cached)


def test_configurations_sharing_an_equilibrium_each_get_its_rows(run):
    """Blade-velocity variants of one blade rest on one equilibrium task per pitch; equilibrium.csv lists it
    under every configuration (identical values; shared_equilibrium names the first), and the tip-deflection
    figure draws it once."""
    from pipeline.plan import build_plan
    from pipeline.stages import default_registry

    variants = "sweep.configurations=[{label:full,blade_velocity:all},{label:printed,blade_velocity:none}]"
    cfg = run["compose"](variants, "sweep.response_pitch_deg=[]", "sweep.methods=[direct]", "sweep.n_modes=[0]")
    plan = build_plan(cfg, default_registry())
    assert len(plan.by_stage("equilibrium")) == 1 and len(plan.by_stage("eigen")) == 2
    run_study(cfg)
    eq = pd.read_csv(run["outputs"] / "studies" / "smoke" / "equilibrium.csv", keep_default_na=False)
    assert eq["configuration"].tolist() == ["full", "printed"]
    assert eq["shared_equilibrium"].tolist() == ["", "full"]
    for column in ("tip_lag", "tip_flap", "tip_torsion_deg", "thrust_coefficient"):
        assert eq[column].iloc[0] == eq[column].iloc[1]
    eig = pd.read_csv(run["outputs"] / "studies" / "smoke" / "eigenvalues.csv")
    assert set(eig["configuration"]) == {"full", "printed"}
    run_study(run["compose"]())                     # the module's outputs back to the default run (cached)


def test_changing_omega_v_reuses_geometry_influence_and_basis(run):
    manifest = run_study(run["compose"]("rotor.omega_v=0.8"))
    _assert_reuse(manifest, cached=("geometry", "influence", "mrom"),
                  computed=("equilibrium", "linearize", "eigen", "response"))
    eig = pd.read_csv(run["outputs"] / "studies" / "smoke" / "eigenvalues.csv")
    lag = eig[(eig["method"] == "direct") & (eig["mode"] == "lag") & (eig["order"] == 1)].iloc[0]
    assert lag["omega_v"] == 0.8 and lag["imag_per_rev"] == pytest.approx(0.8, abs=0.05)


def test_prescribed_wake_residual_counts_the_floor():
    """thrust.csv's wake_last_change for a prescribed wake: how far the wake's C_T (C_w) is from its fixed point
    C_w = max(C_T, floor); 0 on a floored wake whose C_T stays under the floor (a coned rotor at zero collective)."""
    from pipeline.hover_report import _prescribed_residual

    assert _prescribed_residual(2.05e-5, 2.5e-4, 2.5e-4) == 0.0
    assert _prescribed_residual(3.0e-4, 2.5e-4, 2.5e-4) == pytest.approx(1.0 / 6.0)     # C_T over the floor
    assert _prescribed_residual(4.22e-3, 4.224e-3, 2.5e-4) == pytest.approx(4e-6 / 4.22e-3)
    assert _prescribed_residual(4.22e-3, 4.224e-3, None) == pytest.approx(4e-6 / 4.22e-3)
    assert math.isnan(_prescribed_residual(0.0, 1e-6, None)) and math.isnan(_prescribed_residual(1e-3, None, 0.0))


def test_free_wake_window_spread():
    """thrust.csv's wake_window_change for a free wake: C_T's spread over the last 3 sweeps over its smallest
    |C_T| (what wake.free_wake_stop=window holds below 0.5 %); nan with fewer than 4 values or a zero C_T."""
    from pipeline.hover_report import _window_spread

    assert _window_spread(np.array([9.0, 4.0, 4.02, 3.99, 4.01])) == pytest.approx(0.03 / 3.99)
    assert _window_spread(-np.array([4.0, 4.02, 3.99, 4.01])) == pytest.approx(0.03 / 3.99)
    assert math.isnan(_window_spread(np.array([4.0, 4.02, 3.99]))) and math.isnan(_window_spread(np.zeros(5)))


def test_hover_study_tables_figures_and_compressibility(tmp_path):
    from pipeline.app import compose_config
    from pipeline.hover_report import HOVER_FIGURES, HOVER_TABLES

    outputs = tmp_path / "outputs"
    cfg = compose_config([f"paths.root={outputs}", "cluster=sync", "+study=caradonna_tung", "aero.n_chordwise=8",
                          "aero.n_spanwise=6", "solver.dpsi_deg=15", "wake.revolutions=1",
                          "hover.wake_models=[prescribed]",
                          # plain Landgrebe without far wake: on this very coarse rotor the Betz roll-up with a
                          # far wake gives a negative c_n at the root strip (tables are tested here, not physics)
                          "wake.prescribed_rollup=false", "wake.far_revolutions=0"])
    manifest = run_study(cfg)
    assert {k: len(v) for k, v in statuses(manifest).items()} == {"geometry": 1, "hover": 1, "report": 1}
    folder = outputs / "studies" / "caradonna_tung"
    tables = {name: pd.read_csv(folder / f"{name}.csv") for name in HOVER_TABLES}
    for name, columns in HOVER_TABLES.items():
        assert list(tables[name].columns) == columns, name
    thrust = tables["thrust"].set_index("compressibility")
    store = ArtifactStore(outputs / "cache")
    geometry = store.read("geometry", next(e["key"] for e in manifest["stages"] if e["stage"] == "geometry"))
    # the incompressible C_T is the hover solution's; Prandtl-Glauert raises it by at most 1/sqrt(1 - M_tip^2)
    assert thrust.loc["none", "thrust_coefficient"] == pytest.approx(float(geometry.arrays["thrust_coefficient"]),
                                                                     rel=1e-9)
    ratio = thrust.loc["prandtl_glauert", "thrust_coefficient"] / thrust.loc["none", "thrust_coefficient"]
    assert 1.0 < ratio < 1.0 / math.sqrt(1.0 - cfg.hover.tip_mach**2)
    # the printed 0.5 deg precone (conf/hover/caradonna_tung.yaml) builds the blades: the trailing edge, where
    # the wake starts, rises along blade 0's span at tan(precone)
    assert cfg.hover.precone_deg == 0.5
    te = np.asarray(geometry.arrays["markers"])[0, 0]                          # (n_span + 1, 3)
    assert np.diff(te[:, 2]) / np.diff(te[:, 0]) == pytest.approx(np.full(len(te) - 1, math.tan(math.radians(0.5))),
                                                                  rel=1e-6)
    # the wake iteration's outcome travels from the geometry artifact into thrust.csv
    assert geometry.meta["wake_converged"] is True
    assert bool(thrust.loc["none", "wake_converged"]) and thrust["rollup_station"].isna().all()   # roll-up off
    history = np.asarray(geometry.arrays["thrust_history"])                # C_T per wake iteration
    assert (thrust["wake_iterations"] == len(history) - 1).all() and len(history) > 1
    # the prescribed wake's: the relative change of its geometry's C_T one more fixed-point step would make,
    # within the fixed point's tolerance (1e-3) where wake_converged
    c_t, c_w = float(geometry.arrays["thrust_coefficient"]), geometry.meta["wake_thrust_coefficient"]
    gap = abs(max(c_t, cfg.wake.min_thrust_coefficient) - c_w) / c_t
    assert thrust["wake_last_change"].to_numpy() == pytest.approx(np.full(2, gap), rel=1e-9)
    assert gap <= 1e-3
    assert thrust["wake_window_change"].isna().all()                       # a root search, not a relaxation
    measured_ct = pd.read_csv(REFERENCE / "caradonna_tung_1981_thrust_CT_theta8.csv", comment="#")
    assert thrust.loc["none", "measured_thrust_coefficient"] == pytest.approx(float(measured_ct["CT"].iloc[0]))
    pressure = tables["pressure"]
    assert sorted(pressure["r_over_R"].unique()) == pytest.approx(sorted(cfg.hover.stations))
    assert set(pressure["surface"]) == {"upper", "lower"} and np.isfinite(pressure["cp"]).all()
    # lifting section at 8 deg: suction on the upper surface, pressure side below, mid chord
    mid = pressure[(pressure["x_over_c"] == 0.3) & (pressure["compressibility"] == "none")]
    assert (mid[mid["surface"] == "upper"]["cp"].to_numpy() < mid[mid["surface"] == "lower"]["cp"].to_numpy()).all()
    error = tables["pressure_error"]
    measured = pd.read_csv(REFERENCE / "caradonna_tung_1981_cp_table17_theta8_1250rpm_M0439.csv", comment="#")
    assert error["n_taps"].sum() == 2 * len(measured)  # every tap, once per compressibility variant
    # the exact 2-D potential-flow floor at the measured section loading is independent of the 3-D model: at
    # 0.68 R it is small on both surfaces (measured 0.026 / 0.051); at 0.80 R upper the tap printed at x/c = 0.00
    # (Cp -0.375, where the nose of a lifting section has Cp ~ +0.6) puts it at 0.251
    floor = error[error["compressibility"] == "none"].set_index(["r_over_R", "surface"])["rms_error_2d_potential"]
    assert floor.loc[(0.68, "upper")] < 0.06 and floor.loc[(0.68, "lower")] < 0.06
    assert floor.loc[(0.80, "upper")] > 0.2 and floor.loc[(0.80, "lower")] < 0.06
    loads = tables["sectional_loads"]
    assert (loads["normal_force_coefficient"] > 0).all()
    assert len(tables["wake_geometry"]) and (tables["wake_geometry"]["age_deg"].max() > 300)
    report = (folder / "report.md").read_text()
    for name in HOVER_FIGURES:
        assert (folder / f"{name}.png").stat().st_size > 10_000
        assert f"]({name}.png)" in report
    # a hover-only study: the blade figures are written (every study leaves the same files) as "not part of this
    # study" cards, but report.md shows only what has data, and neither the Table-1 blade's config groups
    assert (folder / "tip_deflections.png").is_file() and "tip_deflections.png" not in report
    assert report.count("![") == len(HOVER_FIGURES)
    assert "Parts: hover" in report and "- **hover**:" in report
    assert "- **rotor**:" not in report and "- **structure**:" not in report and "omega_v" not in report
    assert "blade_velocity" not in report and "phasing" not in report and "n_chordwise=8" in report


def test_hover_study_matches_measured_data_by_collective_and_tip_mach(tmp_path):
    """Measured files with several collectives and rotor speeds (as the report's tables are): each computed
    collective gets the rows of its own theta_c_deg at the study's hover.tip_mach; a collective without data
    gets none.  The second collective and the other speed are synthetic copies of the 8 deg table (plumbing,
    not physics): 5 deg with Cp x 0.6, and 8 deg at M_tip 0.877 with Cp x 3, which must not be used."""
    from pipeline.app import compose_config

    cp8 = pd.read_csv(REFERENCE / "caradonna_tung_1981_cp_table17_theta8_1250rpm_M0439.csv", comment="#")
    cp5 = cp8.assign(theta_c_deg=5, Cp=0.6 * cp8["Cp"])
    fast = cp8.assign(omega_rpm=2500, M_tip=0.877, Cp=3.0 * cp8["Cp"])
    pd.concat([fast, cp8, cp5]).to_csv(tmp_path / "cp.csv", index=False)
    ct = pd.read_csv(REFERENCE / "caradonna_tung_1981_thrust_CT_theta8.csv", comment="#")
    extra = pd.DataFrame([{"theta_c_deg": 8, "M_tip": 0.877, "CT": 0.9}, {"theta_c_deg": 5, "M_tip": 0.439,
                                                                            "CT": 0.002}])
    pd.concat([extra.iloc[[0]], ct, extra.iloc[[1]]]).to_csv(tmp_path / "ct.csv", index=False)
    outputs = tmp_path / "outputs"
    cfg = compose_config([f"paths.root={outputs}", "cluster=sync", "+study=caradonna_tung", "aero.n_chordwise=8",
                          "aero.n_spanwise=6", "solver.dpsi_deg=15", "wake.revolutions=1",
                          "hover.wake_models=[prescribed]", "wake.prescribed_rollup=false", "wake.far_revolutions=0",
                          "sweep.pitch_deg=[5,8,10]", f"hover.reference_cp={tmp_path / 'cp.csv'}",
                          f"hover.reference_thrust={tmp_path / 'ct.csv'}"])
    run_study(cfg)
    folder = outputs / "studies" / "caradonna_tung"
    thrust = pd.read_csv(folder / "thrust.csv")
    measured = thrust.groupby("pitch_deg")["measured_thrust_coefficient"].first()
    assert measured.loc[5.0] == 0.002 and measured.loc[8.0] == pytest.approx(0.00459) and np.isnan(measured.loc[10.0])
    error = pd.read_csv(folder / "pressure_error.csv")
    assert set(error["pitch_deg"]) == {5.0, 8.0}
    taps = error.groupby(["pitch_deg", "compressibility"])["n_taps"].sum()
    assert (taps == len(cp8)).all()                      # one table per collective, the fast one left out
    # the 2-D potential floor follows each collective's own taps: the 5 deg loading is 0.6 of the 8 deg one
    floor = error[(error["compressibility"] == "none") & (error["surface"] == "lower")].set_index(
        ["pitch_deg", "r_over_R"])["rms_error_2d_potential"]
    assert floor.loc[(5.0, 0.68)] != pytest.approx(floor.loc[(8.0, 0.68)], rel=1e-3)
    # the same 8 deg errors as with the shipped single-condition file (the synthetic rows change nothing there)
    ref = compose_config([f"paths.root={tmp_path / 'ref'}", "cluster=sync", "+study=caradonna_tung",
                          "aero.n_chordwise=8", "aero.n_spanwise=6", "solver.dpsi_deg=15", "wake.revolutions=1",
                          "hover.wake_models=[prescribed]", "wake.prescribed_rollup=false", "wake.far_revolutions=0",
                          "sweep.pitch_deg=[8]"])
    run_study(ref)
    single = pd.read_csv(tmp_path / "ref" / "studies" / "caradonna_tung" / "pressure_error.csv")
    columns = ["r_over_R", "surface", "compressibility", "n_taps", "rms_error", "rms_error_2d_potential"]
    pd.testing.assert_frame_equal(error[error["pitch_deg"] == 8.0][columns].reset_index(drop=True),
                                  single[columns].reset_index(drop=True))


def test_panel_flutter_search_brackets_on_the_grid_then_brent(monkeypatch):
    """The 3-D flutter stage on a closed-form stand-in for the chain: Re s(lag) = 0.01 (theta - 7.3 deg)."""
    import rotorcore.aeroelastic3d as a3d

    from pipeline.stages import flutter
    from pipeline.store import Artifact

    class Root:
        def __init__(self, s):
            self.s, self.z, self.mode, self.order, self.iterations = s, np.exp(s), "lag", 1, 1

    def fake_chain(config, pitch_deg, basis_n_modes=None, basis_kind="mrom"):
        return None, pitch_deg, None

    monkeypatch.setattr(flutter, "equilibrium_chain", fake_chain)
    monkeypatch.setattr(flutter, "wake_space", lambda lin, *a: lin)
    asked = []

    def fake_roots(lin, blade, space, roots=None):
        asked.append(roots)
        return [Root(complex(0.01 * (space - 7.3), 0.7))]

    monkeypatch.setattr(a3d, "panel_roots", fake_roots)

    def eigen(pitch):
        return Artifact("eigen", "k", arrays={"s": np.array([0.01 * (pitch - 7.3) + 0.7j, -0.3 + 1.1j]),
                                              "order": np.array([1, 1])}, meta={"mode": ["lag", "flap"]})

    grid = [0.0, 5.0, 10.0, 15.0]
    config = {"aero": {"model": "panel3d"}, "mode": "lag", "method": "direct", "n_modes": 0,
              "static_correction": False, "pitch_grid_deg": grid, "pitch_xtol_deg": 1e-4}
    out = flutter.STAGE.compute(config, {f"eigen@{p:g}": eigen(p) for p in grid})
    assert out.meta["found"] and math.degrees(float(out.arrays["critical_pitch"])) == pytest.approx(7.3, abs=1e-3)
    assert np.all(np.degrees(out.arrays["evaluated_pitch"]) >= 5.0) and np.all(
        np.degrees(out.arrays["evaluated_pitch"]) <= 10.0)  # Brent stays inside the grid bracket
    assert asked and all(r == [("lag", 1)] for r in asked)   # between grid points only the family's root
    out = flutter.STAGE.compute({**config, "mode": "flap"}, {f"eigen@{p:g}": eigen(p) for p in grid})
    assert not out.meta["found"] and math.isnan(float(out.arrays["critical_pitch"]))


@pytest.mark.parametrize("case", ["linear", "square_root", "jump", "lost"])
def test_panel_flutter_search_tells_a_crossing_from_a_jump_and_reports_a_lost_root(monkeypatch, case):
    """Re s(lag) on closed-form stand-ins for the chain: a linear crossing and a square-root branch (a root
    collision just below the zero, the steepest smooth case) are "crossing"s; a step across zero (a reduced
    wake keeping other modes above 7.3 deg) is a "jump" at 7.3 deg with its two values; a continuation that
    loses the root inside the bracket stops the search with the narrowed bracket and no onset."""
    import rotorcore.aeroelastic3d as a3d

    from pipeline.stages import flutter
    from pipeline.store import Artifact

    def real(p):
        if case == "square_root":       # zero at 6.9 + 0.0625 deg, infinite slope at 6.9 deg
            return -0.05 + 0.2 * math.sqrt(max(p - 6.9, 0.0))
        if case == "jump":
            return -0.1 - 0.01 * (7.3 - p) if p < 7.3 else 0.4 + 0.01 * (p - 7.3)
        return 0.01 * (p - 7.3) + 0.001 * (p - 7.3) ** 2

    class Root:
        def __init__(self, s):
            self.s, self.z, self.mode, self.order, self.iterations = s, np.exp(s), "lag", 1, 1

    monkeypatch.setattr(flutter, "equilibrium_chain", lambda config, p, **kw: (None, p, None))
    monkeypatch.setattr(flutter, "wake_space", lambda lin, *a: lin)

    def fake_roots(lin, blade, space, roots=None):
        if case == "lost" and 7.2 < space < 7.4:
            raise RuntimeError("lost the lag #1 root at coupling 0.8500")
        return [Root(complex(real(space), 0.7))]

    monkeypatch.setattr(a3d, "panel_roots", fake_roots)
    grid = [0.0, 5.0, 10.0, 15.0]
    eigen = {f"eigen@{p:g}": Artifact("eigen", "k", arrays={"s": np.array([real(p) + 0.7j]), "order": np.array([1])},
                                      meta={"mode": ["lag"]}) for p in grid}
    xtol = 1e-3
    expected_zero = 6.9625 if case == "square_root" else 7.3
    config = {"aero": {"model": "panel3d"}, "mode": "lag", "method": "direct", "n_modes": 0,
              "static_correction": False, "pitch_grid_deg": grid, "pitch_xtol_deg": xtol}
    out = flutter.STAGE.compute(config, eigen)
    low, high = out.meta["onset_bracket_deg"]
    below, above = out.meta["onset_real_per_rev"]
    assert 5.0 <= low < expected_zero < high <= 10.0 and below < 0.0 <= above
    assert (below, above) == (real(low), real(high))
    if case == "lost":
        assert not out.meta["found"] and math.isnan(float(out.arrays["critical_pitch"]))
        assert out.meta["onset_kind"] == "" and "lost the lag #1 root" in out.meta["reason"]
        assert out.meta["search_stopped"]
        assert high - low < 5.0                                  # narrowed by what was evaluated before
        return
    crit = math.degrees(float(out.arrays["critical_pitch"]))
    assert out.meta["found"] and high - low <= 4 * xtol and low <= crit <= high
    assert crit == pytest.approx(expected_zero, abs=2 * xtol)
    assert out.meta["onset_kind"] == ("jump" if case == "jump" else "crossing")
    assert ("jumps from -0.1000 to +0.4000" in out.meta.get("reason", "")) == (case == "jump")
    assert "search_stopped" not in out.meta


def test_mrom_convergence_is_exact_with_every_mode_and_static_correction_is_exact_at_zero_frequency(run):
    from pipeline.mrom_report import MROM_FIGURES, MROM_TABLES

    cfg = run["compose"]("parts=[mrom_convergence]", "study_name=mrom_convergence", "sweep.n_modes=[4,10000]",
                         "mrom_convergence.frequencies_per_rev=[0,1]", "sweep.response_pitch_deg=[]")
    manifest = run_study(cfg)
    st = _assert_reuse(manifest, cached=("geometry", "influence", "equilibrium", "linearize"))
    assert st["mrom_error"] == ["computed"]
    folder = run["outputs"] / "studies" / "mrom_convergence"
    err = pd.read_csv(folder / "mrom_error.csv")
    assert list(err.columns[:6]) == MROM_TABLES["mrom_error"][:6]
    assert len(err) == 2 * 2 * 2 * 2  # motions x frequencies x n_modes x static correction
    # every wake mode kept: the reduced frequency response is the direct one
    for metric in ("rel_error", "lift_rel_error"):       # generalised force and sectional lift
        assert (err.loc[err["n_modes"] == 10000, metric] < 1e-9).all()
        # static correction: the steady (k = 0) response is exact whatever the mode count; without it, not
        steady = err[(err["frequency_per_rev"] == 0) & (err["n_modes"] == 4)].set_index(["motion",
                                                                                        "static_correction"])
        assert (steady.xs(True, level="static_correction")[metric] < 1e-9).all()
        assert (steady.xs(False, level="static_correction")[metric] > 1e-3).all()
    for name in MROM_FIGURES:
        assert (folder / f"{name}.png").stat().st_size > 10_000
    report = (folder / "report.md").read_text()
    assert "## Reduced wakes for prescribed harmonic motion" in report
    assert "| mrom | 6 | 10000 |" in report and "| yes |" in report          # every mode kept: within 2 %


def test_response_fit_table_agrees_with_the_eigen_roots(run):
    """Longer histories (8 revolutions) recompute only response and report; the matrix-pencil roots of the
    direct-wake history match its eigen roots (the march and the eigenanalysis are the same system)."""
    from pipeline.analysis import load_results

    manifest = run_study(run["compose"]("solver.response_revolutions=8"))
    st = statuses(manifest)
    assert set(st["response"]) == {"computed"} and set(st["equilibrium"]) == {"cached"}
    fit = load_results("smoke", root=run["outputs"])["response_fit"]
    assert {"fit_real_per_rev", "fit_imag_per_rev", "real_rel_error", "imag_rel_error"} <= set(fit.columns)
    direct = fit[fit["method"] == "direct"]
    assert set(direct["mode"]) >= {"lag", "flap"}
    lowest = direct[direct["order"] == 1]
    assert (lowest["imag_rel_error"] < 0.01).all() and (lowest["real_rel_error"] < 0.01).all(), lowest


def test_balanced_wake_with_every_direction_reproduces_the_direct_roots(run):
    """method 'balanced' (rotorcore.mrom_balanced, collective subspace) with every balanced direction kept
    is the direct wake for collective motion, on the coarse wake without last-row adaptation (|z| = 1.004 with
    decay 1e-3: scaled gramians) and with a stable last row (decay 0.02: plain balanced truncation)."""
    for decay in (["wake.last_row_margin=null"], ["wake.last_row_decay=0.02"]):
        manifest = run_study(run["compose"](*decay, "sweep.methods=[direct,mrom,balanced]",
                                            "sweep.n_modes=[4,10000]", "sweep.response_pitch_deg=[]"))
        assert len(statuses(manifest)["mrom"]) == 2          # one eigenbasis, one balanced basis
        eig = pd.read_csv(run["outputs"] / "studies" / "smoke" / "eigenvalues.csv")
        direct = eig[eig["method"] == "direct"].set_index(["mode", "order"])
        full = eig[(eig["method"] == "balanced") & (eig["n_modes"] == 10000)].set_index(["mode", "order"])
        assert len(full) == len(direct) and set(eig["method"]) == {"direct", "mrom", "balanced"}
        for key, row in direct.iterrows():
            assert full.loc[key, "real_per_rev"] == pytest.approx(row["real_per_rev"], abs=1e-6), (decay, key)
            assert full.loc[key, "imag_per_rev"] == pytest.approx(row["imag_per_rev"], abs=1e-6), (decay, key)
        cpu = pd.read_csv(run["outputs"] / "studies" / "smoke" / "cpu_time.csv")
        assert set(cpu[cpu["stage"] == "mrom"]["method"]) == {"mrom", "balanced"}


def test_truncated_wake_drops_the_oldest_row_and_the_full_mrom_still_equals_direct(run):
    """wake.last_row_decay=1: the oldest wake row keeps nothing (a wake truncated at wake.revolutions; the
    "trunc" variants of benchmarks/validate_root_convergence.py).  The stored layout says so, the margin search
    leaves it alone, T may then have zero multipliers, and the MROM with every mode still reproduces the direct
    roots."""
    manifest = run_study(run["compose"]("wake.last_row_decay=1", "sweep.n_modes=[10000]",
                                        "sweep.response_pitch_deg=[]"))
    assert set(statuses(manifest)["influence"]) == {"computed"}
    from pipeline.plan import build_plan
    from pipeline.stages import default_registry

    plan = build_plan(run["compose"]("wake.last_row_decay=1", "sweep.n_modes=[10000]",
                                     "sweep.response_pitch_deg=[]"), default_registry())
    influence = run["store"].read("influence", plan.by_stage("influence")[0].key)
    assert influence.meta["last_row_decay"] == 1.0 and float(influence.arrays["last_row_factor"]) == 0.0
    eig = pd.read_csv(run["outputs"] / "studies" / "smoke" / "eigenvalues.csv")
    direct = eig[eig["method"] == "direct"].set_index(["mode", "order"])
    full = eig[eig["method"] == "mrom"].set_index(["mode", "order"])
    assert len(full) == len(direct) > 0
    for key, row in direct.iterrows():
        assert full.loc[key, "real_per_rev"] == pytest.approx(row["real_per_rev"], abs=1e-6), key
        assert full.loc[key, "imag_per_rev"] == pytest.approx(row["imag_per_rev"], abs=1e-6), key
    # the flap root moves when the accumulated row goes: the wake end is in the model
    default = run["tables"]["eigenvalues"]
    flap0 = default[(default["method"] == "direct") & (default["mode"] == "flap") & (default["order"] == 1)]
    assert abs(float(flap0["imag_per_rev"].iloc[0]) - direct.loc[("flap", 1), "imag_per_rev"]) > 1e-3


def test_kutta_fraction_reaches_the_stored_wake_and_moves_the_direct_roots(run):
    """wake.kutta_fraction=0.25: the geometry stage builds the wake with it and stores it (the later stages read
    it back with the wake: marker ages dpsi (0, 0.25, 1.25, ...)), and the direct roots move against the plain
    lattice's on the same rotor, while the MROM with every wake mode still reproduces them."""
    from pipeline.plan import build_plan
    from pipeline.stages import default_registry
    from pipeline.stages._panel import wake_from_arrays

    overrides = ("wake.kutta_fraction=0.25", "sweep.n_modes=[10000]", "sweep.response_pitch_deg=[]")
    manifest = run_study(run["compose"](*overrides))
    assert set(statuses(manifest)["geometry"]) == {"computed"}
    plan = build_plan(run["compose"](*overrides), default_registry())
    wake = wake_from_arrays(run["store"].read("geometry", plan.by_stage("geometry")[0].key).arrays)
    assert wake.kutta_fraction == 0.25
    np.testing.assert_allclose(wake.ages[:3], math.radians(15.0) * np.array([0.0, 0.25, 1.25]), atol=1e-15)
    eig = pd.read_csv(run["outputs"] / "studies" / "smoke" / "eigenvalues.csv")
    direct = eig[eig["method"] == "direct"].set_index(["mode", "order"])
    full = eig[eig["method"] == "mrom"].set_index(["mode", "order"])
    plain = run["tables"]["eigenvalues"]
    plain = plain[plain["method"] == "direct"].set_index(["mode", "order"])
    assert len(full) == len(direct) == len(plain) > 0
    for key, row in direct.iterrows():
        assert full.loc[key, "real_per_rev"] == pytest.approx(row["real_per_rev"], abs=1e-6), key
    moved = (direct["real_per_rev"] - plain["real_per_rev"]).abs()
    assert moved.max() > 1e-2, moved          # measured: first torsion root 0.052 per rev, first flap 0.022


def test_report_warns_about_an_unstable_wake_only_system(run):
    """The coarse 1-revolution wake with decay 1e-3 and no adaptation (last_row_margin null) has |z| = 1.004
    (measured): report.md names the pitch and says what it affects."""
    run_study(run["compose"]("wake.last_row_margin=null", "sweep.response_pitch_deg=[]"))
    text = (run["outputs"] / "studies" / "smoke" / "report.md").read_text()
    assert "## Warning: unstable wake-only system" in text
    assert "θ = 6°: max |z| = 1.00" in text


def test_default_last_row_margin_makes_the_wake_only_system_stable(run):
    """With the default wake.last_row_margin (5e-4) the same coarse wake gets a larger last-row decay in the
    influence stage, the stored basis has every |z| <= 1 - 5e-4, and report.md carries no warning."""
    influence = _artifact(run, "influence")
    assert influence.meta["configured_last_row_decay"] == pytest.approx(1e-3)
    assert influence.meta["last_row_decay"] > 1e-3
    assert float(influence.arrays["last_row_factor"]) == pytest.approx(1.0 - influence.meta["last_row_decay"])
    basis = _artifact(run, "mrom")
    assert float(basis.meta["max_abs_multiplier"]) <= 1.0 - 5e-4 + 1e-9
    lin = _artifact(run, "linearize")
    assert float(lin.arrays["eq_last_row_factor"]) < 1.0 - 1e-3          # the deflected geometry too
    run_study(run["compose"]())
    text = (run["outputs"] / "studies" / "smoke" / "report.md").read_text()
    assert "## Warning: unstable wake-only system" not in text


def test_report_warns_about_an_unconverged_hover_wake(tmp_path):
    """A free wake allowed a single relaxation sweep (coarse C-T rotor) stops short of its 0.5 % C_T test:
    the geometry artifact says so, thrust.csv carries wake_converged = False and report.md names the case."""
    from pipeline.app import compose_config

    outputs = tmp_path / "outputs"
    cfg = compose_config([f"paths.root={outputs}", "cluster=sync", "+study=caradonna_tung", "aero.n_chordwise=8",
                          "aero.n_spanwise=6", "solver.dpsi_deg=15", "wake.revolutions=1", "wake=free",
                          "hover.wake_models=[free]", "wake.far_revolutions=0", "wake.free_wake_iterations=1"])
    run_study(cfg)
    folder = outputs / "studies" / "caradonna_tung"
    thrust = pd.read_csv(folder / "thrust.csv")
    assert not thrust["wake_converged"].any()
    text = (folder / "report.md").read_text()
    assert "## Warning: hover wake not converged" in text and "θ = 8°, free wake, 2 panel solutions" in text


def test_hover_study_at_zero_collective_converges_without_a_warning(tmp_path):
    """caradonna_tung at 0 deg (coarse): the coned blades' small C_T sits on the floored prescribed wake, which
    is consistent (wake_converged, residual 0), and the report raises no wake warning (it did before
    2026-12-23, when the flag expected C_T = 0 exactly)."""
    from pipeline.app import compose_config

    outputs = tmp_path / "outputs"
    cfg = compose_config([f"paths.root={outputs}", "cluster=sync", "+study=caradonna_tung", "aero.n_chordwise=8",
                          "aero.n_spanwise=6", "solver.dpsi_deg=15", "wake.revolutions=1", "wake.far_revolutions=0",
                          "hover.wake_models=[prescribed]", "sweep.pitch_deg=[0]"])
    run_study(cfg)
    folder = outputs / "studies" / "caradonna_tung"
    thrust = pd.read_csv(folder / "thrust.csv")
    assert thrust["wake_converged"].all() and (thrust["wake_last_change"] == 0.0).all()
    assert (0.0 < thrust["thrust_coefficient"]).all() and (thrust["thrust_coefficient"] < cfg.wake.min_thrust_coefficient).all()
    assert "hover wake not converged" not in (folder / "report.md").read_text()


def test_flutter_search_chain_reproduces_the_grid_artifacts(run):
    """The flutter stage evaluates pitches between grid points in one process (``equilibrium_chain`` and
    ``rigid_basis``); at a grid pitch it must give what the staged chain stored: the same tip deflections, the
    same direct roots, and the mrom stage's basis."""
    from pipeline.plan import build_plan
    from pipeline.stages import default_registry
    from pipeline.stages._wakes import basis_from_arrays, equilibrium_chain, wake_space
    from rotorcore.aeroelastic3d import panel_roots

    plan = build_plan(run["compose"](), default_registry())
    config = plan.by_stage("linearize")[0].config
    blade, lin, basis = equilibrium_chain(config, 6.0, basis_n_modes=4, basis_kind="mrom")
    stored = _artifact(run, "mrom")
    ref = basis_from_arrays(stored.arrays, stored.meta["method"])
    np.testing.assert_allclose(basis.multipliers, ref.multipliers, rtol=1e-10, atol=1e-12)
    roots = {(r.mode, r.order): r.s for r in panel_roots(lin, blade, wake_space(lin, "direct", 0, True))}
    eig = run["tables"]["eigenvalues"]
    direct = eig[eig["method"] == "direct"]
    assert len(direct) == len(roots)
    for _, row in direct.iterrows():
        s = roots[(row["mode"], int(row["order"]))]
        assert s.real == pytest.approx(row["real_per_rev"], abs=1e-9)
        assert s.imag == pytest.approx(row["imag_per_rev"], abs=1e-9)


def test_root_matched_method_reuses_the_balanced_basis_and_matches_the_direct_roots(run):
    """sweep.methods with balanced and root_matched on the balanced basis (mrom.root_matched_basis=balanced):
    one balanced basis task serves both; the root-matched wake's structural roots equal the direct ones
    (reduced_wake_error.csv: 1e-7 per rev), the balanced wake of the same n_modes misses them; the table
    carries the tip-history errors of both."""
    manifest = run_study(run["compose"]("sweep.methods=[direct,balanced,root_matched]",
                                        "mrom.root_matched_basis=balanced"))
    st = statuses(manifest)
    assert len(st["mrom"]) == 1 and "band_basis" not in st                # the shared balanced basis
    err = pd.read_csv(run["outputs"] / "studies" / "smoke" / "reduced_wake_error.csv").set_index("method")
    assert set(err.index) == {"balanced", "root_matched"}
    assert err.loc["root_matched", "max_real_error_per_rev"] < 1e-7
    assert err.loc["root_matched", "max_frequency_rel_error"] < 1e-7
    assert err.loc["balanced", "max_real_error_per_rev"] > 1e-4
    # the tip-history errors, recomputed from time_response.csv: max |x - x_direct| / max |x_direct|
    resp = pd.read_csv(run["outputs"] / "studies" / "smoke" / "time_response.csv")
    direct = resp[resp["method"] == "direct"].sort_values("psi_deg")
    for method in ("balanced", "root_matched"):
        reduced = resp[resp["method"] == method].sort_values("psi_deg")
        assert len(reduced) == len(direct) > 10
        for column, name in (("tip_lag", "tip_lag_error"), ("tip_flap", "tip_flap_error"),
                             ("tip_torsion_deg", "tip_torsion_error")):
            expected = (np.abs(reduced[column].to_numpy() - direct[column].to_numpy()).max()
                        / np.abs(direct[column].to_numpy()).max())
            assert err.loc[method, name] == pytest.approx(expected, rel=1e-9)
    assert err.loc["root_matched", "tip_torsion_error"] < err.loc["balanced", "tip_torsion_error"]
    report = (run["outputs"] / "studies" / "smoke" / "report.md").read_text()
    assert "## Reduced wakes against the direct wake" in report
    _assert_root_matched_wake_is_built_once(run, "sweep.methods=[direct,balanced,root_matched]",
                                            "mrom.root_matched_basis=balanced")
    # by default root_matched starts from the band-limited basis of the equilibrium, shared with band_balanced
    st = statuses(run_study(run["compose"]("sweep.methods=[direct,band_balanced,root_matched]")))
    assert "mrom" not in st and len(st["band_basis"]) == 1
    err = pd.read_csv(run["outputs"] / "studies" / "smoke" / "reduced_wake_error.csv").set_index("method")
    assert err.loc["root_matched", "max_real_error_per_rev"] < 1e-7
    for name in ("tip_lag_error", "tip_flap_error", "tip_torsion_error"):
        assert err.loc["root_matched", name] < err.loc["band_balanced", name], name
    _assert_root_matched_wake_is_built_once(run, "sweep.methods=[direct,band_balanced,root_matched]")


def _assert_root_matched_wake_is_built_once(run, *overrides):
    """The response stage marches the eigen stage's stored root-matched wake (no second point iteration), and
    that stored wake is the one ``root_matched`` ends with."""
    from pipeline.plan import build_plan
    from pipeline.stages import default_registry
    from pipeline.stages._wakes import basis_from_arrays, root_matched, stored_linear_model, stored_root_matched_space

    plan = build_plan(run["compose"](*overrides), default_registry())
    responses = [t for t in plan.by_stage("response") if t.labels["method"] == "root_matched"]
    assert responses
    for resp in responses:
        eig = next(t for t in plan.by_stage("eigen") if t.labels == resp.labels)
        assert resp.upstream["eigen"] == ("eigen", eig.key)
        assert run["store"].read("response", resp.key).meta["wake_source"] == "eigen"
        stored = run["store"].read("eigen", eig.key)
        _, lin = stored_linear_model(eig.config, run["store"].read("linearize", eig.upstream["linearize"][1]))
        stage, key = eig.upstream["mrom"]
        basis = run["store"].read(stage, key)
        rm = root_matched(lin, basis_from_arrays(basis.arrays, basis.meta["method"]), eig.config["n_modes"],
                          eig.config["static_correction"], eig.config["rotor"]["n_blades"])
        space = stored_root_matched_space(lin, stored.arrays, eig.config["static_correction"])
        for name in ("A", "B", "C_wake", "D_wake", "C_body", "D_body"):
            np.testing.assert_allclose(getattr(space, name), getattr(rm.space, name), rtol=0, atol=1e-12,
                                       err_msg=name)


def test_band_balanced_method_runs_end_to_end_and_approaches_the_direct_wake(run):
    """sweep.methods with band_balanced: one band_basis task per linearisation (no rigid-geometry basis)
    serves both counts and both the eigen and response stages; more states bring the roots and the tip
    histories closer to the direct ones (measured on this coarse rotor: worst |d Re s| 0.090 / 0.029 per rev
    for 2 / 16 states, both on torsion 1 inside the wake's root cluster; tip-history errors 1.6 / 5.7 / 4.3 % and
    0.07 / 0.16 / 0.69 % in lag / flap / torsion); changing mrom.band_per_rev recomputes the basis and what
    uses it, nothing upstream."""
    manifest = run_study(run["compose"]("sweep.methods=[direct,band_balanced]", "sweep.n_modes=[2,16]"))
    st = statuses(manifest)
    assert st["band_basis"] == ["computed"] and "mrom" not in st
    assert set(st["linearize"]) == {"cached"}
    folder = run["outputs"] / "studies" / "smoke"
    err = pd.read_csv(folder / "reduced_wake_error.csv").set_index("n_modes")
    assert set(err["method"]) == {"band_balanced"}
    assert err.loc[16, "max_real_error_per_rev"] < err.loc[2, "max_real_error_per_rev"]
    for name in ("tip_lag_error", "tip_flap_error", "tip_torsion_error"):
        assert err.loc[16, name] < err.loc[2, name], name
        assert err.loc[16, name] < 0.01, name
    cpu = pd.read_csv(folder / "cpu_time.csv")
    assert "band_balanced" in set(cpu[cpu["stage"] == "band_basis"]["method"])
    again = statuses(run_study(run["compose"]("sweep.methods=[direct,band_balanced]", "sweep.n_modes=[2,16]",
                                              "mrom.band_per_rev=3")))
    assert again["band_basis"] == ["computed"] and set(again["linearize"]) == {"cached"}
    assert sorted(again["eigen"]) == ["cached", "computed", "computed"]         # direct cached


def test_flutter_search_chain_builds_the_band_basis_the_stage_stores(run):
    """The flutter search of a band-limited wake (flutter config basis = band_balanced + band settings, as
    the plan writes it) builds in process the basis the band_basis stage stores for that pitch."""
    from pipeline.plan import build_plan
    from pipeline.stages import default_registry
    from pipeline.stages._wakes import basis_from_arrays, equilibrium_chain

    overrides = ("sweep.methods=[direct,band_balanced]", "sweep.n_modes=[2,16]", "sweep.pitch_deg=[4,6]",
                 "sweep.flutter_modes=[lag]", "sweep.response_pitch_deg=[]")
    plan = build_plan(run["compose"](*overrides), default_registry())
    search = next(t for t in plan.by_stage("flutter") if t.labels["method"] == "band_balanced")
    assert search.config["basis"] == "band_balanced" and search.config["band_per_rev"] == 4.0
    run_study(run["compose"](*overrides))
    task = next(t for t in plan.by_stage("band_basis") if t.labels["pitch_deg"] == 6.0)
    stored = basis_from_arrays(run["store"].read("band_basis", task.key).arrays, "band_balanced")
    _, _, basis = equilibrium_chain(search.config, 6.0, basis_n_modes=16, basis_kind=search.config["basis"])
    np.testing.assert_allclose(basis.hankel, stored.hankel, rtol=1e-8)
    for n in (2, 16):
        assert basis.radius(n) == pytest.approx(stored.radius(n), abs=1e-10)


def test_the_panel_chain_runs_at_zero_collective_with_the_wake_thrust_floor(tmp_path):
    """At 0 deg the prescribed wake's own C_T is zero: the wake lies in the rotor plane, the next blade runs
    through it and the wake-only system is unstable, so the influence stage stops, naming itself and the pitch.
    With the default floor wake.min_thrust_coefficient (2.5e-4) the wake geometry is that C_T's, and the
    chain runs to the roots: at zero thrust the blade is unloaded and every wake model gives the same lag root
    (its sign at 8 x 4 panels is not physical; at 28 x 10 it is -0.00090 per rev, docs/VALIDATION.md)."""
    from pipeline.app import compose_config
    from pipeline.sweep import TaskFailed

    zero = (*COARSE, "sweep.pitch_deg=[0]", "sweep.response_pitch_deg=[]", "cluster=sync")
    out = tmp_path / "outputs"
    with pytest.raises(TaskFailed, match=r"influence.*pitch_deg=0"):
        run_study(compose_config([f"paths.root={out / 'off'}", *zero, "wake.min_thrust_coefficient=null"]))
    run_study(compose_config([f"paths.root={out / 'on'}", *zero]))
    from pipeline.analysis import load_results

    eig = load_results("smoke", root=out / "on")["eigenvalues"]
    lag = eig[(eig["aero_model"] == "panel3d") & (eig["mode"] == "lag") & (eig["order"] == 1)]
    assert set(lag["method"]) == {"direct", "mrom"} and np.isfinite(lag["real_per_rev"]).all()
    np.testing.assert_allclose(lag["real_per_rev"], lag["real_per_rev"].iloc[0], rtol=1e-6)
    eq = load_results("smoke", root=out / "on")["equilibrium"]
    panel = eq[eq["aero_model"] == "panel3d"].iloc[0]
    assert abs(float(panel["thrust_coefficient"])) < 1e-10
    assert panel["wake_thrust_coefficient"] == 2.5e-4 and bool(panel["wake_converged"])


def test_a_margin_no_last_row_decay_meets_stops_the_influence_stage_naming_the_key(tmp_path):
    """wake.last_row_margin = 0.09 asks |z| <= 0.91 of the coarse wake, out of reach of any last-row decay up to
    0.05 though the wake is stable: the influence stage stops naming itself, the pitch and the key, says the
    wake is stable and names the margin that asks the default's rate at this 15 deg step; nothing is stored."""
    from pipeline.app import compose_config
    from pipeline.sweep import TaskFailed

    out = tmp_path / "outputs"
    cfg = compose_config([f"paths.root={out}", *COARSE, "sweep.response_pitch_deg=[]", "cluster=sync",
                          "wake.last_row_margin=0.09"])
    with pytest.raises(TaskFailed) as failure:
        run_study(cfg)
    text = str(failure.value)
    assert text.startswith("influence at") and "pitch_deg=6.0" in text
    assert "wake.last_row_margin = 0.09 at solver.dpsi_deg = 15" in text
    assert "stable (|z| < 1)" in text and "last_row_margin = 0.0015 asks the default's rate" in text
    assert not list((out / "cache").glob("influence/**/*.h5"))


def test_zero_collective_3d_lag_root_converges_to_the_profile_drag_root_of_strip_theory(tmp_path):
    """Reference: at 0 deg the symmetric blade carries no lift, so its aerodynamic lag damping is the profile
    drag's alone, which the 2-D strip model computes (same c_d0 term).  The 3-D panel model must approach that
    root under chordwise refinement: its pressure integration adds a spurious forward chordwise force that
    vanishes with the panel size (test_low_thrust_wake.py), measured 3-D - 2-D real part +0.00142 / +0.00029 /
    +0.000035 per rev at 12 / 24 / 48 chordwise panels (stiff in-plane blade, 6 strips, 10 deg step).  The
    3-D frequency is the Crank-Nicolson image of the 2-D one, (2 / dpsi) atan(omega dpsi / 2) (THEORY §5.3)."""
    from pipeline.analysis import load_results
    from pipeline.app import compose_config

    errors = []
    for n_chord in (24, 48):
        out = tmp_path / f"c{n_chord}"
        run_study(compose_config([f"paths.root={out}", "cluster=sync", "+study=lag_damping_stiff_inplane",
                                  "sweep.pitch_deg=[0]", f"aero.n_chordwise={n_chord}", "aero.n_spanwise=6",
                                  "solver.dpsi_deg=10"]))
        eig = load_results("lag_damping_stiff_inplane", root=out)["eigenvalues"]
        lag = eig[(eig["mode"] == "lag") & (eig["order"] == 1)].set_index("aero_model")
        panel, strip = lag.loc["panel3d"], lag.loc["strip2d"]
        errors.append(panel["real_per_rev"] - strip["real_per_rev"])
        dpsi = math.radians(10.0)
        assert panel["imag_per_rev"] == pytest.approx(2.0 / dpsi * math.atan(strip["imag_per_rev"] * dpsi / 2.0),
                                                      rel=1e-3)
    assert abs(errors[1]) < 0.05 * abs(strip["real_per_rev"]), errors
    assert abs(errors[0]) > 4.0 * abs(errors[1]), errors


def test_eigen_stage_keeps_the_roots_the_continuation_did_not_lose():
    """``eigen._followed_roots``: when the continuation loses one root, the others are kept and the lost one is
    named with its reason (in one ``panel_roots`` call); when it loses all, the stage fails naming them."""
    from types import SimpleNamespace

    from pipeline.stages import eigen

    pairs = [("lag", 1), ("flap", 1), ("torsion", 1)]
    lin = SimpleNamespace(structure_roots=SimpleNamespace(mode=[m for m, _ in pairs], order=[o for _, o in pairs]))

    calls = []

    def fake_panel_roots(failing):
        def panel_roots(lin, blade, space, roots=None, lost=None):
            calls.append(roots)
            kept = []
            for mode, order in roots or pairs:
                if (mode, order) not in failing:
                    kept.append(SimpleNamespace(mode=mode, order=order))
                elif lost is None:
                    raise RuntimeError(f"lost the {mode} #{order} root at coupling 0.8500")
                else:
                    lost.append((mode, order, f"lost the {mode} #{order} root at coupling 0.8500"))
            return kept
        return panel_roots

    roots, lost = eigen._followed_roots(fake_panel_roots(set()), lin, None, None)
    assert [(r.mode, r.order) for r in roots] == pairs and lost == []
    roots, lost = eigen._followed_roots(fake_panel_roots({("flap", 1)}), lin, None, None)
    assert [(r.mode, r.order) for r in roots] == [("lag", 1), ("torsion", 1)]
    assert lost == [{"mode": "flap", "order": 1, "reason": "lost the flap #1 root at coupling 0.8500"}]
    assert calls == [None, None]        # every root in one call, none followed again on its own
    with pytest.raises(RuntimeError, match="lost the lag #1 root.*lost the torsion #1 root"):
        eigen._followed_roots(fake_panel_roots(set(pairs)), lin, None, None)
