"""The Sharpe correlation study (issue 6, paper Fig. 17): user-supplied blade properties and measured lag damping.

No Sharpe data ship here, so these tests use made-up measurements: they check the mechanics (the blade is the
one supplied, every measured pitch is computed, the table compares each point with the root of that pitch,
edits to the measurements redo only the report) and the refusals of bad input, not any physics.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from manifest_helpers import statuses
from pipeline.config import ConfigError
from pipeline.run import run_study

#: fast: the 2-D strip model only (the study's default is the 3-D panel model with the strip comparison)
STRIP = ("+study=sharpe_correlation", "aero=strip2d", "sweep.compare_strip2d=false", "sweep.pitch_deg=[0,3,6]",
         "+sharpe.blade_properties.omega_v=1.5", "+sharpe.blade_properties.omega_phi=5.0",
         "+sharpe.blade_properties.lock_number=6.0")


def _csv(tmp_path, text, name="measured.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_blade_properties_replace_the_rotor_and_measured_pitches_join_the_sweep(compose, tmp_path):
    csv = _csv(tmp_path, "pitch_deg,lag_damping,source\n4.5,0.012,fig17\n4.5,0.014,fig17\n8,0.02,fig17\n")
    cfg = compose(*STRIP, f"sharpe.measured_damping_csv={csv}")
    assert (cfg.rotor.omega_v, cfg.rotor.omega_phi, cfg.rotor.lock_number) == (1.5, 5.0, 6.0)
    assert cfg.rotor.omega_w == compose("+study=smoke").rotor.omega_w      # the rest stays the rotor group's
    assert cfg.sweep.pitch_deg == [0.0, 3.0, 4.5, 6.0, 8.0]
    assert cfg.sharpe.measured_damping_csv == str(csv.resolve())


@pytest.mark.parametrize("text, fragment", [
    ("pitch,lag_damping\n2,0.01\n", "lacks the column(s) pitch_deg"),
    ("pitch_deg,lag_damping\n2,abc\n", "lag_damping in data row 1 is 'abc'"),
    ("pitch_deg,lag_damping\n2,0.01\n3,nan\n", "lag_damping in data row 2"),
    ("pitch_deg,lag_damping\n", "no data rows"),
    ("pitch_deg,lag_damping\n60,0.01\n", "pitch_deg 60.0 lies outside"),
])
def test_bad_measured_damping_csv_is_refused_naming_the_key(compose, tmp_path, text, fragment):
    csv = _csv(tmp_path, text)
    with pytest.raises(ConfigError, match=r"^sharpe\.measured_damping_csv: ") as err:
        compose(*STRIP, f"sharpe.measured_damping_csv={csv}")
    assert fragment in str(err.value)


def test_missing_measured_damping_file_is_refused(compose, tmp_path):
    with pytest.raises(ConfigError, match=r"^sharpe\.measured_damping_csv: no such file: .*nowhere\.csv"):
        compose(*STRIP, f"sharpe.measured_damping_csv={tmp_path / 'nowhere.csv'}")


@pytest.mark.parametrize("override, key", [
    ("+sharpe.blade_properties.omegav=1.5", "sharpe.blade_properties.omegav: not a rotor field"),
    ("+sharpe.blade_properties.omega_w=fast", "sharpe.blade_properties.omega_w: must be a number"),
    ("+sharpe.blade_properties.n_blades=2.5", "sharpe.blade_properties.n_blades: must be an integer"),
    ("+sharpe.blade_properties.omega_w=0.9", "sharpe.blade_properties.omega_w = 0.9"),  # RotorParameters' check
    ("+sharpe.blade_properties.cd0=-0.01", "sharpe.blade_properties.cd0: must be"),       # the schema's range
    ("sweep.omega_v=[1.2]", "sweep.omega_v: must be null"),
    ("sharpe.rotor_speed_rpm=-1000", "sharpe.rotor_speed_rpm: must be a finite number > 0"),
])
def test_bad_blade_properties_are_refused_naming_the_key(compose, tmp_path, override, key):
    csv = _csv(tmp_path, "pitch_deg,lag_damping\n2,0.01\n")
    with pytest.raises(ConfigError) as err:
        compose(*STRIP, override, f"sharpe.measured_damping_csv={csv}")
    assert str(err.value).startswith(key), str(err.value)


def test_correlation_compares_each_measured_point_with_the_root_at_its_pitch(compose, tmp_path, outputs):
    from pipeline.analysis import load_results

    csv = _csv(tmp_path, "pitch_deg,lag_damping\n4.5,0.012\n4.5,0.014\n8,0.02\n")
    manifest = run_study(compose(*STRIP, f"sharpe.measured_damping_csv={csv}"))
    study = outputs / "studies" / "sharpe_correlation"
    table = pd.read_csv(study / "sharpe_correlation.csv")
    assert list(table.columns[:8]) == ["pitch_deg", "measured_lag_damping", "aero_model", "method", "n_modes",
                                       "lag_damping", "difference", "relative_difference"]
    assert table["pitch_deg"].tolist() == [4.5, 4.5, 8.0] and set(table["aero_model"]) == {"strip2d"}
    # the model value is the first lag root of eigenvalues.csv at exactly that pitch
    eig = load_results("sharpe_correlation", "eigenvalues", root=outputs)
    lag = eig[(eig["mode"] == "lag") & (eig["order"] == 1) & (eig["imag_per_rev"] >= 0)]
    for _, row in table.iterrows():
        root = lag[lag["pitch_deg"] == row["pitch_deg"]]
        assert len(root) == 1
        assert row["lag_damping"] == pytest.approx(-float(root["real_per_rev"].iloc[0]), rel=1e-12)
        assert row["difference"] == pytest.approx(row["lag_damping"] - row["measured_lag_damping"], abs=1e-15)
        assert row["relative_difference"] == pytest.approx(row["difference"] / row["measured_lag_damping"])
    assert eig["omega_v"].unique().tolist() == [1.5]              # the supplied blade, not Table 1's
    assert (study / "sharpe_correlation.png").stat().st_size > 10_000
    report = (study / "report.md").read_text()
    assert "## Correlation with measured lag damping" in report and "![sharpe_correlation]" in report
    assert set(statuses(manifest)["equilibrium"]) == {"computed"}

    # new measured values at the same pitches: nothing but the report is recomputed, and it shows them
    csv.write_text("pitch_deg,lag_damping\n4.5,0.010\n4.5,0.014\n8,0.03\n")
    again = run_study(compose(*STRIP, f"sharpe.measured_damping_csv={csv}"))
    st = statuses(again)
    assert all(set(v) == {"cached"} for k, v in st.items() if k != "report") and st["report"] == ["computed"]
    table2 = pd.read_csv(study / "sharpe_correlation.csv")
    assert table2["measured_lag_damping"].tolist() == [0.010, 0.014, 0.03]
    np.testing.assert_array_equal(table2["lag_damping"], table["lag_damping"])
    # unchanged: the report is cached as well
    assert statuses(run_study(compose(*STRIP, f"sharpe.measured_damping_csv={csv}")))["report"] == ["cached"]


def test_correlation_table_gives_nan_where_a_model_has_no_root():
    from pipeline.sharpe import correlation_table, summary_table

    eig = pd.DataFrame({"aero_model": ["panel3d"] * 2, "method": ["direct"] * 2, "n_modes": [0, 0],
                        "mode": ["lag", "lag"], "order": [1, 1], "pitch_deg": [2.0, 4.0],
                        "real_per_rev": [-0.01, -0.02], "imag_per_rev": [0.5, 0.5]})
    measured = pd.DataFrame({"pitch_deg": [2.0, 3.0], "lag_damping": [0.012, 0.0]})
    table = correlation_table(eig, measured)
    assert table["lag_damping"].iloc[0] == pytest.approx(0.01) and math.isnan(table["lag_damping"].iloc[1])
    assert table["difference"].iloc[0] == pytest.approx(-0.002)
    summary = summary_table(table)
    assert summary["n_points"].tolist() == [1] and summary["rms_difference"].iloc[0] == pytest.approx(0.002)


def test_the_study_compares_the_panel_model_and_strip_theory(compose, tmp_path, outputs):
    """The study's defaults (aero=panel3d with the strip comparison) on a coarse panel mesh: both models appear
    in the correlation table at the measured pitch."""
    csv = _csv(tmp_path, "pitch_deg,lag_damping\n6,0.02\n")
    coarse = ("+study=sharpe_correlation", "aero.n_chordwise=8", "aero.n_spanwise=4", "solver.dpsi_deg=15",
              "wake.revolutions=1", "sweep.pitch_deg=[6]", "+sharpe.blade_properties.omega_v=1.5",
              f"sharpe.measured_damping_csv={csv}")
    run_study(compose(*coarse))
    table = pd.read_csv(outputs / "studies" / "sharpe_correlation" / "sharpe_correlation.csv")
    assert sorted(table["aero_model"]) == ["panel3d", "strip2d"]
    assert np.isfinite(table["lag_damping"]).all() and (table["pitch_deg"] == 6.0).all()


def test_a_measured_decay_rate_in_1_per_s_is_converted_with_the_rotor_speed(compose, tmp_path, outputs):
    csv = _csv(tmp_path, "pitch_deg,decay_rate_per_s\n4.5,0.9\n")
    with pytest.raises(ConfigError, match=r"^sharpe\.rotor_speed_rpm: .*decay_rate_per_s.*got None"):
        compose(*STRIP, f"sharpe.measured_damping_csv={csv}")
    both = _csv(tmp_path, "pitch_deg,lag_damping,decay_rate_per_s\n4.5,0.01,0.9\n", "both.csv")
    with pytest.raises(ConfigError, match=r"^sharpe\.measured_damping_csv: .*both lag_damping and decay_rate"):
        compose(*STRIP, f"sharpe.measured_damping_csv={both}", "sharpe.rotor_speed_rpm=1000")
    run_study(compose(*STRIP, f"sharpe.measured_damping_csv={csv}", "sharpe.rotor_speed_rpm=1000"))
    row = pd.read_csv(outputs / "studies" / "sharpe_correlation" / "sharpe_correlation.csv").iloc[0]
    omega = 2 * math.pi * 1000 / 60                                   # rad/s
    assert row["measured_lag_damping"] == pytest.approx(0.9 / omega, rel=1e-12)
    assert row["measured_decay_rate_per_s"] == 0.9
    assert row["decay_rate_per_s"] == pytest.approx(row["lag_damping"] * omega, rel=1e-12)
