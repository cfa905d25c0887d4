"""Betz roll-up of the free hover wake (rotorcore.aero.wake.roll_up_lines, bem.hover_free_wake(rollup_age=...)).

Without roll-up the outboard trailed lines of the Table-1 rotor (0.01 R apart, core 0.05 c) orbit each other
faster than the 5 deg age step resolves and the relaxation never settles; with them drawn onto one tip vortex
it converges.  The contrast is measured here on a 16 x 10 blade.
"""

import math

import numpy as np
import pytest

from rotorcore.aero import bem
from rotorcore.aero.geometry import rotor_blades
from rotorcore.aero.wake import WakeGeometry, landgrebe_hover_wake, roll_up_lines


def _synthetic_wake():
    rng = np.random.default_rng(3)
    markers = rng.normal(size=(2, 9, 6, 3))
    far = rng.normal(size=(2, 4, 6, 3))
    far[:, 0] = markers[:, -1]
    return WakeGeometry(markers=markers, dpsi=np.deg2rad(10.0), far_markers=far)


def test_roll_up_lines_keeps_the_vorticity_centroid_and_shrinks_the_spread():
    wake = _synthetic_wake()
    g = np.array([0.3, 0.1, 0.05, -0.2, -0.5, -0.25])          # trailed strengths, lines 0..5
    first, age = 3, np.deg2rad(15.0)
    out = roll_up_lines(wake, g, first, age)
    old, new = wake.markers, out.markers
    np.testing.assert_array_equal(new[:, :, :first], old[:, :, :first])      # inboard lines untouched
    np.testing.assert_allclose(new[:, 0], old[:, 0], atol=1e-15)            # trailing edge stays (w = 1)
    w = np.abs(g[first:])
    c_old = np.einsum("kajx,j->kax", old[:, :, first:], w) / w.sum()
    c_new = np.einsum("kajx,j->kax", new[:, :, first:], w) / w.sum()
    np.testing.assert_allclose(c_new, c_old, atol=1e-13)                    # the tip vortex stays where it is
    ages = wake.dpsi * np.arange(old.shape[1])
    weight = np.maximum(np.exp(-ages / age), 1e-3)
    spread_old = np.linalg.norm(old[:, :, first:] - c_old[:, :, None], axis=-1)
    spread_new = np.linalg.norm(new[:, :, first:] - c_new[:, :, None], axis=-1)
    np.testing.assert_allclose(spread_new, weight[None, :, None] * spread_old, rtol=1e-12, atol=1e-14)
    assert spread_new[:, -1].max() < 0.01 * spread_old[:, -1].max()            # 80 deg: nearly one line
    # the far wake stays attached to the moved last dynamic marker
    np.testing.assert_allclose(out.far_markers[:, 0], new[:, -1], atol=1e-13)


def test_roll_up_lines_leaves_a_single_line_or_a_zero_group_alone():
    wake = _synthetic_wake()
    assert roll_up_lines(wake, np.ones(6), 5, 0.2) is wake                  # one line: nothing to merge
    assert roll_up_lines(wake, np.array([1, 1, 1, 0, 0, 0.0]), 3, 0.2) is wake         # no vorticity outboard
    mixed = roll_up_lines(wake, np.array([0, 0, 0, 1.0, -1.0, 1.0]), 3, 0.2).markers    # |g|: mean of the lines
    centre = wake.markers[:, :, 3:].mean(axis=2)
    np.testing.assert_allclose(mixed[:, :, 3:].mean(axis=2), centre, atol=1e-13)


def test_rollup_age_is_validated():
    s = rotor_blades(n_blades=2, chord=np.pi / 40, root_cutout=0.1, collective=np.deg2rad(8.0), n_chord=8, n_span=4)
    with pytest.raises(ValueError, match="rollup_age"):
        bem.hover_free_wake(s, solidity=0.05, rollup_age=-0.1, max_iterations=1)


@pytest.fixture(scope="module")
def table1_free_wakes():
    """Table-1 rotor (sigma = 0.05), 16 x 10 panels, 5 deg, 2 + 10 far revolutions, 8 deg, core 0.05 c."""
    chord = math.pi * 0.05 / 2
    s = rotor_blades(n_blades=2, chord=chord, root_cutout=0.1, collective=np.deg2rad(8.0), n_chord=16, n_span=10)
    start = bem.hover_prescribed_wake(s, solidity=0.05, dpsi=np.deg2rad(5.0), rollup=True, clearance=0.15,
                                      far_revolutions=10.0, last_row_factor=0.999)
    kw = dict(solidity=0.05, dpsi=np.deg2rad(5.0), initial=start, core_radius=0.05 * chord,
              last_row_factor=0.999, far_revolutions=10.0)
    return dict(surface=s, start=start, rolled=bem.hover_free_wake(s, rollup_age=np.deg2rad(15.0), **kw),
                separate=bem.hover_free_wake(s, rollup_age=None, **kw))


def test_free_wake_with_rollup_converges_on_the_table1_rotor(table1_free_wakes):
    """With roll-up: 3 consecutive sweeps below 0.5 % (measured: 8 sweeps, C_T 0.00348 against 0.00376 of
    the prescribed start).  Separate lines: no convergence in 24 sweeps (C_T 0.0030-0.0037 from sweep to sweep)."""
    rolled, separate, start = table1_free_wakes["rolled"], table1_free_wakes["separate"], table1_free_wakes["start"]
    assert start.rollup_station is not None
    assert rolled.converged
    hist = np.asarray(rolled.thrust_history)
    assert np.all(np.abs(np.diff(hist[-4:])) < 5e-3 * np.abs(hist[-3:]))
    assert rolled.thrust_coefficient == pytest.approx(start.thrust_coefficient, rel=0.15)
    # the contrast: without roll-up, far more sweeps (or none converge) and larger sweep-to-sweep swings
    swings = lambda h: np.max(np.abs(np.diff(h[1:])) / np.abs(h[2:]))                   # noqa: E731
    assert (not separate.converged) or len(separate.thrust_history) > len(rolled.thrust_history)
    assert swings(np.asarray(separate.thrust_history)) > 3 * swings(hist)


def test_rolled_up_tip_vortex_is_one_line_that_contracts_and_descends(table1_free_wakes):
    rolled, s = table1_free_wakes["rolled"], table1_free_wakes["surface"]
    station = table1_free_wakes["start"].rollup_station
    m = rolled.model.wake.markers[0]
    ages = rolled.model.wake.dpsi * np.arange(m.shape[0])
    late = ages > np.deg2rad(120.0)
    group = m[late][:, station:]
    spread = np.linalg.norm(group - group.mean(axis=1, keepdims=True), axis=-1).max()
    assert spread < 0.1 * s.chord                                           # merged into one vortex
    tip = m[:, -1]
    r = np.hypot(tip[:, 0], tip[:, 1])
    one_rev = int(round(2 * np.pi / rolled.model.wake.dpsi))
    assert 0.7 < r[one_rev] < 0.95                                          # contracted after one revolution
    assert tip[one_rev, 2] < tip[one_rev // 2, 2] < 0.0                      # below the disc, still descending
