"""Audit tests (mutation audit of rotorcore.aero.wake): Landgrebe twist terms and C_T clamp, the far wake's
default age step, the roll-up prescribed wake's offset law, tip_law_weights' documented end cases, the
free-wake sweep's second-order trapezoid and its relaxation, roll_up_lines on a short Kutta panel, the
blade-clearance safeguard's crossing rule and tip widening, and flat_wake's direction normalisation."""

import math

import numpy as np
import pytest

from rotorcore.aero.geometry import rotor_blades
from rotorcore.aero.wake import (WakeGeometry, convect_markers, flat_wake, keep_clear_of_blades,
                                 landgrebe_descent, landgrebe_hover_wake, marker_ages, roll_up_lines,
                                 tip_law_weights)


# --- Landgrebe laws (THEORY.md §4.3) ----------------------------------------------------------------------

@pytest.mark.parametrize("twist_deg", [-8.0, 6.0])
def test_landgrebe_tip_descent_rates_carry_the_twist_terms_of_theory(twist_deg):
    """k1 = -0.25 (C_T / sigma + 0.001 theta_tw[deg]), k2 = -(1 + 0.01 theta_tw) sqrt(C_T) (THEORY.md §4.3)."""
    ct, sigma, nb = 0.006, 0.07, 3
    passage = 2 * np.pi / nb
    age = np.array([0.0, 0.5 * passage, passage, passage + 1.0, passage + 3.0])
    _, z = landgrebe_descent(age, 1.0, thrust_coefficient=ct, solidity=sigma, n_blades=nb, twist_deg=twist_deg)
    k1 = -0.25 * (ct / sigma + 0.001 * twist_deg)
    k2 = -(1.0 + 0.01 * twist_deg) * np.sqrt(ct)
    np.testing.assert_allclose(z, np.where(age <= passage, k1 * age, k1 * passage + k2 * (age - passage)),
                               rtol=1e-12, atol=1e-15)


def test_landgrebe_negative_thrust_gives_the_finite_zero_thrust_wake():
    """A negative C_T (negative collective) has no sqrt(C_T): the laws are those of C_T = 0, finite."""
    age = np.linspace(0.0, 4 * np.pi, 30)
    for eta in (1.0, 0.6):
        r_neg, z_neg = landgrebe_descent(age, eta, thrust_coefficient=-2e-3, solidity=0.05, n_blades=2)
        r0, z0 = landgrebe_descent(age, eta, thrust_coefficient=0.0, solidity=0.05, n_blades=2)
        assert np.all(np.isfinite(z_neg)) and np.all(np.isfinite(r_neg))
        np.testing.assert_array_equal(z_neg, z0)
        np.testing.assert_array_equal(r_neg, r0)


@pytest.mark.parametrize("dpsi_deg, step_deg", [(5.0, 10.0), (15.0, 15.0)])
def test_far_wake_default_step_is_the_larger_of_dpsi_and_10_deg(dpsi_deg, step_deg):
    s = rotor_blades(collective=np.deg2rad(8.0), n_chord=8, n_span=4)
    w = landgrebe_hover_wake(s.te_points, thrust_coefficient=0.005, solidity=0.05, dpsi=np.deg2rad(dpsi_deg),
                             n_revolutions=1, far_revolutions=1)
    assert w.n_far_rows == round(360.0 / step_deg)
    tip = w.far_markers[0, :, -1]
    az = np.unwrap(np.arctan2(tip[:, 1], tip[:, 0]))
    np.testing.assert_allclose(np.diff(az), -np.deg2rad(step_deg), atol=1e-12)


def test_rollup_prescribed_wake_offsets_decay_exponentially_to_a_thousandth():
    """rollup_age: each tip-law line starts at its own trailing-edge point and its radial offset from the tip
    vortex (both contracted by the tip ratio) decays as exp(-age / rollup_age), floored at 1e-3 of the
    initial offset; it descends with the tip vortex; inboard lines are those of the plain wake."""
    s = rotor_blades(collective=np.deg2rad(8.0), n_chord=8, n_span=6)
    ct, sigma, dpsi, first, ra = 0.005, 0.05, np.deg2rad(10.0), 3, np.deg2rad(20.0)
    kw = dict(thrust_coefficient=ct, solidity=sigma, dpsi=dpsi, n_revolutions=2, first_tip_station=first)
    rolled = landgrebe_hover_wake(s.te_points, rollup_age=ra, **kw)
    separate = landgrebe_hover_wake(s.te_points, **kw)
    ages = rolled.ages
    r = np.hypot(rolled.markers[..., 0], rolled.markers[..., 1])           # (nb, ages, lines)
    r0 = np.hypot(s.te_points[..., 0], s.te_points[..., 1])                # (nb, lines)
    ratio = 0.78 + 0.22 * np.exp(-(0.145 + 27 * ct) * ages)
    tip = r[:, :, -1]
    np.testing.assert_allclose(tip, ratio[None] * r0[:, -1:], rtol=1e-12)
    for j in range(first, s.n_span):
        offset = tip - r[:, :, j]
        expected = ratio[None] * (r0[:, -1:] - r0[:, j:j + 1]) * np.maximum(np.exp(-ages / ra), 1e-3)[None]
        np.testing.assert_allclose(offset, expected, rtol=1e-9, atol=1e-14)
        np.testing.assert_allclose(rolled.markers[:, :, j, 2] - s.te_points[:, None, j, 2],
                                   rolled.markers[:, :, -1, 2] - s.te_points[:, None, -1, 2], atol=1e-14)
    assert np.exp(-ages[-1] / ra) < 1e-3                                      # the floor is reached
    np.testing.assert_array_equal(rolled.markers[:, :, :first], separate.markers[:, :, :first])


def test_tip_law_weights_keep_the_tip_line_whole_and_refuse_negative_stations():
    n = 6
    w = tip_law_weights(n, n - 1.0, blend=True)                  # the ramp alone would give 7/8 at the tip
    assert w[-1] == 1.0 and w[-2] == pytest.approx(0.125)
    for blend, s in ((True, -0.5), (False, -1.0)):
        with pytest.raises(ValueError, match="first_tip_station"):
            tip_law_weights(n, s, blend=blend)


# --- free-wake sweep ----------------------------------------------------------------------------------------

def _exact_path(ages, radii):
    """A trailed line P(age) in the rotating frame and the inertial velocity V = dP/dage + z x P along it."""
    r = radii[None, :] * (0.8 + 0.2 * np.exp(-0.5 * ages))[:, None]
    dr = radii[None, :] * (-0.1 * np.exp(-0.5 * ages))[:, None]
    phi = (-ages + 0.15 * np.sin(ages))[:, None] + 0.0 * radii[None, :]
    dphi = (-1.0 + 0.15 * np.cos(ages))[:, None] + 0.0 * radii[None, :]
    z = (-0.04 * ages - 0.01 * ages**2)[:, None] + 0.0 * radii[None, :]
    dz = (-0.04 - 0.02 * ages)[:, None] + 0.0 * radii[None, :]
    p = np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=-1)
    dp = np.stack([dr * np.cos(phi) - r * dphi * np.sin(phi), dr * np.sin(phi) + r * dphi * np.cos(phi), dz],
                  axis=-1)
    frame = np.stack([-p[..., 1], p[..., 0], np.zeros_like(z)], axis=-1)    # z x P
    return p, dp + frame


def _sweep_error(dpsi, kutta_fraction):
    n_rows = int(round(2 * np.pi / dpsi))
    ages = marker_ages(dpsi, n_rows, kutta_fraction)
    p, v = _exact_path(ages, np.array([0.5, 0.8, 1.0]))
    wake = WakeGeometry(markers=p[None], dpsi=dpsi, kutta_fraction=kutta_fraction)
    swept = convect_markers(wake, v[None], relaxation=1.0)
    return np.abs(swept.markers - wake.markers).max()


@pytest.mark.parametrize("kutta_fraction", [1.0, 0.25])
def test_sweep_integrates_a_known_line_at_second_order(kutta_fraction):
    """dP/dpsi_w = V - z x P integrated with the trapezoidal displacement and the exact frame rotation: on a
    line whose velocity is known exactly, one sweep reproduces it with a global error O(dpsi^2)."""
    errors = [_sweep_error(np.deg2rad(d), kutta_fraction) for d in (10.0, 5.0, 2.5)]
    assert errors[0] < 2e-3
    for coarse_err, fine_err in zip(errors, errors[1:]):
        assert 3.5 < coarse_err / fine_err < 4.5, errors


def test_sweep_relaxation_blends_old_and_new_lines():
    dpsi = np.deg2rad(10.0)
    ages = marker_ages(dpsi, 36)
    p, v = _exact_path(ages, np.array([0.6, 1.0]))
    old = WakeGeometry(markers=p[None] + 0.01 * np.sin(np.arange(p.size)).reshape(p.shape)[None], dpsi=dpsi)
    full = convect_markers(old, v[None], relaxation=1.0).markers
    np.testing.assert_array_equal(convect_markers(old, v[None], relaxation=0.0).markers, old.markers)
    np.testing.assert_allclose(convect_markers(old, v[None], relaxation=0.3).markers,
                               old.markers + 0.3 * (full - old.markers), atol=1e-15)
    assert np.abs(full - old.markers).max() > 1e-3


def test_roll_up_lines_uses_the_wake_ages_with_a_short_kutta_panel():
    """w = max(exp(-age / rollup_age), 1e-3) at the marker ages dpsi (0, f, 1 + f, ...), not a * dpsi."""
    rng = np.random.default_rng(7)
    dpsi, f, ra, first = np.deg2rad(10.0), 0.25, np.deg2rad(15.0), 2
    wake = WakeGeometry(markers=rng.normal(size=(2, 8, 5, 3)), dpsi=dpsi, kutta_fraction=f)
    g = np.array([0.1, 0.2, 0.3, 0.4, 0.6])
    out = roll_up_lines(wake, g, first, ra).markers
    w = g[first:]
    c_old = np.einsum("kajx,j->kax", wake.markers[:, :, first:], w) / w.sum()
    spread_old = np.linalg.norm(wake.markers[:, :, first:] - c_old[:, :, None], axis=-1)
    spread_new = np.linalg.norm(out[:, :, first:] - c_old[:, :, None], axis=-1)
    weight = np.maximum(np.exp(-dpsi * np.r_[0.0, f + np.arange(7)] / ra), 1e-3)
    np.testing.assert_allclose(spread_new, weight[None, :, None] * spread_old, rtol=1e-12, atol=1e-14)


# --- blade clearance ---------------------------------------------------------------------------------------

def _surface_and_wake():
    surface = rotor_blades(n_blades=2, chord=0.1, root_cutout=0.2, n_chord=8, n_span=6,
                           collective=math.radians(8.0))
    wake = landgrebe_hover_wake(surface.te_points, thrust_coefficient=0.005, solidity=0.06,
                                dpsi=math.radians(10.0), n_revolutions=1.0)
    return surface, wake


def test_a_marker_that_crossed_the_blade_is_put_back_on_the_side_it_came_from():
    """Another blade's marker that went from 0.3 c above blade 0's chord to 0.3 c below it since ``previous``
    (farther than the clearance, but through the blade) is put back at the clearance above it."""
    surface, wake = _surface_and_wake()
    c, clearance, j = surface.chord, 0.15 * surface.chord, 3
    qc, along, up = surface.quarter_chord[0, j], surface.section_chordwise[0, j], surface.section_normal[0, j]
    before, after = qc + 0.25 * c * along + 0.3 * c * up, qc + 0.25 * c * along - 0.3 * c * up
    m_prev, m_now = wake.markers.copy(), wake.markers.copy()
    m_prev[1, 5, j], m_now[1, 5, j] = before, after
    cleared = keep_clear_of_blades(wake.with_markers(m_now), surface, clearance,
                                   previous=wake.with_markers(m_prev)).markers
    assert float((cleared[1, 5, j] - qc) @ up) == pytest.approx(clearance, rel=1e-9)
    assert float((cleared[1, 5, j] - qc) @ along) == pytest.approx(0.25 * c, rel=1e-9)
    # without ``previous`` the same marker is on the lower side and far enough: left alone
    alone = keep_clear_of_blades(wake.with_markers(m_now), surface, clearance).markers
    np.testing.assert_array_equal(alone[1, 5, j], after)


def test_the_planform_is_widened_by_the_clearance_beyond_the_tip():
    """A marker half a clearance outboard of the tip, 0.02 c above the chord, is inside the widened planform."""
    surface, wake = _surface_and_wake()
    c, clearance, j = surface.chord, 0.15 * surface.chord, surface.n_span - 1
    qc, along, up = surface.quarter_chord[0, j], surface.section_chordwise[0, j], surface.section_normal[0, j]
    axis = surface.span_axis[0]
    point = qc + (surface.stations[-1] + 0.5 * clearance - qc @ axis) * axis + 0.25 * c * along + 0.02 * c * up
    m = wake.markers.copy()
    m[1, 5, 2] = point
    cleared = keep_clear_of_blades(wake.with_markers(m), surface, clearance).markers
    assert float((cleared[1, 5, 2] - qc) @ up) == pytest.approx(clearance, rel=1e-9)


def test_flat_wake_rows_have_the_row_length_whatever_the_direction_norm():
    te = np.zeros((1, 3, 3))
    te[0, :, 0] = [0.0, 1.0, 2.0]
    unit = flat_wake(te, direction=np.array([0.0, -1.0, 0.0]), row_length=0.5, n_rows=3)
    long = flat_wake(te, direction=np.array([0.0, -4.0, 0.0]), row_length=0.5, n_rows=3)
    np.testing.assert_array_equal(long.markers, unit.markers)
    np.testing.assert_allclose(np.diff(unit.markers[0, 1:, 0, 1]), -0.5)
