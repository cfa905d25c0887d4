"""The hover wake's blade clearance (PanelSettings.blade_clearance, config wake.blade_clearance): the distance in
chords the wake markers are kept from the blade chord surfaces (rotorcore.aero.wake.keep_clear_of_blades), in
the roll-up prescribed wake and after every free-wake sweep."""

import math

import numpy as np
import pytest

from rotorcore.aero import bem, geometry, panel_aero
from rotorcore.aero.panel_aero import PanelSettings
from rotorcore.aero.wake import keep_clear_of_blades, landgrebe_hover_wake
from rotorcore.params import RotorParameters


def test_the_setting_reaches_both_hover_wakes(monkeypatch):
    """blade_clearance is what bem.hover_free_wake and the roll-up bem.hover_prescribed_wake get; the plain
    Landgrebe wake (no roll-up) takes none; 0.15 c is the default and impossible values are refused."""
    seen = {}

    def fake(name):
        def wake(surface, **kw):
            seen[name] = kw
            return name
        return wake

    monkeypatch.setattr(bem, "hover_free_wake", fake("free"))
    monkeypatch.setattr(bem, "hover_prescribed_wake", fake("prescribed"))
    params, pitch = RotorParameters(), math.radians(8.0)
    for model in ("free", "prescribed"):
        settings = PanelSettings(n_chord=8, n_span=4, wake_model=model, blade_clearance=0.3)
        assert panel_aero.hover_wake(params, settings, pitch) == model
        assert seen[model]["clearance"] == 0.3
    plain = PanelSettings(n_chord=8, n_span=4, wake_model="prescribed", prescribed_rollup=False)
    panel_aero.hover_wake(params, plain, pitch)
    assert "clearance" not in seen["prescribed"]
    assert PanelSettings().blade_clearance == 0.15
    for bad in (0.0, -0.1, 1.5, math.nan):
        with pytest.raises(ValueError, match="blade_clearance"):
            PanelSettings(blade_clearance=bad)


@pytest.mark.parametrize("clearance", [0.15, 0.4])
def test_the_prescribed_wake_keeps_its_markers_that_far_from_the_blades(clearance):
    """On a coarse two-bladed rotor the built wake is already clear by its own distance (clearing it again moves
    nothing), and not by twice that (clearing it again moves markers)."""
    params = RotorParameters()
    settings = PanelSettings(n_chord=8, n_span=4, dpsi=math.radians(15.0), n_revolutions=1.0, far_revolutions=2.0,
                             wake_model="prescribed", blade_clearance=clearance)
    hover = panel_aero.hover_wake(params, settings, math.radians(2.0))
    surface = panel_aero.rigid_surface(params, settings, math.radians(2.0))
    wake = hover.model.wake
    again = keep_clear_of_blades(wake, surface, clearance * surface.chord)
    assert np.max(np.abs(again.markers - wake.markers)) < 1e-12
    wider = keep_clear_of_blades(wake, surface, 2.0 * clearance * surface.chord)
    assert np.max(np.abs(wider.markers - wake.markers)) > 0.1 * clearance * surface.chord


def test_a_blades_own_near_wake_is_not_lifted_but_other_wakes_are():
    """At a fine step the third marker of a line lies just behind its own trailing edge (2 deg old: 0.14 c at 0.4 R).
    The safeguard leaves a blade's own markers younger than half a revolution alone; the same point is cleared
    when it is another blade's marker, or the blade's own marker a revolution old."""
    surface = geometry.rotor_blades(n_blades=2, chord=0.1, root_cutout=0.2, n_chord=8, n_span=6,
                                    collective=math.radians(8.0))
    dpsi = math.radians(1.0)
    wake = landgrebe_hover_wake(surface.te_points, thrust_coefficient=0.005, solidity=0.06, dpsi=dpsi,
                                n_revolutions=1.5)
    c, clearance, j = surface.chord, 0.15 * surface.chord, 2
    qc, along, up = surface.quarter_chord[0, j], surface.section_chordwise[0, j], surface.section_normal[0, j]
    behind_te = qc + 0.85 * c * along + 0.02 * c * up                  # 0.1 c behind blade 0's trailing edge
    on_chord = qc + 0.25 * c * along + 0.02 * c * up                   # over blade 0's mid-chord
    old = int(round(1.25 * 2 * math.pi / dpsi))                        # a marker 1.25 rev old
    cases = {(0, 2, j): behind_te, (1, 2, j): behind_te, (0, old, j): on_chord, (1, old, j): on_chord}
    m = wake.markers.copy()
    for (k, a, line), point in cases.items():
        m[k, a, line] = point
    cleared = keep_clear_of_blades(wake.with_markers(m), surface, clearance).markers
    height = {key: float((cleared[key] - qc) @ up) for key in cases}
    assert np.array_equal(cleared[0, 2, j], behind_te), "blade 0's own near wake was moved"
    for key in [(1, 2, j), (0, old, j), (1, old, j)]:
        assert height[key] == pytest.approx(clearance, rel=1e-9), key
    # the own-age limit is a parameter: with own_age = 0 the old index rule comes back
    index_rule = keep_clear_of_blades(wake.with_markers(m), surface, clearance, own_age=0.0).markers
    assert float((index_rule[0, 2, j] - qc) @ up) == pytest.approx(clearance, rel=1e-9)


def test_on_a_fine_step_the_prescribed_wake_keeps_clear_only_where_a_wake_meets_the_next_blade():
    """End to end on a fine step (8 x 4 panels, 0.625 deg, 1-revolution wake, 0 deg collective on the C_T
    floor, so the wake geometry does not depend on the clearance through C_T): with 0.15 c and with 0.001 c
    every marker younger than 0.9 pi (short of the other blade, half a revolution on) is the same, the blade's
    own near wake included, while the clearance does move the tip markers that pass under the other blade."""
    import dataclasses

    settings = PanelSettings(n_chord=8, n_span=4, dpsi=math.radians(0.625), n_revolutions=1.0,
                             min_wake_thrust=2.5e-4)
    kept = panel_aero.hover_wake(RotorParameters(), settings, 0.0)
    close = panel_aero.hover_wake(RotorParameters(), dataclasses.replace(settings, blade_clearance=0.001), 0.0)
    assert kept.wake_thrust_coefficient == close.wake_thrust_coefficient == 2.5e-4
    ages = kept.model.wake.ages
    young = ages < 0.9 * math.pi
    moved = np.abs(kept.model.wake.markers - close.model.wake.markers).max(axis=(0, 2, 3))
    np.testing.assert_array_equal(moved[young], 0.0)
    assert moved[~young].max() > 0.05 * kept.model.surface.chord
