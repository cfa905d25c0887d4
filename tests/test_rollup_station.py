"""The fractional roll-up station of the prescribed wake (``wake.rollup_station=smooth``).

With whole trailed lines the roll-up station (argmax of mu_K + 1) jumps with the collective, and the wake and
every root on it jump too (Table-1 rotor, 28 x 10: first torsion root +0.038 per rev between 12 and 13 deg where
the station goes 8 -> 7, against -0.006 per deg either side).  ``smooth`` makes the station fractional and
self-consistent, and blends the lines next to it between the sheet and tip-vortex laws with weights that are
continuously differentiable in the station (``rotorcore.aero.wake.tip_law_weights``).
"""

import math

import numpy as np
import pytest

from rotorcore.aero import bem
from rotorcore.aero.panel_aero import PanelSettings, hover_wake, rigid_surface
from rotorcore.aero.wake import landgrebe_hover_wake, roll_up_lines, tip_law_weights
from rotorcore.params import RotorParameters

PARAMS = RotorParameters()


def test_whole_line_weights_are_the_indicator_and_refuse_a_fraction():
    assert tip_law_weights(6, 3).tolist() == [0, 0, 0, 1, 1, 1]
    assert tip_law_weights(6, None).tolist() == [0, 0, 0, 0, 0, 1]       # tip line only
    assert tip_law_weights(6, 3, blend=True).tolist() == [0, 0, 0.125, 0.875, 1, 1]
    with pytest.raises(ValueError, match="fractional"):
        tip_law_weights(6, 3.5)
    with pytest.raises(ValueError, match="first_tip_station"):
        tip_law_weights(6, 5.5, blend=True)


@pytest.mark.parametrize("s", [3.0, 3.5, 2.25])
def test_blended_weights_are_continuously_differentiable_in_the_station(s):
    """One-sided difference quotients agree at integers and half-integers (the linear ramp's kinks)."""
    h = 1e-6
    left = (tip_law_weights(8, s, blend=True) - tip_law_weights(8, s - h, blend=True)) / h
    right = (tip_law_weights(8, s + h, blend=True) - tip_law_weights(8, s, blend=True)) / h
    np.testing.assert_allclose(left, right, atol=1e-5)
    assert np.all(np.diff(tip_law_weights(8, s, blend=True)) >= 0.0)          # monotone outwards
    linear = lambda x: np.clip(np.arange(8) - x + 1.0, 0.0, 1.0)               # noqa: E731
    kink = (linear(3.0 + h) - linear(3.0)) / h - (linear(3.0) - linear(3.0 - h)) / h
    assert np.abs(kink).max() > 0.5                                           # what the averaging removes


def test_circulation_peak_station_finds_a_parabola_vertex_between_strip_centres():
    surface = rigid_surface(PARAMS, PanelSettings(n_chord=8, n_span=8), math.radians(8.0))
    x = np.asarray(surface.stations)
    centres = 0.5 * (x[:-1] + x[1:])
    i = 5
    for frac in (0.0, 0.3, 0.7):
        r0 = centres[i] + frac * (centres[i + 1] - centres[i])
        mu = 1.0 - (centres - r0) ** 2                      # a cubic spline reproduces it exactly
        station = bem.circulation_peak_station(surface, np.tile(mu, 2))
        assert station == pytest.approx(i + 1 + frac, abs=1e-9)
    assert bem.circulation_peak_station(surface, np.tile(1.0 - (centres - centres[i]) ** 2, 2)) \
        == pytest.approx(int(np.argmax(1.0 - (centres - centres[i]) ** 2)) + 1)


def test_blended_wake_moves_continuously_differentiably_with_the_station():
    surface = rigid_surface(PARAMS, PanelSettings(n_chord=8, n_span=6), math.radians(8.0))

    def markers(s):
        return landgrebe_hover_wake(surface.te_points, thrust_coefficient=0.004, solidity=PARAMS.solidity,
                                    dpsi=math.radians(15.0), n_revolutions=1.0, first_tip_station=s,
                                    rollup_age=math.radians(15.0), blend=True).markers

    h = 1e-5
    left, right = (markers(4.0) - markers(4.0 - h)) / h, (markers(4.0 + h) - markers(4.0)) / h
    assert np.abs(left).max() > 1e-3                                          # it moves ...
    np.testing.assert_allclose(left, right, atol=1e-3 * np.abs(left).max())   # ... without a kink
    whole = landgrebe_hover_wake(surface.te_points, thrust_coefficient=0.004, solidity=PARAMS.solidity,
                                 dpsi=math.radians(15.0), n_revolutions=1.0, first_tip_station=4,
                                 rollup_age=math.radians(15.0)).markers
    assert not np.allclose(whole, markers(4.0))                               # blending differs at integers


def test_free_wake_roll_up_is_continuous_in_a_fractional_first_line():
    rng = np.random.default_rng(3)
    surface = rigid_surface(PARAMS, PanelSettings(n_chord=8, n_span=6), math.radians(8.0))
    wake = landgrebe_hover_wake(surface.te_points, thrust_coefficient=0.004, solidity=PARAMS.solidity,
                                dpsi=math.radians(15.0), n_revolutions=1.0)
    trailed = rng.uniform(0.5, 1.5, 7)
    whole = roll_up_lines(wake, trailed, 4, 0.2).markers
    assert np.array_equal(whole, roll_up_lines(wake, trailed, 4.0, 0.2, blend=False).markers)
    near = [roll_up_lines(wake, trailed, 4.0 + d, 0.2, blend=True).markers for d in (-1e-6, 0.0, 1e-6)]
    assert np.abs(near[2] - near[0]).max() < 1e-5
    assert not np.array_equal(whole, near[1])


@pytest.fixture(scope="module")
def coarse_smooth():
    settings = PanelSettings(n_chord=12, n_span=8, dpsi=math.radians(10.0), min_wake_thrust=2.5e-4,
                             rollup_station="smooth")
    return settings, hover_wake(PARAMS, settings, math.radians(10.0))


def test_smooth_station_is_self_consistent_and_the_wake_meets_its_thrust(coarse_smooth):
    settings, h = coarse_smooth
    assert h.converged and h.rollup_station is not None
    assert h.rollup_station != round(h.rollup_station)                      # fractional (6.36 here)
    surface = rigid_surface(PARAMS, settings, math.radians(10.0))
    assert bem.circulation_peak_station(surface, h.solution.mu_kutta) == pytest.approx(h.rollup_station,
                                                                                        abs=2e-3)
    assert h.thrust_coefficient == pytest.approx(h.wake_thrust_coefficient, rel=1e-3)
    # rebuilding the wake at the reported station and C_T gives the same markers (independent path)
    w = landgrebe_hover_wake(surface.te_points, thrust_coefficient=h.wake_thrust_coefficient,
                             solidity=PARAMS.solidity, dpsi=settings.dpsi, n_revolutions=settings.n_revolutions,
                             first_tip_station=h.rollup_station, far_revolutions=settings.far_revolutions,
                             blend=True)
    from rotorcore.aero.wake import keep_clear_of_blades
    w = keep_clear_of_blades(w, surface, 0.15 * surface.chord)
    np.testing.assert_allclose(w.markers, h.model.wake.markers, atol=1e-12)


def test_integer_default_is_unchanged_and_unknown_mode_is_refused():
    settings = PanelSettings(n_chord=12, n_span=8, dpsi=math.radians(10.0), min_wake_thrust=2.5e-4)
    assert settings.rollup_station == "integer"
    h = hover_wake(PARAMS, settings, math.radians(10.0))
    assert h.rollup_station == round(h.rollup_station)
    surface = rigid_surface(PARAMS, settings, 0.1)
    with pytest.raises(ValueError, match="station must be one of integer, smooth"):
        bem.hover_prescribed_wake(surface, solidity=PARAMS.solidity, station="fractional")
