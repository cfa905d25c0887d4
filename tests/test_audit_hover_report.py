"""Audit tests (mutation audit of pipeline.hover_report): the hover tables on a hand-made hover artifact and a
synthetic measured file, so that each number has a value known by hand.

The computed Cp is linear in x/c on each surface (so linear interpolation at the taps is exact), and the
measured taps are the computed curve plus known offsets: the RMS and max error are then those of the offsets.
"""

import math
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from pipeline import hover_report
from pipeline.hover_report import build_hover_tables, measured_normal_force, potential_flow_cp

X_GRID = np.linspace(0.0, 1.0, 11)                   # computed chordwise points
STATIONS = np.array([0.68, 0.80])
TAPS = np.array([0.1, 0.35, 0.6, 0.85])
OFFSETS = {"upper": np.array([0.1, -0.2, 0.3, 0.05]), "lower": np.array([-0.04, 0.02, 0.0, 0.06])}


def _computed_cp(pitch, station, upper, comp):
    """Linear in x/c, different per surface, station, collective and compressibility variant."""
    scale = pitch / 8.0 * (1.0 + 0.5 * station) * (1.1 if comp == 1 else 1.0)
    return scale * ((-0.6 + 0.5 * X_GRID) if upper else (0.25 - 0.2 * X_GRID))


def _hover_artifact(pitch):
    n_strip = 3
    cp = np.array([[[_computed_cp(pitch, st, upper, c) for upper in (True, False)] for st in STATIONS]
                   for c in (0, 1)])                                       # (compressibility, station, side, x)
    base = np.arange(1.0, n_strip + 1.0)
    arrays = {"stations": STATIONS, "x_over_c": X_GRID, "strip_mid": np.array([0.3, 0.6, 0.9]),
              "thrust_coefficient": np.array([0.004, 0.0043]) * pitch / 8.0,
              "torque_coefficient": np.array([0.0003, 0.00034]) * pitch / 8.0,
              "normal_force": np.array([0.1 * base, 0.11 * base]) * pitch,
              "chord_force": np.array([-0.01 * base, -0.012 * base]) * pitch,
              "moment": np.array([0.001 * base, 0.0013 * base]) * pitch,
              "cp": cp}
    return SimpleNamespace(arrays=arrays, meta={})


class _Plan:
    def __init__(self, pitches):
        self.tasks = [SimpleNamespace(stage="hover", key=f"h{p}", config={},
                                      labels={"configuration": "hover", "pitch_deg": float(p),
                                              "wake_model": "prescribed"}) for p in pitches]

    def ordered(self):
        return list(self.tasks)


class _Store:
    def read(self, stage, key):
        assert stage == "hover"
        return _hover_artifact(float(key[1:]))


def _measured_rows(pitch, m_tip, extra=0.0):
    """Taps = the computed incompressible curve + OFFSETS (+ extra), at both stations, both surfaces."""
    rows = []
    for st in STATIONS:
        for side in ("upper", "lower"):
            computed = np.interp(TAPS, X_GRID, _computed_cp(pitch, st, side == "upper", 0))
            for x, cp in zip(TAPS, computed + OFFSETS[side] + extra):
                rows.append({"theta_c_deg": pitch, "M_tip": m_tip, "r_over_R": st, "surface": side,
                             "x_over_c": x, "Cp": cp})
    return rows


def _write(tmp_path, cp_rows, ct_rows):
    cp_path, ct_path = tmp_path / "cp.csv", tmp_path / "ct.csv"
    with open(cp_path, "w") as f:
        f.write("# synthetic measured Cp\n")
        pd.DataFrame(cp_rows).to_csv(f, index=False)
    pd.DataFrame(ct_rows).to_csv(ct_path, index=False)
    return cp_path, ct_path


@pytest.fixture(scope="module")
def tables(tmp_path_factory):
    """Computed collectives 5, 8, 10 deg at M_tip 0.439.  Measured: 8 deg at 0.439 (the data), 8 deg at 0.877
    (another rotor speed, offsets +1: must not be used), 5 deg at 0.442 (printed M_tip within 0.005: used)."""
    cp_rows = _measured_rows(8.0, 0.877, extra=1.0) + _measured_rows(8.0, 0.439) + _measured_rows(5.0, 0.442)
    ct_rows = [{"theta_c_deg": 8, "M_tip": 0.877, "CT": 0.9}, {"theta_c_deg": 8, "M_tip": 0.439, "CT": 0.00459},
               {"theta_c_deg": 8, "M_tip": math.nan, "CT": 0.0046}, {"theta_c_deg": 5, "M_tip": 0.439, "CT": 0.002}]
    cp_path, ct_path = _write(tmp_path_factory.mktemp("hover_ref"), cp_rows, ct_rows)
    cfg = {"tip_mach": 0.439, "reference_cp": str(cp_path), "reference_thrust": str(ct_path)}
    return build_hover_tables(_Plan([5.0, 8.0, 10.0]), _Store(), cfg), cfg


def test_pressure_error_is_rms_and_max_of_the_tap_differences(tables):
    """rms_error = sqrt(mean((Cp_computed(x_tap) - Cp_tap)^2)) over the n_taps taps, max_error = max |.|: on the
    incompressible rows, exactly those of the offsets the synthetic taps carry."""
    tables, _ = tables
    err = tables["pressure_error"]
    none = err[err["compressibility"] == "none"]
    assert len(none) == 2 * len(STATIONS) * 2                       # 5 and 8 deg, stations, surfaces
    for _, row in none.iterrows():
        off = OFFSETS[row["surface"]]
        assert row["n_taps"] == len(TAPS)
        assert row["rms_error"] == pytest.approx(math.sqrt(np.mean(off**2)), rel=1e-9, abs=1e-12)
        assert row["max_error"] == pytest.approx(np.max(np.abs(off)), rel=1e-9, abs=1e-12)


def test_measured_rows_match_collective_and_tip_mach(tables):
    """Each collective gets its own theta_c_deg's rows within TIP_MACH_MATCH of hover.tip_mach; other rotor
    speeds and rows without M_tip are left out; a collective without data gets none."""
    tables, cfg = tables
    thrust = tables["thrust"].groupby("pitch_deg")["measured_thrust_coefficient"].first()
    assert thrust.loc[8.0] == pytest.approx(0.00459) and thrust.loc[5.0] == pytest.approx(0.002)
    assert math.isnan(thrust.loc[10.0])
    err = tables["pressure_error"]
    assert set(err["pitch_deg"]) == {5.0, 8.0}
    assert (err.groupby(["pitch_deg", "compressibility"])["n_taps"].sum() == len(STATIONS) * 2 * len(TAPS)).all()
    measured, _ = hover_report.read_reference(cfg)
    assert set(measured["M_tip"]) == {0.439, 0.442}
    # another tip Mach number outside the tolerance keeps nothing of the Cp file
    far, _ = hover_report.read_reference({**cfg, "tip_mach": 0.439 + 2 * hover_report.TIP_MACH_MATCH})
    assert len(far) == 0


def test_thrust_and_sectional_load_columns_carry_their_own_variant(tables):
    """thrust.csv and sectional_loads.csv: each compressibility row carries that variant's C_T, C_Q, c_n, c_c,
    c_m (the artifacts' arrays are indexed [variant, strip]); names and arrays not crossed."""
    tables, _ = tables
    art = _hover_artifact(8.0).arrays
    thrust = tables["thrust"][tables["thrust"]["pitch_deg"] == 8.0].set_index("compressibility")
    loads = tables["sectional_loads"][tables["sectional_loads"]["pitch_deg"] == 8.0]
    for c, comp in enumerate(("none", "prandtl_glauert")):
        assert thrust.loc[comp, "thrust_coefficient"] == pytest.approx(art["thrust_coefficient"][c])
        assert thrust.loc[comp, "torque_coefficient"] == pytest.approx(art["torque_coefficient"][c])
        rows = loads[loads["compressibility"] == comp].sort_values("r_over_R")
        np.testing.assert_allclose(rows["r_over_R"], art["strip_mid"])
        np.testing.assert_allclose(rows["normal_force_coefficient"], art["normal_force"][c])
        np.testing.assert_allclose(rows["chord_force_coefficient"], art["chord_force"][c])
        np.testing.assert_allclose(rows["moment_coefficient"], art["moment"][c])
    pressure = tables["pressure"]
    at = pressure[(pressure["pitch_deg"] == 8.0) & (pressure["r_over_R"] == 0.8) & (pressure["compressibility"] == "none")]
    for side in ("upper", "lower"):
        np.testing.assert_allclose(at[at["surface"] == side]["cp"], _computed_cp(8.0, 0.8, side == "upper", 0))


def test_potential_flow_floor_of_each_row(tables):
    """rms_error_2d_potential: exact 2-D potential flow at the measured section normal force of that station's
    (and collective's) taps, incompressible on the `none` rows and at the local section Mach M_tip r/R on the
    Prandtl-Glauert rows (the report's Cp convention sqrt(1 - (M_tip r/R)^2))."""
    tables, cfg = tables
    measured, _ = hover_report.read_reference(cfg)
    err = tables["pressure_error"].set_index(["pitch_deg", "r_over_R", "surface", "compressibility"])
    for pitch in (5.0, 8.0):
        at = measured[np.isclose(measured["theta_c_deg"], pitch)]
        for st in STATIONS:
            c_n = measured_normal_force(at, st)
            for comp, mach in (("none", 0.0), ("prandtl_glauert", cfg["tip_mach"] * st)):
                section = potential_flow_cp(c_n, mach)
                for side in ("upper", "lower"):
                    taps = at[np.isclose(at["r_over_R"], st) & (at["surface"] == side)]
                    expected = math.sqrt(np.mean((section(taps["x_over_c"].to_numpy(), side == "upper")
                                                  - taps["Cp"].to_numpy()) ** 2))
                    assert err.loc[(pitch, st, side, comp), "rms_error_2d_potential"] == pytest.approx(expected,
                                                                                                      rel=1e-9)
    # the local Mach at 0.80 R differs enough from M_tip for the floor to tell them apart
    st = 0.80
    c_n = measured_normal_force(measured[np.isclose(measured["theta_c_deg"], 8.0)], st)
    x = TAPS
    assert np.max(np.abs(potential_flow_cp(c_n, cfg["tip_mach"] * st)(x, True)
                         - potential_flow_cp(c_n, cfg["tip_mach"])(x, True))) > 1e-3


@pytest.mark.parametrize("mach", [0.0, 0.35])
def test_potential_flow_cp_carries_the_requested_normal_force(mach):
    """potential_flow_cp(c_n, M): the integral of (Cp_lower - Cp_upper) d(x/c) of the returned Cp is c_n, also
    under Prandtl-Glauert (incompressible section at c_n beta, Cp / beta: c_n beta / beta = c_n), and the
    compressible Cp is the incompressible one at c_n beta scaled by 1 / beta."""
    c_n = 0.3
    section = potential_flow_cp(c_n, mach)
    x = 0.5 * (1.0 - np.cos(np.linspace(0.0, np.pi, 4001)))
    integral = np.trapezoid(section(x, False) - section(x, True), x)
    assert integral == pytest.approx(c_n, rel=0.01)
    beta = math.sqrt(1.0 - mach**2)
    inc = potential_flow_cp(c_n * beta, 0.0)
    np.testing.assert_allclose(section(x, True), inc(x, True) / beta, rtol=1e-6, atol=1e-9)


def test_measured_normal_force_closes_the_section_by_hand():
    """Closed section (shared leading-edge tap, trailing edge at the mean of the last taps) and open: c_n =
    the trapezoids by hand."""
    up, lo = (0.6, -0.5, -0.3), (0.4, 0.3, 0.1)
    rows = [{"r_over_R": 0.5, "surface": "upper", "x_over_c": x, "Cp": c} for x, c in zip((0.0, 0.5, 0.9), up)]
    rows += [{"r_over_R": 0.5, "surface": "lower", "x_over_c": x, "Cp": c} for x, c in zip((0.1, 0.5, 0.8), lo)]
    rows += [{"r_over_R": 0.8, "surface": s, "x_over_c": 0.5, "Cp": 9.0} for s in ("upper", "lower")]  # other station
    cp = pd.DataFrame(rows)
    # open: the taps as they are
    open_cn = np.trapezoid(lo, (0.1, 0.5, 0.8)) - np.trapezoid(up, (0.0, 0.5, 0.9))
    assert measured_normal_force(cp, 0.5, closed=False) == pytest.approx(open_cn)
    # closed: the lower surface starts at the upper's x = 0 tap (the more forward one, Cp 0.6), both end at
    # x = 1 with the mean of their last taps, (-0.3 + 0.1) / 2 (last taps at 0.9 and 0.8: the TE value counts)
    te = 0.5 * (up[-1] + lo[-1])
    lower = np.trapezoid([up[0], *lo, te], [0.0, 0.1, 0.5, 0.8, 1.0])
    upper = np.trapezoid([*up, te], [0.0, 0.5, 0.9, 1.0])
    assert measured_normal_force(cp, 0.5) == pytest.approx(lower - upper)
    # mirrored (lower tap more forward): the shared tap is the lower one
    swapped = cp.assign(surface=cp["surface"].map({"upper": "lower", "lower": "upper"}), Cp=-cp["Cp"])
    assert measured_normal_force(swapped, 0.5) == pytest.approx(lower - upper)


class _WakePlan:
    """One free-wake collective: its geometry artifact (C_T history, markers) and its hover artifact."""

    def __init__(self, history, converged):
        self.history, self.converged = np.asarray(history, float), converged
        labels = {"configuration": "hover", "pitch_deg": 8.0, "wake_model": "free"}
        self.tasks = [SimpleNamespace(stage="geometry", key="g", config={}, labels=labels),
                      SimpleNamespace(stage="hover", key="h8", config={}, labels=labels)]

    def ordered(self):
        return list(self.tasks)

    def read(self, stage, key):
        if stage == "hover":
            return _hover_artifact(8.0)
        ages = np.arange(3)
        markers = np.zeros((2, 3, 2, 3))                    # blade, age, line point (root, tip), xyz
        markers[:, :, -1, 0] = 0.9 - 0.05 * ages            # tip line contracts ...
        markers[:, :, -1, 1] = 0.1
        markers[:, :, -1, 2] = -0.01 * ages                 # ... and descends
        markers[:, :, 0, 0] = 0.2
        return SimpleNamespace(arrays={"thrust_history": self.history, "markers": markers,
                                       "dpsi": np.deg2rad(10.0)},
                               meta={"wake_converged": self.converged, "rollup_station": None})


def test_free_wake_state_in_thrust_csv():
    """wake_last_change of a free wake: the relative C_T change of its last sweep, |c[-1] - c[-2]| / |c[-1]|
    (what bem.free_wake_settled's "step" rule compares with its tolerance); wake_iterations = sweeps = values - 1;
    wake_window_change: the spread over the last 3 sweeps; wake_converged carried."""
    from rotorcore.aero.bem import free_wake_settled

    history = [9.0, 4.0, 4.02, 3.99, 4.05]
    plan = _WakePlan(history, converged=False)
    tables = build_hover_tables(plan, plan, {"tip_mach": 0.439})
    thrust = tables["thrust"]
    assert len(thrust) == 2
    assert thrust["wake_last_change"].to_numpy() == pytest.approx(np.full(2, 0.06 / 4.05), rel=1e-12)
    assert (thrust["wake_iterations"] == 4).all() and not thrust["wake_converged"].any()
    assert thrust["wake_window_change"].to_numpy() == pytest.approx(np.full(2, 0.06 / 3.99), rel=1e-12)
    # consistent with the step rule at a tolerance just above / below the reported last change (the last step)
    change = float(thrust["wake_last_change"].iloc[0])
    assert free_wake_settled(history, 1.001 * change, sweeps=1) and not free_wake_settled(history, 0.999 * change,
                                                                                         sweeps=1)
    # wake geometry: age in degrees of dpsi steps, radius sqrt(x^2 + y^2), tip line = the last line point
    geo = tables["wake_geometry"]
    tip = geo[(geo["blade"] == 0) & (geo["line"] == "tip")].sort_values("age_deg")
    np.testing.assert_allclose(tip["age_deg"], [0.0, 10.0, 20.0])
    np.testing.assert_allclose(tip["r_over_R"], np.hypot(0.9 - 0.05 * np.arange(3), 0.1))
    np.testing.assert_allclose(tip["z_over_R"], -0.01 * np.arange(3))
    root = geo[(geo["blade"] == 1) & (geo["line"] == "root")]
    np.testing.assert_allclose(root["r_over_R"], 0.2)
