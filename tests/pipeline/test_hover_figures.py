"""The hover part's figures on a collective sweep: readable with many collectives, measured points per collective.

Synthetic tables in the hover part's columns (``HOVER_TABLES``), so that the figures are checked without a panel
solution; the measured data are the shipped Caradonna-Tung files.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from pipeline import hover_report
from pipeline.hover_report import HOVER_FIGURES, HOVER_TABLES, measured_normal_force

REFERENCE = Path(__file__).resolve().parents[2].parent / "shared" / "reference"

CP_FILE = REFERENCE / "caradonna_tung_1981_cp_table17_theta8_1250rpm_M0439.csv"
CT_FILE = REFERENCE / "caradonna_tung_1981_thrust_CT_theta8.csv"
HOVER_CFG = {"reference_cp": str(CP_FILE), "reference_thrust": str(CT_FILE), "tip_mach": 0.439}


def _tables(pitches, models=("free", "prescribed")):
    """Hover tables with a plausible shape: c_n and C_T growing with the collective."""
    rows = {name: [] for name in HOVER_TABLES}
    r = np.linspace(0.15, 0.99, 10)
    x = 0.5 * (1.0 - np.cos(np.linspace(0.0, np.pi, 15)))
    for pitch in pitches:
        for model in models:
            for comp in ("none", "prandtl_glauert"):
                tag = {"wake_model": model, "compressibility": comp}
                gain = 1.0 if comp == "none" else 1.07
                rows["thrust"].append({"pitch_deg": pitch, "thrust_coefficient": gain * 6e-4 * pitch,
                                       "torque_coefficient": 3e-5 * pitch, **tag,
                                       "measured_thrust_coefficient": np.nan,
                                       # the free wake of 1 deg unsettled (not the first group of the table)
                                       "wake_converged": not (pitch == 1.0 and model == "free"),
                                       "rollup_station": 8, "wake_iterations": 7, "wake_last_change": 1e-3,
                                       "wake_window_change": 2e-3 if model == "free" else np.nan})
                for rr in r:
                    rows["sectional_loads"].append({"pitch_deg": pitch, "r_over_R": rr,
                                                    "normal_force_coefficient": gain * 0.04 * pitch * rr,
                                                    "chord_force_coefficient": 0.0, "moment_coefficient": 0.0,
                                                    **tag})
                for station in (0.5, 0.68, 0.8, 0.89, 0.96):
                    for side, sign in (("upper", -1.0), ("lower", 1.0)):
                        for xx in x:
                            rows["pressure"].append({"pitch_deg": pitch, "r_over_R": station, "surface": side,
                                                     "x_over_c": xx, "cp": sign * 0.1 * pitch * (1 - xx), **tag})
            for age in range(0, 720, 30):
                for line, radius in (("tip", 1.0 - 1e-4 * age), ("root", 0.15)):
                    rows["wake_geometry"].append({"wake_model": model, "pitch_deg": pitch, "blade": 0,
                                                  "line": line, "age_deg": float(age), "r_over_R": radius,
                                                  "z_over_R": -1e-4 * pitch * age})
    return {name: pd.DataFrame(r, columns=HOVER_TABLES[name]) for name, r in rows.items()}


@pytest.fixture
def drawn(monkeypatch, tmp_path):
    """write_hover_figures(tables) -> {figure name: the matplotlib figure it saved}."""
    def draw(tables):
        figures = []
        monkeypatch.setattr(hover_report.plt, "close", figures.append)
        files = hover_report.write_hover_figures(tables, tmp_path, HOVER_CFG)
        assert [f.stem for f in files] == list(HOVER_FIGURES[:3]) + ["thrust_vs_collective", "wake_geometry"]
        assert all(f.stat().st_size > 10_000 for f in files)
        return dict(zip((f.stem for f in files), figures))
    return draw


def _legend_labels(ax):
    legend = ax.get_legend()
    return [] if legend is None else [t.get_text() for t in legend.get_texts()]


def test_pitch_colours_name_up_to_three_collectives_and_bar_the_rest():
    colours, bar = hover_report._pitch_colours([8.0, 2.0])
    assert bar is None and set(colours) == {2.0, 8.0} and colours[2.0] != colours[8.0]
    colours, bar = hover_report._pitch_colours(range(13))
    assert bar is not None and bar.norm.vmin == 0.0 and bar.norm.vmax == 12.0
    assert len({tuple(c) for c in colours.values()}) == 13


def test_measured_section_loading_per_collective_is_the_closed_tap_integral():
    measured, _ = hover_report.read_reference(HOVER_CFG)
    points = hover_report._measured_normal_force_by_pitch(measured, [5.0, 8.0])
    assert set(points) == {8.0}                               # the shipped file is the 8 deg table only
    stations = [s for s, _ in points[8.0]]
    assert stations == pytest.approx([0.5, 0.68, 0.8, 0.89, 0.96])
    at8 = measured[np.isclose(measured["theta_c_deg"].astype(float), 8.0)]
    for station, c_n in points[8.0]:
        assert c_n == measured_normal_force(at8, station)
    # the data compilers' check values in the CSV header (closed section), 0.50 / 0.68 / 0.80 / 0.96
    check = dict(zip((0.5, 0.68, 0.8, 0.96), (0.2328, 0.2783, 0.2866, 0.2641)))
    for station, c_n in points[8.0]:
        if station in check:
            assert c_n == pytest.approx(check[station], abs=1e-4)


def test_a_thirteen_collective_sweep_gets_a_colour_bar_not_a_fifty_entry_legend(drawn):
    figures = drawn(_tables([float(p) for p in range(13)], models=("prescribed", "free")))
    span = figures["spanwise_loading"]
    panels = [ax for ax in span.axes if ax.get_title().endswith("wake")]
    assert [ax.get_title() for ax in panels] == ["prescribed wake", "free wake"]       # in the table's order
    assert len(span.axes) == 3                                # the two wake models and the colour bar
    for ax in panels:
        # two line styles and the measured points (8 deg only), whatever the number of collectives
        assert len(_legend_labels(ax)) == 3
        assert len(ax.get_lines()) == 13 * 2 + 1 + 3           # + measured 8 deg + the legend's style keys
    wake = figures["wake_geometry"]
    assert len(wake.axes) == 5 and all(len(_legend_labels(ax)) <= 2 for ax in wake.axes)
    thrust = figures["thrust_vs_collective"].axes[0]
    labels = _legend_labels(thrust)
    assert labels.count("hover wake not converged (last iterate)") == 1   # the 1 deg free wake's points
    assert any(label.startswith("measured") for label in labels)
    measured = [line for line in thrust.get_lines() if line.get_label().startswith("measured")][0]
    assert list(measured.get_xdata()) == [8.0] and list(measured.get_ydata()) == [0.00459]   # M_tip 0.439 only
    assert thrust.get_xlim()[0] < 0.0 < 12.0 < thrust.get_xlim()[1]


def test_one_collective_names_it_in_every_legend(drawn):
    figures = drawn(_tables([8.0]))
    span = figures["spanwise_loading"]
    assert len(span.axes) == 2                                # no colour bar
    labels = _legend_labels(span.axes[0])
    assert labels == ["θ=8°, incompressible", "θ=8°, Prandtl-Glauert",
                      "measured θ=8°: taps' ∫(Cp_lower − Cp_upper) d(x/c)"]
    thrust = figures["thrust_vs_collective"].axes[0]
    assert thrust.get_xlim()[0] < 0.0 and thrust.get_ylim()[0] == 0.0      # the single point in context
    assert "hover wake not converged (last iterate)" not in _legend_labels(thrust)


def test_cp_stations_has_a_row_for_each_collective_with_measured_taps(monkeypatch, tmp_path):
    """A measured file with another collective (here the 8 deg taps relabelled 5 deg) adds that collective's
    row of stations; a computed collective without taps (2 deg) adds none."""
    measured = pd.read_csv(CP_FILE, comment="#")
    both = pd.concat([measured, measured.assign(theta_c_deg=5)])
    path = tmp_path / "cp_5_and_8.csv"
    both.to_csv(path, index=False)
    figures = []
    monkeypatch.setattr(hover_report.plt, "close", figures.append)
    files = hover_report.write_hover_figures(_tables([2.0, 5.0, 8.0]), tmp_path, {**HOVER_CFG,
                                                                                 "reference_cp": str(path)})
    stations = dict(zip((f.stem for f in files), figures))["cp_stations"]
    titles = [ax.get_title() for ax in stations.axes]
    assert titles == [f"r/R = {s:g}, θ = {p:g}°" for p in (8.0, 5.0) for s in (0.5, 0.68, 0.8, 0.89, 0.96)]
    # the 5 deg row carries its own measured points
    row5 = stations.axes[5:]
    assert all(any(line.get_label() == "measured upper (Caradonna-Tung 1981)" for line in ax.get_lines())
               for ax in row5)
