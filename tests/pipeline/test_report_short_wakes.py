"""report.md names the reduced wakes that have fewer states than the n_modes asked for."""

from __future__ import annotations

import pandas as pd

from pipeline.report import _short_reduced_wakes


def _eigenvalues(rows):
    return pd.DataFrame(rows, columns=["method", "n_modes", "n_wake_states", "pitch_deg"]).assign(
        n_wake_states=lambda d: d["n_wake_states"].astype("Int64"))


def test_a_count_above_the_wake_size_is_named_with_the_states_kept():
    eig = _eigenvalues([("direct", 0, 192, 0.0), ("mrom", 4, 4, 0.0), ("mrom", 5000, 192, 0.0),
                        ("mrom", 5000, 192, 6.0), ("balanced", 300, 150, 0.0), ("balanced", 300, 160, 6.0)])
    lines = _short_reduced_wakes(eig)
    assert lines[0] == "## Note: reduced wakes with fewer states than asked"
    assert [line for line in lines if line.startswith("- ")] == ["- balanced 300: 150-160 states",
                                                                  "- mrom 5000: 192 states"]


def test_no_note_when_every_reduced_wake_has_its_count_or_more():
    # MROM-20 keeping 21 modes (a complex pair at the cut kept whole) and the root-matched wake's larger
    # state count are not short; strip-theory rows have no wake states
    eig = _eigenvalues([("direct", 0, 2880, 0.0), ("mrom", 20, 21, 2.5), ("root_matched", 20, 64, 2.5),
                        ("direct", 0, None, 2.5)])
    assert _short_reduced_wakes(eig) == []
    assert _short_reduced_wakes(eig.iloc[:0]) == [] and _short_reduced_wakes(eig.drop(columns="n_wake_states")) == []
