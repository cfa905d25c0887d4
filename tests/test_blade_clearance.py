"""The hover wake's blade clearance (PanelSettings.blade_clearance, config wake.blade_clearance): the distance in
chords the wake markers are kept from the blade chord surfaces (rotorcore.aero.wake.keep_clear_of_blades), in
the roll-up prescribed wake and after every free-wake sweep."""

import math

import numpy as np
import pytest

from rotorcore.aero import bem, panel_aero
from rotorcore.aero.panel_aero import PanelSettings
from rotorcore.aero.wake import keep_clear_of_blades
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
