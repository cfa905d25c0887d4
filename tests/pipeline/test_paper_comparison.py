"""The paper-comparison table: the paper's statements quoted, ours read from the study's tables."""

import math

import numpy as np
import pandas as pd
import pytest

from pipeline import paper_comparison as pc


def _equilibrium(omegas, pitches, torsion_3d, torsion_2d, configuration="soft_inplane"):
    rows = []
    for model, torsion in (("panel3d", torsion_3d), ("strip2d", torsion_2d)):
        for p, t in zip(pitches, torsion):
            rows.append({"aero_model": model, "configuration": configuration, "omega_v": omegas[0],
                         "omega_w": omegas[1], "omega_phi": omegas[2], "pitch_deg": p, "tip_lag": -0.01 * p,
                         "tip_flap": 0.01 * p * (0.9 if model == "panel3d" else 1.0), "tip_torsion_deg": t,
                         "converged": True})
    return pd.DataFrame(rows)


def test_ratios_are_read_from_the_tables_of_the_matching_blade_only():
    pitches = [0.0, 2.0, 4.0, 8.0, 12.0]
    eq = pd.concat([_equilibrium(pc.SOFT, pitches, [0, -0.1, -0.3, -0.6, -0.9], [0, -0.2, -0.4, -1.0, -1.2]),
                    # another blade with both models: must not enter the soft in-plane ratios
                    _equilibrium((0.8, 1.15, 5.0), pitches, [0, 5, 5, 5, 5], [0, 1, 1, 1, 1], "other")])
    table = pc.build({"equilibrium": eq}).set_index("quantity")
    torsion = table.loc["tip torsion 3-D / 2-D, soft in-plane blade"]
    assert torsion["paper_value"] == pytest.approx(2 / 3)
    assert torsion["our_value"] == pytest.approx(np.mean([0.3 / 0.4, 0.6 / 1.0, 0.9 / 1.2]))   # 4 deg and up
    flap = table.loc["tip flap 3-D / 2-D at the highest pitch, soft in-plane blade"]
    assert flap["our_value"] == pytest.approx(0.9) and math.isnan(flap["paper_value"])
    assert "12 deg" in flap["basis"]
    assert list(table.columns) == pc.COLUMNS[1:]


def test_onset_and_table2_ratios():
    flutter = pd.DataFrame([{"aero_model": "panel3d", "omega_v": 1.2, "omega_w": 1.15, "omega_phi": 2.5,
                             "method": "direct", "n_modes": 0, "mode": "lag", "critical_pitch_deg": 21.4,
                             "configuration": "rotor", "swept_range_state": "crossing"}])
    cpu = pd.DataFrame([{"stage": "response", "method": m, "n_modes": n, "aero_model": "panel3d",
                         "march_ratio_to_direct": r} for m, n, r in (("direct", 0, 1.0), ("mrom", 20, 0.05),
                                                                     ("mrom", 4, 0.01))])
    table = pc.build({"flutter_boundary": flutter, "cpu_time": cpu}).set_index("quantity")
    onset = table.loc["flutter onset, first lag root, omega 1.2 / 1.15 / 2.5"]
    assert (onset["paper_value"], onset["our_value"], onset["unit"]) == (11.0, 21.4, "deg")
    assert table.loc["CPU time of the time response, direct / MROM-20", "our_value"] == pytest.approx(20.0)
    assert table.loc["CPU time of the time response, direct / MROM-4", "our_value"] == pytest.approx(100.0)
    assert table.loc["CPU time of the time response, direct / MROM-20", "paper_value"] == pytest.approx(7531 / 570)
    assert table.loc["CPU time of the time response, direct / MROM-4", "paper_value"] == pytest.approx(7531 / 136)
    lines = pc.markdown(table.reset_index())
    assert lines[0] == "## Against the paper" and any("| 21.4 deg |" in line for line in lines)


def test_a_study_without_the_papers_blades_or_models_gets_no_rows():
    strip_only = _equilibrium(pc.SOFT, [0.0, 4.0, 8.0], [0, -1, -2], [0, -1, -2])
    strip_only = strip_only[strip_only["aero_model"] == "strip2d"]
    assert pc.build({"equilibrium": strip_only}).empty
    assert pc.build({}).empty and pc.markdown(pc.build({})) == []


def test_only_configurations_that_are_the_papers_rotor_answer():
    """flutter_velocity_terms-like: the same blade with the velocity terms dropped is not the paper's model;
    another blade phasing is not the paper's rotor at all."""
    flutter = pd.DataFrame([{"aero_model": "panel3d", "omega_v": 1.2, "omega_w": 1.15, "omega_phi": 2.5,
                             "method": "direct", "n_modes": 0, "mode": "lag", "critical_pitch_deg": crit,
                             "configuration": label, "swept_range_state": "crossing"}
                            for label, crit in (("none", 1.0), ("all", 21.4))])
    config = {"aero": {"phasing": "collective", "blade_velocity": "all"}, "rotor": {"structural_coupling": 1.0},
              "sweep": {"configurations": [{"label": "none", "blade_velocity": "none"},
                                           {"label": "all", "blade_velocity": "all"}]}}
    assert pc.eligible_configurations(config) == {"all"}
    table = pc.build({"flutter_boundary": flutter}, config)
    assert list(table["our_value"]) == [21.4]
    config["aero"]["phasing"] = "differential"
    assert pc.build({"flutter_boundary": flutter}, config).empty
    assert pc.eligible_configurations({"aero": {}, "sweep": {"configurations": []}}) == {"rotor"}
