"""Audit tests (mutation audit of rotorcore.aero.bem): the free-wake stopping rule as documented
(relative to the newer value, False while the history is shorter than sweeps + 1) and the age-grown core of
induced_velocity_field, r_c = sqrt(r_0^2 + K psi_w)."""

import math

import numpy as np
import pytest

from rotorcore.aero import bem, kernels
from rotorcore.aero.geometry import rotor_blades
from rotorcore.aero.wake import landgrebe_hover_wake


def test_step_rule_is_relative_to_the_newer_value():
    """"step": |c[k+1] - c[k]| < tolerance |c[k+1]|.  A change of 0.498 % of the older value is 0.5005 % of the
    newer one when C_T falls (not settled) and 0.4955 % when it rises (settled)."""
    assert not bem.free_wake_settled([1.0, 0.99502], tolerance=5e-3, sweeps=1, rule="step")
    assert bem.free_wake_settled([0.99502, 1.0], tolerance=5e-3, sweeps=1, rule="step")


@pytest.mark.parametrize("rule", bem.FREE_WAKE_STOP_RULES)
def test_a_history_shorter_than_sweeps_plus_one_is_never_settled(rule):
    """sweeps sweeps need sweeps + 1 values (the start wake first): a constant history of only sweeps values
    is not settled, one more value makes it settled."""
    for sweeps in (1, 3):
        assert not bem.free_wake_settled([2e-3] * sweeps, sweeps=sweeps, rule=rule)
        assert not bem.free_wake_settled([0.0] * sweeps, sweeps=sweeps, rule=rule)
        assert bem.free_wake_settled([2e-3] * (sweeps + 1), sweeps=sweeps, rule=rule)
    assert not bem.free_wake_settled([2e-3] * 5, sweeps=0, rule=rule)


def test_grown_core_is_the_root_of_r0_squared_plus_k_times_the_ring_age():
    """induced_velocity_field(body="lifting_line", core_growth=K) = the vortex-ring velocity of the bound rings
    (core r_0) and the Kutta, wake and far rings with core sqrt(r_0^2 + K psi_w) at their mid ages
    (``WakeGeometry.ring_ages``), checked at the wake markers, where the cores matter."""
    s = rotor_blades(n_blades=2, chord=1 / 6, root_cutout=0.1, collective=np.deg2rad(8.0), n_chord=8, n_span=4)
    w = landgrebe_hover_wake(s.te_points, thrust_coefficient=0.004, solidity=2 / (6 * math.pi),
                             dpsi=np.deg2rad(15.0), n_revolutions=1.0, far_revolutions=1.0)
    model = bem.assemble_panel_system(s, w, last_row_factor=0.999)
    sigma = bem.source_strength(model.panels, bem.rotor_surface_velocity(model.panels.centroids))
    sol = bem.solve_steady(model, sigma)
    points = w.markers.reshape(-1, 3)
    r0, k = 0.05 * s.chord, 2e-4
    got = bem.induced_velocity_field(model, sol, sigma, points, core_radius=r0, body="lifting_line", core_growth=k)
    rings = np.concatenate([bem.oriented(bem.bound_vortex_rings(s)), bem.oriented(w.kutta_corners()),
                            bem.oriented(w.wake_corners()), bem.oriented(w.far_corners())])
    strengths = np.concatenate([sol.mu_kutta, sol.mu_kutta, sol.mu_wake, np.repeat(sol.mu_kutta, w.n_far_rows)])
    ages = np.concatenate([np.zeros(s.n_blades * s.n_span), *w.ring_ages()])
    assert ages.max() * k > 10 * r0**2            # the grown cores differ from r_0 by several times
    expected = kernels.induced_velocity(rings, strengths, points, core_radius=np.sqrt(r0**2 + k * ages))
    np.testing.assert_allclose(got, expected, rtol=1e-10, atol=1e-12 * np.abs(expected).max())
    const = bem.induced_velocity_field(model, sol, sigma, points, core_radius=r0, body="lifting_line")
    assert np.abs(got - const).max() > 1e-3 * np.abs(const).max()


def test_panel_body_sources_are_point_sources_of_strength_sigma_area():
    """body="panels": a source panel of strength sigma seen from far off is a point source of strength
    Q = sigma A at its centroid, grad(Phi) = Q (P - c) / (4 pi |P - c|^3) (the doublets set to zero, so the
    difference of two sigma fields is the source part alone)."""
    s = rotor_blades(n_blades=2, chord=1 / 6, root_cutout=0.1, collective=np.deg2rad(8.0), n_chord=8, n_span=4)
    w = landgrebe_hover_wake(s.te_points, thrust_coefficient=0.004, solidity=2 / (6 * math.pi),
                             dpsi=np.deg2rad(30.0), n_revolutions=0.5)
    model = bem.assemble_panel_system(s, w, last_row_factor=0.999)
    n = model.panels.areas.size
    sol = bem.PanelSolution(mu_body=np.zeros(n), mu_kutta=np.zeros(s.n_blades * s.n_span),
                            mu_wake=np.zeros(w.wake_corners().shape[0]))
    j = 7
    sigma = np.zeros(n)
    sigma[j] = 0.3
    points = model.panels.centroids[j] + np.array([[3.0, 0.0, 0.0], [0.0, -2.0, 1.0], [0.5, 0.5, 4.0]])
    v = bem.induced_velocity_field(model, sol, sigma, points, core_radius=1e-3, body="panels")
    d = points - model.panels.centroids[j]
    expected = 0.3 * model.panels.areas[j] * d / (4 * np.pi * np.linalg.norm(d, axis=1)[:, None] ** 3)
    np.testing.assert_allclose(v, expected, rtol=1e-5)


def _scripted_free_wake(monkeypatch, growth, **kw):
    """hover_free_wake on a scripted relaxation: a sweep with relaxation omega takes C_T from the last
    accepted wake's c to c (1 + growth omega) (the panel solve, the induced velocities and the marker update
    replaced); returns (solution, the relaxations tried in order)."""
    from types import SimpleNamespace
    tried = []

    def wake(ct):
        return SimpleNamespace(markers=np.zeros((1, 1, 1, 3)), n_rows=4, ct=ct)

    def relaxed(surface, w, vel, mu_kutta, *, relaxation, **_):
        tried.append(relaxation)
        return wake(w.ct * (1.0 + growth * relaxation))

    def solve(surface, w, last_row_factor):
        return SimpleNamespace(wake=w), SimpleNamespace(mu_kutta=np.ones(2)), None, None, None, w.ct, 0.0

    monkeypatch.setattr(bem, "relaxed_wake", relaxed)
    monkeypatch.setattr(bem, "_steady_hover_on", solve)
    monkeypatch.setattr(bem, "induced_velocity_field", lambda m, s, sg, pts, **_: np.zeros((pts.shape[0], 3)))
    start = bem.HoverSolution(SimpleNamespace(wake=wake(1e-3)), SimpleNamespace(mu_kutta=np.ones(2)), None, None,
                              None, 1e-3, 0.0, (1e-3,))
    sol = bem.hover_free_wake(None, solidity=0.1, initial=start, core_radius=0.01, relaxation=0.3, max_jump=0.25,
                              **kw)
    return sol, tried


def test_a_jumping_sweep_is_retried_at_half_the_relaxation(monkeypatch):
    """A sweep changing C_T by more than max_jump (relative to the previous accepted sweep) is rejected and
    retried with half the relaxation: 0.3 (+60 %) and 0.15 (+30 %) rejected, 0.075 (+15 %) accepted, in every
    sweep; the growing C_T never settles (converged False at max_iterations)."""
    sol, tried = _scripted_free_wake(monkeypatch, 2.0, max_iterations=3, max_halvings=3)
    assert tried == pytest.approx([0.3, 0.15, 0.075] * 3)
    np.testing.assert_allclose(sol.thrust_history, 1e-3 * 1.15 ** np.arange(4), rtol=1e-12)
    assert sol.thrust_coefficient == pytest.approx(1e-3 * 1.15**3) and not sol.converged


def test_no_acceptable_step_keeps_the_last_accepted_wake(monkeypatch):
    """With max_halvings = 1 no relaxation is small enough (0.3, 0.15 both jump): the iteration stops on the
    start wake, unconverged, and the rejected trial is not returned."""
    sol, tried = _scripted_free_wake(monkeypatch, 2.0, max_iterations=5, max_halvings=1)
    assert tried == pytest.approx([0.3, 0.15])
    assert sol.thrust_history == (1e-3,) and sol.thrust_coefficient == 1e-3 and not sol.converged


def test_steady_solution_carries_mu_kutta_in_every_wake_row_and_solves_the_instantaneous_system():
    """solve_steady (no far wake): every wake row of strip s carries mu_K,s, and (Phi_b, mu_K; mu_wake) satisfy
    the instantaneous body equation A11 Phi_b = w_b - A12 Phi_w (``discrete``), i.e. it is the march's fixed
    point of the body rows."""
    s = rotor_blades(n_blades=2, chord=1 / 6, root_cutout=0.1, collective=np.deg2rad(8.0), n_chord=8, n_span=4)
    w = landgrebe_hover_wake(s.te_points, thrust_coefficient=0.004, solidity=2 / (6 * math.pi),
                             dpsi=np.deg2rad(30.0), n_revolutions=1.0)
    model = bem.assemble_panel_system(s, w, last_row_factor=0.999)
    sigma = bem.source_strength(model.panels, bem.rotor_surface_velocity(model.panels.centroids))
    sol = bem.solve_steady(model, sigma)
    sys_ = model.system
    n_rows = sys_.layout.n_rows
    assert n_rows > 1 and np.ptp(sol.mu_kutta) > 0
    np.testing.assert_array_equal(sol.mu_wake.reshape(-1, n_rows), np.repeat(sol.mu_kutta[:, None], n_rows, axis=1))
    phi = np.concatenate([sol.mu_body, sol.mu_kutta])
    res = sys_.A11 @ phi + sys_.A12 @ sol.mu_wake - sys_.body_rhs(sigma)
    assert np.abs(res).max() < 1e-10 * np.abs(sys_.body_rhs(sigma)).max()
