"""Stopping rules of the free-wake relaxation (rotorcore.aero.bem.free_wake_settled, PanelSettings.free_wake_stop).

"step" (the default) stops when each of 3 consecutive sweeps changes C_T by less than 0.5 %; "window" when C_T
spans less than 0.5 % over them.  The difference is a slow drift: on the Caradonna-Tung rotor at 3 deg the
relaxation rose 0.45-0.49 % per sweep for many sweeps and "step" stopped on it (docs/VALIDATION.md, the free wake's
stopping rule).
"""

import math

import numpy as np
import pytest

from rotorcore.aero import bem, panel_aero
from rotorcore.aero.panel_aero import PanelSettings
from rotorcore.params import RotorParameters


def test_a_slow_drift_meets_the_step_rule_but_not_the_window_rule():
    drift = 4.7e-3 * 1.0047 ** np.arange(10)                      # +0.47 % per sweep, 1.4 % over 3 sweeps
    assert bem.free_wake_settled(drift, 5e-3, 3, "step")
    assert not bem.free_wake_settled(drift, 5e-3, 3, "window")
    # a turning point: small changes that also stay within the window
    turning = 4.7e-3 * np.array([0.97, 1.0, 1.002, 1.003, 1.002])
    assert bem.free_wake_settled(turning, 5e-3, 3, "step") and bem.free_wake_settled(turning, 5e-3, 3, "window")
    # only the last 3 sweeps count: an early jump does not matter, a late one does
    assert bem.free_wake_settled(np.r_[1.0, 2.0, turning], 5e-3, 3, "window")
    late = turning.copy()
    late[-1] *= 1.01                                             # +0.9 % in the last sweep
    assert not bem.free_wake_settled(late, 5e-3, 3, "step") and not bem.free_wake_settled(late, 5e-3, 3, "window")
    # fewer than sweeps + 1 values: never settled; all zeros (an unloaded rotor): settled
    assert not bem.free_wake_settled(turning[:3], 5e-3, 3, "step")
    assert not bem.free_wake_settled(turning[:3], 5e-3, 3, "window")
    assert bem.free_wake_settled(np.zeros(4), 5e-3, 3, "window") and bem.free_wake_settled(np.zeros(4), 5e-3, 3, "step")
    # negative thrust (negative collective) is judged on |C_T|
    assert bem.free_wake_settled(-turning, 5e-3, 3, "window") and not bem.free_wake_settled(-drift, 5e-3, 3, "window")
    with pytest.raises(ValueError, match="rule"):
        bem.free_wake_settled(turning, 5e-3, 3, "mean")


def test_window_spread_is_what_the_window_rule_compares():
    """bem.free_wake_window_spread (thrust.csv's wake_window_change) against the rule's decision: settled exactly
    when the spread is below the tolerance, on histories both sides of it."""
    rng = np.random.default_rng(11)
    for _ in range(500):
        h = 2e-3 * (1.0 + rng.uniform(-5e-3, 5e-3, size=6).cumsum())
        assert bem.free_wake_settled(h, 5e-3, 3, "window") == (bem.free_wake_window_spread(h, 3) < 5e-3)
    assert bem.free_wake_window_spread([1.0, 1.01, 0.99, 1.0], 3) == pytest.approx(0.02 / 0.99)
    assert math.isnan(bem.free_wake_window_spread([1.0, 1.0, 1.0], 3))
    assert math.isnan(bem.free_wake_window_spread([0.0, 1.0, 1.0, 1.0], 3))


def test_the_window_rule_implies_the_step_rule():
    """Random histories near the threshold: every window-settled one is step-settled (the window's bound uses
    the smallest |C_T|, so each change, at most the spread, is below tolerance times its own |C_T|)."""
    rng = np.random.default_rng(7)
    n_window = 0
    for _ in range(4000):
        h = 1e-3 * (1.0 + rng.uniform(-4e-3, 4e-3, size=4).cumsum() * rng.choice([0.3, 1.0]))
        if bem.free_wake_settled(h, 5e-3, 3, "window"):
            n_window += 1
            assert bem.free_wake_settled(h, 5e-3, 3, "step"), h
    assert 200 < n_window < 3800                      # both outcomes occur: the check above is not vacuous


def test_panel_settings_pass_the_stop_rule_to_the_free_wake(monkeypatch):
    """PanelSettings.free_wake_stop (config wake.free_wake_stop) reaches bem.hover_free_wake; unknown rules are
    refused when the settings are built."""
    seen = {}

    def fake_free_wake(surface, **kw):
        seen.update(kw)
        return "free wake"

    monkeypatch.setattr(bem, "hover_free_wake", fake_free_wake)
    params = RotorParameters()
    for rule in ("step", "window"):
        settings = PanelSettings(n_chord=8, n_span=4, wake_model="free", free_wake_stop=rule)
        assert panel_aero.hover_wake(params, settings, math.radians(8.0)) == "free wake"
        assert seen["stop_rule"] == rule
    assert PanelSettings().free_wake_stop == "step"
    with pytest.raises(ValueError, match="free_wake_stop"):
        PanelSettings(free_wake_stop="mean")


def test_hover_free_wake_refuses_an_unknown_stop_rule():
    from rotorcore.aero.geometry import rotor_blades

    s = rotor_blades(n_blades=2, chord=np.pi / 40, root_cutout=0.1, collective=np.deg2rad(8.0), n_chord=8, n_span=4)
    with pytest.raises(ValueError, match="stop_rule"):
        bem.hover_free_wake(s, solidity=0.05, stop_rule="mean", max_iterations=1)
