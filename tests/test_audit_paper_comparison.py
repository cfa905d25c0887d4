"""Audit tests (mutation audit of pipeline.paper_comparison): the lag-damping rows, the filters on convergence,
method, model and blade, and the eligibility of configurations, on hand-made tables."""

import math

import numpy as np
import pandas as pd
import pytest

from pipeline import paper_comparison as pc


def _eig_rows(omegas, pitch, model, damping, method="direct", mode="lag", order=1, configuration="rotor"):
    return {"aero_model": model, "configuration": configuration, "omega_v": omegas[0], "omega_w": omegas[1],
            "omega_phi": omegas[2], "pitch_deg": pitch, "method": method, "n_modes": 0 if method == "direct" else 4,
            "mode": mode, "order": order, "real_per_rev": -damping, "imag_per_rev": 0.7}


def _eigenvalues():
    """Stiff in-plane blade: first lag root damping -Re s = 0.01 (3-D) and 0.02 (2-D) at 0-12 deg except
    0.03 (3-D) at 12 deg; decoys: an MROM root, the second lag root, a flap root and another blade, all with
    other values."""
    rows = []
    for p in (0.0, 1.0, 2.0, 4.0, 5.0, 12.0):
        d3 = {0.0: 0.5, 5.0: 0.7}.get(p, 0.03 if p == 12.0 else 0.01)   # outside 1-4 deg: other values
        rows += [_eig_rows(pc.STIFF, p, "panel3d", d3), _eig_rows(pc.STIFF, p, "strip2d", 0.02)]
        rows += [_eig_rows(pc.STIFF, p, "panel3d", 9.0, method="mrom"),
                 _eig_rows(pc.STIFF, p, "panel3d", 8.0, order=2), _eig_rows(pc.STIFF, p, "panel3d", 7.0, mode="flap"),
                 _eig_rows((1.5, 1.15, 2.5), p, "panel3d", 6.0)]
    # decoys first in the table (aggfunc "first")
    return pd.DataFrame(rows[::-1])


def test_lag_damping_ratios_are_3d_over_2d_of_the_first_direct_lag_root():
    """-Re s of the first lag root, direct wake, of the stiff in-plane blade: 3-D / 2-D, averaged over 1-4 deg
    inclusive (1, 2, 4 deg: 0.01 / 0.02) and at the highest pitch once it reaches 10 deg (12 deg: 0.03 / 0.02)."""
    table = pc.build({"eigenvalues": _eigenvalues()}).set_index("quantity")
    low = table.loc["lag damping 3-D / 2-D at low pitch, stiff in-plane blade"]
    assert low["our_value"] == pytest.approx(0.5)
    assert "1-4 deg" in low["basis"]
    high = table.loc["lag damping 3-D / 2-D at the highest pitch, stiff in-plane blade"]
    assert high["our_value"] == pytest.approx(1.5) and "12 deg" in high["basis"]


def test_highest_pitch_lag_damping_row_needs_10_deg():
    eig = _eigenvalues()
    eig = eig[eig["pitch_deg"] <= 5.0]
    quantities = set(pc.build({"eigenvalues": eig})["quantity"])
    assert "lag damping 3-D / 2-D at low pitch, stiff in-plane blade" in quantities
    assert "lag damping 3-D / 2-D at the highest pitch, stiff in-plane blade" not in quantities
    eig10 = pd.concat([eig, pd.DataFrame([_eig_rows(pc.STIFF, 10.0, "panel3d", 0.04),
                                          _eig_rows(pc.STIFF, 10.0, "strip2d", 0.02)])])
    row = pc.build({"eigenvalues": eig10}).set_index("quantity").loc[
        "lag damping 3-D / 2-D at the highest pitch, stiff in-plane blade"]
    assert row["our_value"] == pytest.approx(2.0)


def _equilibrium(pitches, torsion_3d, torsion_2d, converged_3d=None, omegas=pc.SOFT):
    rows = []
    for model, torsion in (("panel3d", torsion_3d), ("strip2d", torsion_2d)):
        for i, (p, t) in enumerate(zip(pitches, torsion)):
            ok = True if converged_3d is None or model == "strip2d" else converged_3d[i]
            rows.append({"aero_model": model, "configuration": "rotor", "omega_v": omegas[0],
                         "omega_w": omegas[1], "omega_phi": omegas[2], "pitch_deg": p, "tip_lag": -0.01 * (p + 1),
                         "tip_flap": 0.01 * (p + 1), "tip_torsion_deg": t, "converged": ok})
    return pd.DataFrame(rows)


def test_unconverged_points_do_not_enter_the_ratios():
    """A 3-D point that did not converge is left out: the torsion mean is over the converged pitches, and the
    highest-pitch deflection ratios are at the highest converged pitch."""
    eq = _equilibrium([4.0, 8.0, 12.0], [-0.2, -0.4, -100.0], [-0.4, -0.8, -1.2], converged_3d=[True, True, False])
    table = pc.build({"equilibrium": eq}).set_index("quantity")
    assert table.loc["tip torsion 3-D / 2-D, soft in-plane blade", "our_value"] == pytest.approx(0.5)
    assert "8 deg" in table.loc["tip flap 3-D / 2-D at the highest pitch, soft in-plane blade", "basis"]


def test_lag_deflection_ratio_is_3d_over_2d():
    eq = _equilibrium([4.0, 8.0], [-0.2, -0.4], [-0.4, -0.8])
    eq.loc[eq["aero_model"] == "panel3d", "tip_lag"] *= 0.8
    table = pc.build({"equilibrium": eq}).set_index("quantity")
    assert table.loc["tip lag 3-D / 2-D at the highest pitch, soft in-plane blade", "our_value"] == pytest.approx(0.8)


def test_the_blade_is_matched_on_all_three_frequencies():
    """Another blade that differs from the soft in-plane one in omega_phi only answers nothing."""
    eq = _equilibrium([4.0, 8.0], [-0.2, -0.4], [-0.4, -0.8], omegas=(0.7, 1.15, 2.5))
    assert pc.build({"equilibrium": eq}).empty
    eq = _equilibrium([4.0, 8.0], [-0.2, -0.4], [-0.4, -0.8], omegas=(0.7, 1.3, 5.0))
    assert pc.build({"equilibrium": eq}).empty


def test_flutter_onset_is_the_panel3d_direct_lag_row():
    rows = [{"aero_model": m, "omega_v": 1.2, "omega_w": 1.15, "omega_phi": 2.5, "method": meth,
             "n_modes": n, "mode": mode, "critical_pitch_deg": crit, "configuration": "rotor",
             "swept_range_state": "crossing"}
            for m, meth, n, mode, crit in (("strip2d", "direct", 0, "lag", 3.0), ("panel3d", "mrom", 20, "lag", 5.0),
                                           ("panel3d", "direct", 0, "flap", 7.0),
                                           ("panel3d", "direct", 0, "lag", 11.5))]
    table = pc.build({"flutter_boundary": pd.DataFrame(rows)}).set_index("quantity")
    assert table.loc["flutter onset, first lag root, omega 1.2 / 1.15 / 2.5", "our_value"] == 11.5


def test_a_configuration_with_another_structural_coupling_is_not_the_papers_rotor():
    config = {"aero": {}, "rotor": {"structural_coupling": 1.0},
              "sweep": {"configurations": [{"label": "same", "structural_coupling": 1.0},
                                           {"label": "other", "structural_coupling": 0.0},
                                           {"label": "plain"}]}}
    assert pc.eligible_configurations(config) == {"same", "plain"}
    assert pc.eligible_configurations({"aero": {"blade_velocity": "none"}}) == set()
    assert pc.eligible_configurations(None) is None
