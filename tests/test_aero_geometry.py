"""Blade and wing panelling: closure, volume, orientation, pitch/precone/azimuth, deflection, wake lattice."""

import numpy as np
import pytest

from rotorcore.aero import kernels
from rotorcore.aero.bem import oriented
from rotorcore.aero.geometry import naca00_half_thickness, rectangular_wing, rotor_blades
from rotorcore.aero.wake import flat_wake, landgrebe_hover_wake

# integral_0^1 of the closed-trailing-edge NACA 00xx half thickness / (5 t): analytic term by term
NACA_AREA_FACTOR = 0.2969 * 2 / 3 - 0.1260 / 2 - 0.3516 / 3 + 0.2843 / 4 - 0.1036 / 5


def _area_vectors(corners):
    return 0.5 * np.cross(corners[:, 2] - corners[:, 0], corners[:, 3] - corners[:, 1])


def test_half_thickness_closed_trailing_edge_and_maximum():
    xi = np.linspace(0.0, 1.0, 20001)
    t = naca00_half_thickness(xi, 0.12)
    assert t[0] == 0.0 and abs(t[-1]) < 1e-12
    assert 2 * t.max() == pytest.approx(0.12, rel=2e-3)      # NACA 0012: 12% thick near 30% chord
    assert xi[np.argmax(t)] == pytest.approx(0.30, abs=0.01)


def test_blade_surface_is_closed_and_outward_with_the_section_volume():
    chord, cut = np.pi / 40, 0.1
    s = rotor_blades(chord=chord, root_cutout=cut, collective=np.deg2rad(6.0), n_chord=40, n_span=8)
    per = s.panels_per_blade
    for k in range(s.n_blades):
        c = s.corners[k * per:(k + 1) * per]
        av = _area_vectors(c)
        assert np.abs(av.sum(axis=0)).max() < 1e-12                           # closed surface
        volume = np.sum(c.mean(axis=1) * av) / 3.0                             # divergence theorem, > 0: outward
        exact = 2 * 5 * 0.12 * NACA_AREA_FACTOR * chord**2 * (1.0 - cut)
        assert volume == pytest.approx(exact, rel=5e-3)


def test_kernel_orientation_gives_interior_doublet_sum_minus_one():
    """The §4.1 sign test through oriented(): sum_j C_ij = -1 inside the blade, 0 outside."""
    s = rotor_blades(n_blades=1, chord=0.2, root_cutout=0.2, n_chord=16, n_span=6)
    panels = kernels.panel_set(oriented(s.corners))
    inside = np.array([[0.6, 0.0, 0.0], [0.9, -0.05, 0.002]])
    outside = np.array([[0.6, 0.0, 0.1], [1.2, 0.0, 0.0]])
    c_in = kernels.doublet_potential(panels, inside, far_field_factor=np.inf).sum(axis=1)
    c_out = kernels.doublet_potential(panels, outside, far_field_factor=np.inf).sum(axis=1)
    np.testing.assert_allclose(c_in, -1.0, atol=1e-9)
    np.testing.assert_allclose(c_out, 0.0, atol=1e-9)
    # the normals of kernels and the right-hand normal of the geometry agree
    np.testing.assert_allclose(np.einsum("ij,ij->i", panels.normals, _area_vectors(s.corners)), panels.areas,
                               rtol=1e-6)


def test_pitch_is_nose_up_about_the_quarter_chord_and_blades_are_rotated():
    theta, chord = np.deg2rad(10.0), 0.1
    s = rotor_blades(n_blades=3, chord=chord, collective=theta, n_chord=12, n_span=4)
    te = s.te_points[0]
    np.testing.assert_allclose(te[:, 1], -0.75 * chord * np.cos(theta), atol=1e-14)
    np.testing.assert_allclose(te[:, 2], -0.75 * chord * np.sin(theta), atol=1e-14)   # nose up: TE down
    np.testing.assert_allclose(s.section_normal[0, 0], [0.0, -np.sin(theta), np.cos(theta)], atol=1e-14)
    rot = np.array([[np.cos(2 * np.pi / 3), -np.sin(2 * np.pi / 3), 0], [np.sin(2 * np.pi / 3), np.cos(2 * np.pi / 3), 0], [0, 0, 1]])
    per = s.panels_per_blade
    np.testing.assert_allclose(s.corners[per:2 * per], s.corners[:per] @ rot.T, atol=1e-14)
    # trailing-edge bookkeeping: upper/lower TE panels of a strip touch the TE line
    for idx in (s.upper_te[1, 2], s.lower_te[1, 2]):
        assert s.strip[idx] == 2 and s.blade[idx] == 1 and s.chord_fraction[idx] > 0.95
    assert s.is_upper[s.upper_te[1, 2]] and not s.is_upper[s.lower_te[1, 2]]


def test_precone_and_deflection_move_the_sections():
    beta = np.deg2rad(2.0)
    s0 = rotor_blades(n_blades=1, precone=beta, n_chord=8, n_span=4)
    tip_qc = s0.quarter_chord[0, -1]
    assert tip_qc[2] / tip_qc[0] == pytest.approx(np.tan(beta), rel=1e-12)
    x = rotor_blades(n_blades=1, n_chord=8, n_span=4).stations
    w = 0.02 * x**2
    phi = -0.01 * x
    s = rotor_blades(n_blades=1, n_chord=8, n_span=4, flap=lambda r: 0.02 * r**2, twist=phi, lead=-0.003)
    np.testing.assert_allclose(s.te_points[0, :, 2], w - 0.75 * s.chord * np.sin(phi), atol=1e-14)
    np.testing.assert_allclose(s.te_points[0, :, 1], -0.003 - 0.75 * s.chord * np.cos(phi), atol=1e-14)
    with pytest.raises(ValueError):
        rotor_blades(n_blades=1, n_chord=8, n_span=4, flap=np.zeros(3))


def test_wing_planform_area_and_wake_lattice_order():
    s = rectangular_wing(aspect_ratio=6.0, chord=1.0, n_chord=10, n_span=6)
    assert s.stations[0] == pytest.approx(-3.0) and s.stations[-1] == pytest.approx(3.0)
    w = flat_wake(s.te_points, direction=np.array([0.0, -1.0, 0.0]), row_length=0.5, n_rows=4)
    assert w.kutta_corners().shape == (6, 4, 3) and w.wake_corners().shape == (24, 4, 3)
    # wake normals point to the upper side, row r of strip j is behind row r-1
    wc = w.wake_corners()
    assert np.all(_area_vectors(wc)[:, 2] > 0)
    cy = wc.mean(axis=1)[:, 1].reshape(6, 4)
    assert np.all(np.diff(cy, axis=1) < 0)


def test_landgrebe_wake_contracts_descends_and_trails_behind():
    s = rotor_blades(collective=np.deg2rad(8.0), n_chord=8, n_span=5)
    ct, sig, dpsi = 0.005, 0.05, np.deg2rad(10.0)
    w = landgrebe_hover_wake(s.te_points, thrust_coefficient=ct, solidity=sig, dpsi=dpsi, n_revolutions=2)
    assert w.n_rows == 72
    tip = w.markers[0, :, -1]
    radius = np.hypot(tip[:, 0], tip[:, 1])
    ages = dpsi * np.arange(tip.shape[0])
    lam = 0.145 + 27 * ct
    np.testing.assert_allclose(radius / radius[0], 0.78 + 0.22 * np.exp(-lam * ages), rtol=1e-12)
    # first blade passage: slope k1 = -0.25 C_T / sigma; afterwards -sqrt(C_T)
    dz = np.diff(tip[:, 2]) / dpsi
    assert dz[5] == pytest.approx(-0.25 * ct / sig, rel=1e-9)
    assert dz[-1] == pytest.approx(-np.sqrt(ct), rel=1e-9)
    # marker of age psi sits at azimuth -psi (blade turns towards +y)
    az = np.unwrap(np.arctan2(tip[:, 1], tip[:, 0]))
    np.testing.assert_allclose(np.diff(az), -dpsi, atol=1e-12)


def test_landgrebe_far_wake_continues_the_laws_with_its_own_step():
    s = rotor_blades(collective=np.deg2rad(8.0), n_chord=8, n_span=5)
    ct, sig, dpsi, far_step = 0.005, 0.05, np.deg2rad(10.0), np.deg2rad(20.0)
    w = landgrebe_hover_wake(s.te_points, thrust_coefficient=ct, solidity=sig, dpsi=dpsi, n_revolutions=2,
                             far_revolutions=3, far_dpsi=far_step)
    assert w.n_rows == 72 and w.n_far_rows == 54
    np.testing.assert_array_equal(w.far_markers[:, 0], w.markers[:, -1])
    tip = w.far_markers[0, :, -1]
    ages = dpsi * 73 + far_step * np.arange(tip.shape[0])
    radius = np.hypot(tip[:, 0], tip[:, 1])
    r0 = np.hypot(*s.te_points[0, -1, :2])
    np.testing.assert_allclose(radius / r0, 0.78 + 0.22 * np.exp(-(0.145 + 27 * ct) * ages), rtol=1e-12)
    np.testing.assert_allclose(np.diff(tip[:, 2]) / far_step, -np.sqrt(ct), rtol=1e-9)
    # far panels: same orientation as the rows (normal to the upper side), strip-major, older = further behind
    fc = w.far_corners()
    assert fc.shape == (2 * 5 * 54, 4, 3) and np.all(_area_vectors(fc)[:, 2] > 0)
    np.testing.assert_allclose(fc.reshape(10, 54, 4, 3)[:, 0, 0], w.markers[:, -1, :-1].reshape(10, 3))


def test_kutta_fraction_shortens_the_kutta_panel_and_shifts_every_row_by_the_same_age():
    """wake.kutta_fraction f: markers at ages dpsi (0, f, 1 + f, ...), so the Kutta panel spans f dpsi and
    every wake row one step, (r + f .. r + 1 + f) dpsi; the far wake starts at the last dynamic marker.  The
    free-wake sweep integrates the same ages: with no induced velocity it gives back the rigid wake whose
    markers sit at azimuth -age, the first step f dpsi long."""
    from rotorcore.aero.wake import WakeGeometry, convect_markers, marker_ages

    s = rotor_blades(collective=np.deg2rad(8.0), n_chord=8, n_span=5)
    ct, sig, dpsi, f = 0.005, 0.05, np.deg2rad(10.0), 0.25
    w = landgrebe_hover_wake(s.te_points, thrust_coefficient=ct, solidity=sig, dpsi=dpsi, n_revolutions=2,
                             far_revolutions=1, kutta_fraction=f)
    plain = landgrebe_hover_wake(s.te_points, thrust_coefficient=ct, solidity=sig, dpsi=dpsi, n_revolutions=2)
    assert w.kutta_fraction == f and w.n_rows == plain.n_rows == 72
    np.testing.assert_allclose(w.ages, dpsi * np.r_[0.0, f + np.arange(73)], rtol=0, atol=1e-15)
    np.testing.assert_array_equal(plain.ages, dpsi * np.arange(74))
    np.testing.assert_array_equal(marker_ages(dpsi, 72), plain.ages)
    tip = w.markers[0, :, -1]
    az = np.unwrap(np.arctan2(tip[:, 1], tip[:, 0]))
    np.testing.assert_allclose(az - az[0], -w.ages, atol=1e-12)
    np.testing.assert_allclose(np.hypot(tip[:, 0], tip[:, 1]) / np.hypot(*tip[0, :2]),
                               0.78 + 0.22 * np.exp(-(0.145 + 27 * ct) * w.ages), rtol=1e-12)
    np.testing.assert_array_equal(w.far_markers[:, 0], w.markers[:, -1])
    # Kutta panel: f dpsi of arc at the tip; rows one dpsi
    kutta_arc = np.linalg.norm(w.kutta_corners().reshape(2, 5, 4, 3)[0, -1, 2] - w.markers[0, 0, -1])
    row_arc = np.linalg.norm(w.markers[0, 2, -1] - w.markers[0, 1, -1])
    assert kutta_arc / row_arc == pytest.approx(f, rel=0.02)
    # the relaxation sweep with zero induced velocity: markers back at azimuth -age (no z change, flat lines)
    flat = WakeGeometry(markers=np.repeat(s.te_points[:, None], 74, axis=1), dpsi=dpsi, kutta_fraction=f)
    swept = convect_markers(flat, np.zeros_like(flat.markers), relaxation=1.0)
    tip = swept.markers[0, :, -1]
    np.testing.assert_allclose(np.unwrap(np.arctan2(tip[:, 1], tip[:, 0])) - np.arctan2(tip[0, 1], tip[0, 0]),
                               -flat.ages, atol=1e-12)
    assert swept.kutta_fraction == f
    for bad in (0.0, 1.5, float("nan")):
        with pytest.raises(ValueError, match="kutta_fraction"):
            WakeGeometry(markers=flat.markers, dpsi=dpsi, kutta_fraction=bad)
