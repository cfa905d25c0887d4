"""The prescribed wake's floor on its geometry's C_T (``min_wake_thrust``), which lets the 3-D chain run near
zero collective.

Without it the fixed-point wake of a rotor near zero thrust lies in the rotor plane, the next blade runs through
the returning sheet, and the wake-only system has multipliers outside the unit circle that no last-row decay
removes (``rotorcore.mrom.stabilise_last_row`` refuses it).  Coarse Table-1 rotor (12 x 6 panels, 10 deg step):
max |z| 1.041 at 0 deg and 1.019 at 0.5 deg without the floor; with 2.5e-4 only the accumulated last-row
multipliers (real, near 1) remain above 0.999, and the decay search brings them inside.
"""

import math

import numpy as np
import pytest

from rotorcore.aero import bem
from rotorcore.aero.panel_aero import PanelSettings, dynamic_system, hover_wake, rigid_surface
from rotorcore.aero.wake import keep_clear_of_blades, landgrebe_hover_wake
from rotorcore.mrom import wake_only_system
from rotorcore.params import RotorParameters

PARAMS = RotorParameters()                     # Table 1: two blades, c / R = pi / 40, sigma = 0.05
FLOOR = 2.5e-4                                 # the pipeline's default (conf/wake/*.yaml)


def coarse(floor: float) -> PanelSettings:
    return PanelSettings(n_chord=12, n_span=6, dpsi=math.radians(10.0), min_wake_thrust=floor)


def max_multiplier(system) -> float:
    return float(np.max(np.abs(np.linalg.eigvals(wake_only_system(system).transition_dense))))


@pytest.mark.parametrize("pitch_deg", [0.0, 0.5])
def test_floor_makes_the_near_zero_thrust_wake_stable(pitch_deg):
    plain = hover_wake(PARAMS, coarse(0.0), math.radians(pitch_deg))
    assert max_multiplier(plain.model.system) > 1.01          # the in-plane wake: unstable ...
    with pytest.raises(ValueError, match="rotor plane"):       # ... for another reason than the last row
        dynamic_system(plain.model.system, coarse(0.0))

    settings = coarse(FLOOR)
    floored = hover_wake(PARAMS, settings, math.radians(pitch_deg))
    assert floored.wake_thrust_coefficient == FLOOR
    assert floored.converged
    stable = dynamic_system(floored.model.system, settings)
    assert max_multiplier(stable) <= 1.0 - settings.last_row_margin + 1e-9


def test_floored_wake_is_the_landgrebe_wake_at_the_floor():
    """At 0.5 deg the fixed point's wake C_T is below the floor: the returned solution is the panel solution on
    the wake rebuilt at the floor (same roll-up station), checked by an independent rebuild."""
    settings = coarse(FLOOR)
    pitch = math.radians(0.5)
    h = hover_wake(PARAMS, settings, pitch)
    fixed = hover_wake(PARAMS, coarse(0.0), pitch)
    assert fixed.wake_thrust_coefficient < FLOOR
    surf = rigid_surface(PARAMS, settings, pitch)
    w = landgrebe_hover_wake(surf.te_points, thrust_coefficient=FLOOR, solidity=PARAMS.solidity,
                             dpsi=settings.dpsi, n_revolutions=settings.n_revolutions,
                             first_tip_station=h.rollup_station, far_revolutions=settings.far_revolutions)
    again = bem._steady_hover_on(surf, keep_clear_of_blades(w, surf, 0.15 * surf.chord), settings.last_row_factor)
    assert again[5] == pytest.approx(h.thrust_coefficient, rel=1e-10)
    assert h.thrust_coefficient > 0.0


def test_floor_leaves_a_loaded_rotor_alone():
    """At 3 deg the fixed point's wake C_T is above the floor: the same solution with and without it."""
    pitch = math.radians(3.0)
    plain = hover_wake(PARAMS, coarse(0.0), pitch)
    floored = hover_wake(PARAMS, coarse(FLOOR), pitch)
    assert plain.wake_thrust_coefficient > FLOOR
    assert floored.wake_thrust_coefficient == plain.wake_thrust_coefficient
    assert floored.thrust_coefficient == plain.thrust_coefficient
    np.testing.assert_array_equal(floored.model.wake.markers, plain.model.wake.markers)


def test_coned_blade_kinematics_are_the_flat_blade_plus_a_spin_about_its_span_axis():
    """Why a coned rotor lifts at zero collective (docs/VALIDATION.md, bem.hover_prescribed_wake): in the blade's own axes the
    rotation Omega z of a blade coned by beta is Omega cos(beta) about the flat blade's normal axis plus
    Omega sin(beta) about its span axis, a steady pitch rate (nose up: the leading edge rises).  So the source
    strengths sigma = n . V_b of the coned blades equal cos(beta) sigma_flat + sin(beta) n . (e_span x r) of the
    flat ones, exactly (every blade, each about its own span axis)."""
    from rotorcore.aero.geometry import rotor_blades
    from rotorcore.aero.kernels import panel_set

    beta = math.radians(2.0)
    kw = dict(n_blades=3, n_chord=8, n_span=4, collective=0.0)
    flat, coned = rotor_blades(**kw), rotor_blades(precone=beta, **kw)
    pf, pc = panel_set(bem.oriented(flat.corners)), panel_set(bem.oriented(coned.corners))
    sigma_flat = bem.source_strength(pf, bem.rotor_surface_velocity(pf.centroids))
    sigma_coned = bem.source_strength(pc, bem.rotor_surface_velocity(pc.centroids))
    spin = np.cross(flat.span_axis[flat.blade], pf.centroids)    # e_span x r, each blade about its own axis
    predicted = math.cos(beta) * sigma_flat + math.sin(beta) * np.einsum("ij,ij->i", pf.normals, spin)
    assert np.abs(sigma_coned - predicted).max() < 1e-14                 # every panel, caps included
    assert np.abs(sigma_coned - sigma_flat).max() > 1e-3                 # the precone does change them
    leading = (flat.strip >= 0) & (flat.chord_fraction < 0.2)            # ahead of the quarter-chord axis
    assert np.all(spin[leading, 2] > 0)                                  # the spin lifts the leading edge


def test_coned_rotor_at_zero_collective_is_consistent_on_the_floored_wake():
    """A preconed blade spins about its span axis at Omega sin(precone) in the inertial frame: at zero collective
    that pitch rate gives it a small thrust, odd and linear in the precone (Caradonna-Tung, 0.5 deg, 28 x 10:
    C_T 2.0e-5).  On a wake floored above it the geometry is consistent (C_w = max(C_T, floor)), so the solution
    counts as converged, as the floored branch at a small positive collective does; the study used to warn.
    The wake below the rotor adds a part even in the precone (C_T = a beta + b beta^2; here b / a = -0.01 per
    deg), so the odd part is checked for linearity."""
    settings = coarse(FLOOR)
    ct = {}
    for beta in (-1.0, -0.5, 0.5, 1.0):
        h = hover_wake(PARAMS, settings, 0.0, precone=math.radians(beta))
        assert h.wake_thrust_coefficient == FLOOR
        assert h.converged
        ct[beta] = h.thrust_coefficient
    odd = {b: 0.5 * (ct[b] - ct[-b]) for b in (0.5, 1.0)}
    even = {b: 0.5 * (ct[b] + ct[-b]) for b in (0.5, 1.0)}
    assert 1e-7 < ct[0.5] < FLOOR
    assert odd[1.0] == pytest.approx(2.0 * odd[0.5], rel=0.01)
    assert abs(even[0.5]) < 0.02 * odd[0.5]
    flat = hover_wake(PARAMS, settings, 0.0)
    assert abs(flat.thrust_coefficient) < 1e-12 and flat.converged


@pytest.mark.parametrize("bad", [-1e-4, 0.1, float("nan")])
def test_floor_out_of_range_is_refused(bad):
    with pytest.raises(ValueError, match="min_wake_thrust"):
        PanelSettings(min_wake_thrust=bad)
    surf = rigid_surface(PARAMS, coarse(0.0), 0.0)
    with pytest.raises(ValueError, match="min_wake_thrust"):
        bem.hover_prescribed_wake(surf, solidity=PARAMS.solidity, min_wake_thrust=bad)


def test_unloaded_blade_chordwise_force_vanishes_with_chordwise_refinement():
    """At 0 deg potential flow puts no chordwise force on the symmetric blade; the pressure integration of the
    panel solution does, forward (c_c < 0), and it must vanish under chordwise refinement.  This force is why
    the 3-D lag damping is 14 % below 2-D at 0-1 deg with the default 28 chordwise panels (c_c about -0.0017
    there, -0.00025 at 56; docs/VALIDATION.md).  Coarse spanwise grid (6 strips, 10 deg step), strips 1-5 (the tip strip
    carries a real tip-flow force): |c_c| = 0.014 / 0.0029 / 0.0003 at 12 / 24 / 48 panels."""
    from rotorcore.aero import loads

    mid = []
    for n_chord in (12, 24, 48):
        settings = PanelSettings(n_chord=n_chord, n_span=6, dpsi=math.radians(10.0), min_wake_thrust=FLOOR)
        h = hover_wake(PARAMS, settings, 0.0)
        m = h.model
        radius = 0.5 * (m.surface.stations[1:] + m.surface.stations[:-1])
        sec = loads.section_loads(m.surface, m.panels.centroids, m.panels.areas, m.panels.normals, h.pressure,
                                  radius)
        np.testing.assert_allclose(sec.normal_force, 0.0, atol=1e-8)         # no lift at zero pitch (round-off)
        mid.append(np.abs(sec.chord_force[0, :-1]).max())
    assert mid[0] / mid[1] > 4.0 and mid[1] / mid[2] > 4.0, mid
    assert mid[2] < 1e-3, mid
