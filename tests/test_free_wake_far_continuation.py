"""The free-wake sweep's rigid continuation of old markers (``rotorcore.aero.wake.convect_markers``,
``free_ages``): a marker older than the last free age takes that marker's velocity rotated by the age between
them.  For a helical wake of constant radius in an axisymmetric, height-independent velocity field that is
exact, so the sweep with the continuation equals the sweep with the field evaluated at every marker.  The
``free_ages == 1`` branch measures that age from the trailing edge (age 0), where the first interval is only
``kutta_fraction`` steps long."""

import numpy as np
import pytest

from rotorcore.aero.wake import WakeGeometry, _rotate_z, convect_markers, marker_ages

DPSI = np.deg2rad(10.0)
N_ROWS = 20


def helical_wake(kutta_fraction: float) -> WakeGeometry:
    """Two blades, 4 trailed lines each, every line at constant radius, at azimuth -age and descending
    linearly with age."""
    ages = marker_ages(DPSI, N_ROWS, kutta_fraction)
    radii = np.linspace(0.3, 1.0, 4)
    markers = np.empty((2, N_ROWS + 2, radii.size, 3))
    for b in range(2):
        azimuth = b * np.pi - ages[:, None]
        markers[b, :, :, 0] = radii * np.cos(azimuth)
        markers[b, :, :, 1] = radii * np.sin(azimuth)
        markers[b, :, :, 2] = -0.02 * ages[:, None] - 0.001 * radii
    return WakeGeometry(markers=markers, dpsi=DPSI, kutta_fraction=kutta_fraction)


def axisymmetric_velocity(points: np.ndarray) -> np.ndarray:
    """Contraction, swirl and a radius-dependent descent: v(R p) = R v(p) for rotations R about z."""
    x, y = points[..., 0], points[..., 1]
    r2 = x * x + y * y
    return np.stack([-0.01 * x - 0.004 * y, -0.01 * y + 0.004 * x, -0.05 - 0.02 * r2], axis=-1)


@pytest.mark.parametrize("kutta_fraction", [1.0, 0.25])
@pytest.mark.parametrize("free_ages", [1, 3, N_ROWS + 1])
def test_the_continuation_is_exact_for_an_axisymmetric_field(kutta_fraction, free_ages):
    wake = helical_wake(kutta_fraction)
    velocity = axisymmetric_velocity(wake.markers)
    exact = convect_markers(wake, velocity, relaxation=1.0)
    continued = convect_markers(wake, velocity, relaxation=1.0, free_ages=free_ages)
    np.testing.assert_allclose(continued.markers, exact.markers, rtol=0, atol=1e-14)
    # and the sweep does move the wake: the test compares two non-trivial results
    assert np.abs(exact.markers - wake.markers).max() > 1e-3


def test_free_ages_one_measures_the_age_from_the_trailing_edge_with_the_short_kutta_interval():
    """With kutta_fraction 0.25 the marker of row a sits (a - 0.75) steps from the trailing edge: rotating by
    a whole number of steps (the rule for free_ages > 1) would be wrong here, by 0.75 step of azimuth."""
    wake = helical_wake(0.25)
    velocity = axisymmetric_velocity(wake.markers)
    continued = convect_markers(wake, velocity, relaxation=1.0, free_ages=1)
    np.testing.assert_allclose(continued.markers, convect_markers(wake, velocity, relaxation=1.0).markers,
                               rtol=0, atol=1e-14)
    whole_steps = velocity.copy()
    for a in range(1, N_ROWS + 2):
        whole_steps[:, a] = _rotate_z(velocity[:, 0], -a * DPSI)
    assert np.abs(whole_steps[:, 1:] - velocity[:, 1:]).max() > 1e-3
    wrong = convect_markers(wake, whole_steps, relaxation=1.0)
    assert np.abs(wrong.markers - continued.markers).max() > 1e-4


def test_a_height_dependent_field_is_not_continued_exactly():
    """The continuation assumes the field does not change along the wake's descent: with a velocity that
    depends on z the two sweeps differ (so the equality above is the field's property, not a tautology)."""
    wake = helical_wake(1.0)
    velocity = axisymmetric_velocity(wake.markers)
    velocity[..., 2] *= 1.0 + 5.0 * wake.markers[..., 2]
    exact = convect_markers(wake, velocity, relaxation=1.0)
    continued = convect_markers(wake, velocity, relaxation=1.0, free_ages=3)
    assert np.abs(continued.markers - exact.markers).max() > 1e-4
