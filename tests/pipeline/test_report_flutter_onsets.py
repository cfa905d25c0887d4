"""The flutter table says how each 3-D onset was found, and report.md lists the jumps and the stopped searches."""

import math

import pandas as pd

from pipeline import report

BASE = {"aero_model": "panel3d", "omega_v": 1.2, "omega_w": 1.15, "omega_phi": 2.5, "method": "mrom", "n_modes": 4,
        "configuration": "rotor"}


def _row(mode, crit, meta, state):
    return {**BASE, "mode": mode, "critical_pitch_deg": crit, **report._onset_columns(meta),
            "swept_range_state": state}


def test_onset_columns_and_the_report_list_of_jumps_and_stopped_searches():
    crossing = {"found": True, "onset_kind": "crossing", "onset_bracket_deg": [2.83, 2.84],
                "onset_real_per_rev": [-1e-5, 2e-5]}
    jump = {"found": True, "onset_kind": "jump", "onset_bracket_deg": [8.639, 8.647],
            "onset_real_per_rev": [-0.13, 0.36], "reason": "Re s jumps from -0.1300 to +0.3600 per rev"}
    lost = {"found": False, "onset_kind": "", "onset_bracket_deg": [1.75, 2.0], "onset_real_per_rev": [-0.002, 0.25],
            "reason": "lost the flap #1 root at coupling 0.8477 at 1.876 deg inside the bracket"}
    none = {"found": False, "reason": "no stable-to-unstable crossing on the pitch grid"}
    columns = report._onset_columns(jump)
    assert columns == {"onset_kind": "jump", "onset_bracket_low_deg": 8.639, "onset_bracket_high_deg": 8.647,
                       "real_below_per_rev": -0.13, "real_above_per_rev": 0.36,
                       "search_note": "Re s jumps from -0.1300 to +0.3600 per rev"}
    strip = report._onset_columns({"found": True})          # strip theory: no search details
    assert strip["onset_kind"] == "" and math.isnan(strip["onset_bracket_low_deg"]) and strip["search_note"] == ""

    tables = {name: pd.DataFrame(columns=cols) for name, cols in report.TABLES.items()}
    tables["flutter_boundary"] = pd.DataFrame([_row("lag", 2.84, crossing, "crossing"),
                                               _row("torsion", 8.64, jump, "crossing"),
                                               _row("flap", math.nan, lost, "mixed"),
                                               _row("lag", math.nan, none, "mixed") | {"method": "direct"}])
    md = report._markdown("x", tables, [], {})
    section = md[md.index("## Flutter boundary"):md.index("## Figures")]
    listed = [line for line in section.splitlines() if line.startswith("- ")]
    assert listed == ["- panel3d omega 1.2 / 1.15 / 2.5, mrom 4, torsion: " + jump["reason"],
                      "- panel3d omega 1.2 / 1.15 / 2.5, mrom 4, flap: " + lost["reason"]]
    assert "| onset_kind |" in section and "| jump |" in section
