"""Sphere in uniform flow with the steady Dirichlet panel solver (THEORY.md section 6, item 7).

Potential flow past a sphere of radius a at speed U: on the surface the perturbation potential is
mu = (a U / 2) cos(theta), the speed |q| = (3/2) U sin(theta) and Cp = 1 - (9/4) sin^2(theta), theta measured
from the free-stream direction. Convention of the solver: sigma = -n . V_inf, mu = phi on the surface.
"""

import numpy as np
import pytest

from rotorcore.aero.closed_body import (
    dirichlet_influence,
    edge_neighbours,
    solve_uniform_flow,
    sphere_corners,
    surface_gradient,
)
from rotorcore.aero.kernels import panel_set

RESOLUTIONS = [(10, 20), (14, 28), (20, 40), (28, 56)]


def _errors(panels, freestream, radius=1.0, influence=None):
    sol = solve_uniform_flow(panels, freestream, influence=influence)
    speed = np.linalg.norm(freestream)
    cos_theta = panels.centroids @ freestream / (np.linalg.norm(panels.centroids, axis=1) * speed)
    cp_exact = 1.0 - 2.25 * (1.0 - cos_theta**2)
    mu_exact = 0.5 * radius * speed * cos_theta
    return {
        "cp": np.abs(sol.pressure_coefficient - cp_exact),
        "mu": np.abs(sol.doublet - mu_exact) / (radius * speed),
        "q_max": np.max(np.linalg.norm(sol.surface_velocity, axis=1)) / speed,
        "normal_q": np.max(np.abs(np.einsum("nc,nc->n", sol.surface_velocity, panels.normals))) / speed,
        "polar_angle": np.degrees(np.arccos(panels.centroids[:, 2] / np.linalg.norm(panels.centroids, axis=1))),
    }


@pytest.fixture(scope="module")
def solutions():
    """Per resolution, flow along the polar axis of the latitude-longitude grid (theta = the grid's polar
    angle) and flow across it (stagnation points on the equator, fastest flow over the poles)."""
    out = {"axial": [], "cross": []}
    for n, m in RESOLUTIONS:
        panels = panel_set(sphere_corners(n, m))
        influence = dirichlet_influence(panels)
        out["axial"].append(_errors(panels, np.array([0.0, 0.0, 1.0]), influence=influence))
        out["cross"].append(_errors(panels, np.array([1.0, 0.0, 0.0]), influence=influence))
    return out


@pytest.fixture(scope="module")
def axial(solutions):
    return solutions["axial"]


@pytest.fixture(scope="module")
def cross(solutions):
    return solutions["cross"]


def _observed_order(errors):
    h = np.array([np.pi / n for n, _ in RESOLUTIONS])
    return np.polyfit(np.log(h), np.log(errors), 1)[0]


def test_sphere_20x40_pressure_potential_and_peak_speed(axial):
    result = axial[RESOLUTIONS.index((20, 40))]
    assert result["cp"].max() < 0.02
    assert result["mu"].max() < 1e-3
    assert result["q_max"] == pytest.approx(1.5, rel=0.01)
    assert result["normal_q"] < 1e-12  # the surface velocity is tangential by construction


def test_sphere_errors_fall_at_second_order(axial):
    cp_err = np.array([r["cp"].max() for r in axial])
    mu_err = np.array([r["mu"].max() for r in axial])
    peak_err = np.array([abs(r["q_max"] - 1.5) for r in axial])
    assert np.all(np.diff(cp_err) < 0)
    assert np.all(np.diff(peak_err) < 0)
    assert _observed_order(cp_err) > 1.5
    assert _observed_order(mu_err) > 1.5


def test_sphere_cross_flow(cross):
    mu_err = np.array([r["mu"].max() for r in cross])
    assert _observed_order(mu_err) > 1.5
    fine = cross[RESOLUTIONS.index((20, 40))]
    band = (fine["polar_angle"] > 20.0) & (fine["polar_angle"] < 160.0)
    assert fine["cp"][band].max() < 0.02
    # The sliver triangles at the poles, where the flow is fastest here, converge more slowly but converge.
    pole_err = []
    for (n, m), r in zip(RESOLUTIONS, cross):
        pole_rows = np.r_[0:m, (n - 1) * m : n * m]
        pole_err.append(r["cp"][pole_rows].max())
    assert np.all(np.diff(pole_err) < 0)


def test_sphere_scaling_and_orientation_invariance():
    a, b, c = 0.3, 1.1, -0.4
    rz = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    ry = np.array([[np.cos(b), 0, np.sin(b)], [0, 1, 0], [-np.sin(b), 0, np.cos(b)]])
    rx = np.array([[1, 0, 0], [0, np.cos(c), -np.sin(c)], [0, np.sin(c), np.cos(c)]])
    rotate = rz @ ry @ rx
    base = _errors(panel_set(sphere_corners(14, 28)), np.array([0.0, 0.0, 1.0]))
    moved = _errors(panel_set(sphere_corners(14, 28, radius=2.5) @ rotate.T), rotate @ np.array([0.0, 0.0, 3.0]), radius=2.5)
    # Cp and mu / (a U) are invariant under scaling and rotation of the whole problem.
    assert np.allclose(moved["cp"], base["cp"], rtol=0, atol=1e-9)
    assert np.allclose(moved["mu"], base["mu"], rtol=0, atol=1e-9)


def test_surface_gradient_of_a_linear_field_on_the_sphere():
    """Second order where the grid is smooth (polar angle 45-135 deg); first order near the poles, where the
    panel shapes change by O(1) from row to row (triangle centroids at 1/3 of their height, trapezoids of
    width ratio ~2) and the polar stencil is one-sided by O(h)."""
    direction = np.array([0.6, 0.0, 0.8])
    smooth_err, polar_err = [], []
    for n, m in RESOLUTIONS:
        panels = panel_set(sphere_corners(n, m))
        neighbours = edge_neighbours(panels)
        assert [nb.size for nb in neighbours] == [3] * m + [4] * (n - 2) * m + [3] * m
        grad = surface_gradient(panels, panels.centroids @ direction, neighbours)
        exact = direction[None] - (panels.normals @ direction)[:, None] * panels.normals
        err = np.linalg.norm(grad - exact, axis=1)
        polar_angle = np.degrees(np.arccos(panels.centroids[:, 2] / np.linalg.norm(panels.centroids, axis=1)))
        smooth = (polar_angle > 45.0) & (polar_angle < 135.0)
        smooth_err.append(err[smooth].max())
        polar_err.append(err[~smooth].max())
    assert _observed_order(smooth_err) > 1.7
    assert 0.8 < _observed_order(polar_err) < 1.5
