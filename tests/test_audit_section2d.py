"""Audit tests (mutation audit of rotorcore.aero.section2d): the upper-surface flags of the Hess-Smith
solution, the even-panel check of the NACA contour, and the extrapolated Morino Kutta condition being a
different (better) condition than the centroid one."""

import numpy as np
import pytest

from rotorcore.aero import section2d


@pytest.mark.parametrize("n_panels", [40, 200])
def test_upper_flags_are_the_panels_above_the_chord_line(n_panels):
    sol = section2d.naca00_section(np.deg2rad(4.0), n_panels=n_panels)
    np.testing.assert_array_equal(sol.upper, sol.y > 0)
    assert sol.upper.sum() == n_panels // 2


@pytest.mark.parametrize("n_panels", [9, 41])
def test_odd_panel_counts_are_refused(n_panels):
    with pytest.raises(ValueError, match="n_panels"):
        section2d.naca00_contour(n_panels)


def test_extrapolated_kutta_is_closer_to_hess_smith_than_the_centroid_difference():
    """The centroid condition takes mu half a panel before the edge; extrapolating each surface's mu to the
    edge removes part of that offset (tests/test_section2d.py: -4.6 % vs -3.7 % at 28 panels)."""
    alpha = np.deg2rad(5.0)
    reference = section2d.solve_section(*section2d.naca00_contour(800), alpha).lift
    for n in (28, 56):
        contour = section2d.naca00_contour(n)
        centroid = section2d.morino_lift(*contour, alpha, "centroid") / reference - 1.0
        extrapolated = section2d.morino_lift(*contour, alpha, "extrapolated") / reference - 1.0
        assert abs(extrapolated) < abs(centroid) - 0.1 * abs(centroid), (n, centroid, extrapolated)
