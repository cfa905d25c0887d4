"""Audit tests (mutation audit of rotorcore.aero.geometry): the strip frames (quarter-chord point, chordwise and
normal unit vectors) of a twisted, deflected blade against its own panel corners, the upper/lower surface flags,
and the even n_chord check."""

import numpy as np
import pytest

from rotorcore.aero.geometry import rectangular_wing, rotor_blades


def _strip_mid_section(s, blade=0):
    """Leading- and trailing-edge points (n_span, 3) of the section halfway across each strip, from the corners:
    panel (j, i) has corners grid[j, i], grid[j, i+1], grid[j+1, i+1], grid[j+1, i]; i = 0 starts at the lower
    trailing edge and node n_chord / 2 is the leading edge."""
    idx = s.surface_index(blade)                                  # (n_span, n_chord)
    c = s.corners[idx]                                            # (n_span, n_chord, 4, 3)
    half = s.n_chord // 2
    te = 0.5 * (c[:, 0, 0] + c[:, 0, 3])
    le = 0.5 * (c[:, half - 1, 1] + c[:, half - 1, 2])
    return le, te


def test_strip_frames_of_a_twisted_deflected_blade_follow_its_mid_strip_chord_line():
    """quarter_chord is a quarter of the way from the leading to the trailing edge of the strip's mid section,
    section_chordwise is the unit vector along that chord line, section_normal is perpendicular to it and to
    the span axis (chordwise x span), for every blade of a coned, twisted, bent rotor."""
    s = rotor_blades(n_blades=3, chord=0.08, collective=np.deg2rad(6.0), precone=np.deg2rad(3.0), n_chord=12,
                     n_span=5, twist=lambda x: np.deg2rad(-10.0) * x, lead=lambda x: 0.01 * x,
                     flap=lambda x: 0.03 * x**2)
    for k in range(s.n_blades):
        le, te = _strip_mid_section(s, k)
        chord_vec = te - le
        np.testing.assert_allclose(s.quarter_chord[k], le + 0.25 * chord_vec, atol=1e-12)
        np.testing.assert_allclose(s.section_chordwise[k], chord_vec / np.linalg.norm(chord_vec, axis=1)[:, None],
                                   atol=1e-9)
        np.testing.assert_allclose(s.section_normal[k], np.cross(s.section_chordwise[k], s.span_axis[k]),
                                   atol=1e-9)
        np.testing.assert_allclose(np.linalg.norm(s.section_normal[k], axis=1), 1.0, atol=1e-12)


def test_upper_flags_mark_the_panels_above_the_chord_line():
    for s in (rotor_blades(n_blades=2, n_chord=12, n_span=3), rectangular_wing(n_chord=10, n_span=4)):
        surface = np.flatnonzero(s.strip >= 0)
        z = s.corners[surface].mean(axis=1)[:, 2]                 # zero pitch: the chord line is z = 0
        np.testing.assert_array_equal(s.is_upper[surface], z > 0)
        assert not s.is_upper[s.strip < 0].any()


@pytest.mark.parametrize("n_chord", [9, 2, 3])
def test_odd_or_too_few_chordwise_panels_are_refused(n_chord):
    with pytest.raises(ValueError, match="n_chord"):
        rotor_blades(n_chord=n_chord, n_span=3)
