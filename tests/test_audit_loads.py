"""Audit tests of rotorcore.aero.loads: documented conventions the rest of the suite does not pin down
(cap panels carry no pressure, Prandtl-Glauert refuses sonic sections, the quarter-chord moment's lever arm and
sign, nose-up positive, and its c^2 normalisation)."""

import numpy as np
import pytest

from rotorcore.aero import loads
from rotorcore.aero.bem import oriented
from rotorcore.aero.geometry import rectangular_wing, rotor_blades
from rotorcore.aero.kernels import panel_set


def test_cap_panels_carry_no_pressure():
    """surface_pressure: 'zero on cap panels' whatever mu and V_b; the strip panels do carry pressure."""
    s = rotor_blades(n_blades=2, n_chord=8, n_span=4, collective=np.deg2rad(8.0))
    pan = panel_set(oriented(s.corners))   # the outward normals, as the BEM builds them
    assert s.n_cap > 0
    rng = np.random.default_rng(0)
    mu = rng.standard_normal(s.n_panels)
    vb = -np.cross([0.0, 0.0, 1.0], pan.centroids)             # rotating-frame kinematic velocity, Omega = z
    p = loads.surface_pressure(s, pan.centroids, pan.normals, mu, vb, dmu_dt=rng.standard_normal(s.n_panels))
    caps = s.strip < 0
    assert np.all(p[caps] == 0.0)
    assert np.all(np.abs(p[~caps]) > 0.0)


def test_prandtl_glauert_rejects_sonic_sections_and_scales_subsonic_ones():
    s = rotor_blades(n_blades=1, n_chord=8, n_span=4)
    p = np.ones(s.n_panels)
    with pytest.raises(ValueError, match="subsonic"):
        loads.prandtl_glauert(p, s, 1.2, s.strip_mid[None, :])     # outboard strips above Mach 1
    mach = 0.6
    out = loads.prandtl_glauert(p, s, mach, s.strip_mid[None, :])
    on = s.strip >= 0
    expect = 1.0 / np.sqrt(1.0 - (mach * s.strip_mid[s.strip[on]]) ** 2)
    np.testing.assert_allclose(out[on], expect, rtol=1e-14)
    assert np.all(out[~on] == 1.0)


@pytest.mark.parametrize("chord_fraction", [0.05, 0.6, 0.9])
def test_quarter_chord_moment_is_the_lever_arm_of_a_point_load(chord_fraction):
    """One loaded lower-surface panel near x/c = xf pushes the section up (c_n > 0) with a moment about the
    quarter chord c_m = c_n (1/4 - xf) (nose-up positive: a load ahead of c/4 pitches the nose up), to within
    the panel's finite size and the thickness lever arm of its small chordwise force component."""
    chord = 0.5                                              # != 1 so that the c^2 normalisation of c_m shows
    s = rectangular_wing(aspect_ratio=4.0, chord=chord, n_chord=40, n_span=4, alpha=0.0,
                         thickness_ratio=0.02)             # thin: the panel force is nearly along the normal
    pan = panel_set(oriented(s.corners))   # the outward normals, as the BEM builds them
    j = 1
    idx = s.surface_index(0)[j]
    lower = idx[~s.is_upper[idx]]
    k = lower[np.argmin(np.abs(s.chord_fraction[lower] - chord_fraction))]
    xf = s.chord_fraction[k]
    p = np.zeros(s.n_panels)
    p[k] = 1.0
    sec = loads.section_loads(s, pan.centroids, pan.areas, pan.normals, p, 1.0)
    cn, cm = sec.normal_force[0, j], sec.moment_c4[0, j]
    # c_n from the definition: vertical force / (1/2 V^2 c dx)
    expect_cn = -pan.areas[k] * pan.normals[k, 2] / (0.5 * chord * s.strip_width[j])
    assert cn > 0.0
    assert cn == pytest.approx(expect_cn, rel=1e-12)
    assert cm == pytest.approx(cn * (0.25 - xf), rel=0.02)
