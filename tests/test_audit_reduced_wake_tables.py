"""Audit tests (mutation audit of pipeline.mrom_report and report._reduced_wake_rows): the reduced-wake error
tables on hand-made artifacts / rows whose worst errors are known by hand."""

import math
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from pipeline import mrom_report
from pipeline.report import _reduced_wake_rows

POINT = {"aero_model": "panel3d", "configuration": "rotor", "omega_v": 1.2, "omega_w": 1.15, "omega_phi": 2.5,
         "pitch_deg": 8.0}


def _root(method, n_modes, mode, order, re, im, **point):
    return {**POINT, **point, "method": method, "n_modes": n_modes, "mode": mode, "order": order,
            "real_per_rev": re, "imag_per_rev": im}


def test_reduced_wake_rows_take_the_worst_root_and_history_error():
    """max |Re s - Re s_direct| and max |Im s / Im s_direct - 1| over the roots both have (a root only one has
    is not compared), the worst real part's root named, and max |x - x_direct| / max |x_direct| per tip
    component over the march."""
    eig = [_root("direct", 0, "lag", 1, -0.010, 0.70), _root("direct", 0, "flap", 1, -0.300, 1.10),
           _root("direct", 0, "torsion", 1, -0.500, 4.00), _root("direct", 0, "lag", 2, -0.1, 4.5),
           _root("mrom", 4, "lag", 1, -0.012, 0.77),       # d re 0.002, d im 10 %
           _root("mrom", 4, "flap", 1, -0.250, 1.10),      # d re 0.05 (worst), d im 0
           _root("mrom", 4, "torsion", 1, -0.510, 3.96),   # d re 0.01, d im 1 %
           _root("mrom", 4, "flap", 2, -9.0, 9.0),         # no direct counterpart
           # another point: must not enter
           _root("direct", 0, "lag", 1, -5.0, 5.0, pitch_deg=10.0), _root("mrom", 4, "lag", 1, 5.0, 50.0,
                                                                          pitch_deg=10.0)]
    psi = np.linspace(0.0, 360.0, 7)
    direct = {"tip_lag": np.array([0.0, 1.0, -2.0, 1.0, 0.5, -0.5, 0.0]),
              "tip_flap": np.array([1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 4.0]),
              "tip_torsion_deg": np.array([0.0, -1.0, 0.0, 1.0, 0.0, -1.0, 0.0])}
    reduced = {"tip_lag": direct["tip_lag"] + np.array([0.0, 0.1, -0.3, 0.0, 0.0, 0.0, 0.0]),  # peak 2.3
               "tip_flap": direct["tip_flap"] + np.array([0.0, 0.0, 0.2, 0.0, 0.0, 0.0, 0.0]),
               "tip_torsion_deg": direct["tip_torsion_deg"] + np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.05, 0.0])}
    resp = []
    for method, n, hist in (("direct", 0, direct), ("mrom", 4, reduced)):
        order = np.arange(len(psi))[::-1]                     # rows unsorted: the table sorts by psi
        for i in order:
            resp.append({**POINT, "method": method, "n_modes": n, "psi_deg": psi[i],
                         **{k: v[i] for k, v in hist.items()}})
    rows = pd.DataFrame(_reduced_wake_rows(eig, resp))
    row = rows[rows["pitch_deg"] == 8.0].iloc[0]
    assert row["n_roots"] == 3
    assert row["max_real_error_per_rev"] == pytest.approx(0.05)
    assert row["max_frequency_rel_error"] == pytest.approx(0.10)
    assert row["worst_root"] == "flap1"
    assert row["tip_lag_error"] == pytest.approx(0.3 / 2.0)             # over the direct peak, not 2.3
    assert row["tip_flap_error"] == pytest.approx(0.2 / 4.0)
    assert row["tip_torsion_error"] == pytest.approx(0.05 / 1.0)
    other = rows[rows["pitch_deg"] == 10.0].iloc[0]
    assert other["max_real_error_per_rev"] == pytest.approx(10.0) and math.isnan(other["tip_lag_error"])


class _Plan:
    def __init__(self, tasks):
        self.tasks = tasks

    def ordered(self):
        return list(self.tasks)


def _mrom_error_case():
    """One collective, 2 motions x 2 frequencies x 2 mode counts x 2 static-correction settings; the error of
    each case a distinct number err[a, b, c, d] = 1e-3 (1 + a + 2 b + 4 c + 8 d) (d = 1: with correction)."""
    a, b, c, d = np.meshgrid(range(2), range(2), range(2), range(2), indexing="ij")
    err = 1e-3 * (1 + a + 2 * b + 4 * c + 8 * d)
    lift = 2e-3 * (1 + 2 * a + b + 4 * c + 8 * d)
    art = SimpleNamespace(arrays={"rel_error": err, "lift_rel_error": lift, "n_kept": np.array([4, 12])},
                          meta={"motions": ["pitch", "plunge"]})
    task = SimpleNamespace(stage="mrom_error", key="k", labels={"pitch_deg": 6.0, "configuration": "rotor"},
                           config={"frequencies_per_rev": [0.5, 1.0], "n_modes": [4, 10],
                                   "static_corrections": [False, True]})
    store = SimpleNamespace(read=lambda stage, key: art)
    return _Plan([task]), store, err, lift


def test_mrom_error_table_rows_carry_their_own_case():
    plan, store, err, lift = _mrom_error_case()
    table = mrom_report.build_mrom_tables(plan, store)["mrom_error"]
    assert len(table) == 16
    for _, r in table.iterrows():
        a = ["pitch", "plunge"].index(r["motion"])
        b = [0.5, 1.0].index(r["frequency_per_rev"])
        c = [4, 10].index(r["n_modes"])
        d = int(r["static_correction"])
        assert r["rel_error"] == pytest.approx(err[a, b, c, d])
        assert r["lift_rel_error"] == pytest.approx(lift[a, b, c, d])
        assert r["n_kept"] == [4, 12][c]


def test_mrom_markdown_reports_the_worst_case_with_the_static_correction():
    """Per reduced wake: max over motions and frequencies, static-corrected cases only; within 2 % when both
    the force and the lift error are at most 0.02."""
    plan, store, err, lift = _mrom_error_case()
    tables = mrom_report.build_mrom_tables(plan, store)
    lines = mrom_report.markdown(tables)
    rows = [line for line in lines if line.startswith("| mrom |")]
    assert len(rows) == 2
    for c, (n, n_kept) in enumerate(((4, 4), (10, 12))):
        worst_force, worst_lift = err[:, :, c, 1].max(), lift[:, :, c, 1].max()
        cells = next(r for r in rows if r.startswith(f"| mrom | 6 | {n} | {n_kept} |")).strip("|").split("|")
        assert float(cells[4]) == pytest.approx(worst_force, rel=1e-3)
        assert float(cells[5]) == pytest.approx(worst_lift, rel=1e-3)
        assert cells[6].strip() == ("yes" if max(worst_force, worst_lift) <= 0.02 else "no")
    # 4 modes: worst 0.012 / 0.024 -> no (lift over 2 %); scale the lift down: yes
    tables["mrom_error"]["lift_rel_error"] *= 0.5
    rows = [line for line in mrom_report.markdown(tables) if line.startswith("| mrom | 6 | 4 |")]
    assert rows[0].rstrip().endswith("| yes |")
