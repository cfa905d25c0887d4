"""Root-matched reduced wake (rotorcore.mrom_interpolatory, aeroelastic3d.root_matched_wake): the interpolation
identity, stability of the gramian projection, and the structural roots of a coarse blade found without the
direct roots."""

import math

import numpy as np
import pytest
import scipy.linalg as la

from rotorcore.aeroelastic3d import (direct_wake_space, linearize_panel, modal_wake_space, panel_roots,
                                     panel_time_response, root_matched_wake, solve_panel_equilibrium)
from rotorcore.mrom_balanced import balanced_basis
from rotorcore.mrom_interpolatory import gramian_projection, interpolation_vectors, observability_gramian


@pytest.fixture(scope="module")
def chain(coarse_flutter_case):
    """The flutter_boundary rotor (1.2, 1.15, 2.5) at 10 deg, coarse: 12 x 6 panels, 15 deg step, prescribed wake."""
    params, blade, aero, q0 = coarse_flutter_case(n_chord=12, dpsi_deg=15.0, pitch_deg=10.0)
    peq = solve_panel_equilibrium(blade, aero, initial=q0)
    lin = linearize_panel(blade, aero, peq)
    direct = panel_roots(lin, blade, direct_wake_space(lin), coupling_steps=5)
    return params, blade, lin, peq, direct


def _transfer(space, z, b):
    """Wake potential response (n_wake,) of a WakeStateSpace to the Kutta input b z^n."""
    x = np.linalg.solve(z * np.eye(space.A.shape[0]) - space.A, space.B @ b)
    return space.C_wake @ x + space.D_wake @ b


def test_any_projection_containing_the_interpolation_vector_reproduces_the_wake_at_that_point(chain):
    _, _, lin, _, _ = chain
    w = lin.wake
    rng = np.random.default_rng(3)
    z, b = 0.9 * np.exp(0.3j), rng.standard_normal(w.n_kutta) + 1j * rng.standard_normal(w.n_kutta)
    static = w.static_solve(w.kutta_injection.toarray())
    exact = w.resolvent_solver(z)(w.kutta_injection.toarray() @ b)            # (z I - T)^-1 P_K b
    gram = observability_gramian(w, n_blades=2)
    others = rng.standard_normal((w.n_wake, 6))
    for sc, inject in ((True, static), (False, None)):
        basis = gramian_projection(w, np.hstack([others, interpolation_vectors(w, [z], [b], inject)]), gram)
        assert np.allclose(basis.left.T @ basis.right, np.eye(basis.n_available), atol=1e-9)
        space = modal_wake_space(lin, basis, basis.n_available, static_correction=sc)
        assert np.linalg.norm(_transfer(space, z, b) - exact) < 1e-9 * np.linalg.norm(exact)
        other_b = rng.standard_normal(w.n_kutta)                             # not the interpolated direction
        miss = _transfer(space, z, other_b) - w.resolvent_solver(z)(w.kutta_injection.toarray() @ other_b)
        assert np.linalg.norm(miss) > 1e-4 * np.linalg.norm(exact)


def test_gramian_projection_keeps_the_reduced_wake_stable_where_galerkin_does_not(chain):
    """Interpolation vectors at the direct structural roots (plus 0 / 4 / 10 balanced directions): the Galerkin
    projection V^T T V puts a multiplier outside the unit circle (measured |z| = 1.0048 / 1.0037 / 1.0036), the
    Q-orthogonal one keeps every |z| <= 1 (0.99939; T itself: 0.99941); likewise for random subspaces."""
    from rotorcore.aeroelastic3d import _kutta_directions

    params, _, lin, _, direct = chain
    w = lin.wake
    gram = observability_gramian(w, n_blades=params.n_blades)
    static = w.static_solve(w.kutta_injection.toarray())
    at_roots = interpolation_vectors(w, [r.z for r in direct], _kutta_directions(lin, [r.vector for r in direct]),
                                     static)
    bal = balanced_basis(w, 10, n_blades=params.n_blades, phasing="collective")
    for n_bal in (0, 4, 10):
        v = np.linalg.qr(np.hstack([bal.real_form(n_bal)[0], at_roots]))[0]
        assert np.abs(la.eigvals(v.T @ w.apply(v))).max() > 1.001
        assert np.abs(la.eigvals(gramian_projection(w, v, gram).transition)).max() <= 1 + 1e-12
    rng = np.random.default_rng(7)
    for k in (4, 12, 30):
        basis = gramian_projection(w, rng.standard_normal((w.n_wake, k)), gram)
        assert np.abs(la.eigvals(basis.transition)).max() <= 1 + 1e-12


def test_wake_to_body_is_the_map_body_from_wake_applies(chain):
    w = chain[2].wake
    assert np.array_equal(w.wake_to_body(), w.body_from_wake(np.eye(w.n_wake)))


def test_dense_gramian_refuses_a_wake_too_large_for_it(chain, monkeypatch):
    import rotorcore.mrom_interpolatory as mi

    _, _, lin, _, _ = chain
    monkeypatch.setattr(mi, "DENSE_GRAMIAN_LIMIT", lin.wake.n_wake // 2 - 1)
    with pytest.raises(ValueError, match="dense"):
        mi.observability_gramian(lin.wake, n_blades=2, phasing="collective")


def test_root_matched_wake_finds_the_direct_structural_roots_without_them(chain):
    """From the roots of the structure alone, 4 balanced directions plus Hermite interpolation at every structural
    root (6 roots, 28 states): the point changes fall 0.12, 2.4e-2, 2.0e-4, 3.9e-6, 3.1e-8 in 5 iterations and
    every direct root is reproduced to 4e-9 per rev, where the balanced wake with 28 states misses one by 0.084;
    over 10 revolutions the tip histories are within 0.14 / 0.07 / 0.13 % of the direct peak (lag / flap /
    torsion; balanced-28: 1.9 / 1.1 / 1.9 %)."""
    params, blade, lin, peq, direct = chain
    bal = balanced_basis(lin.wake, 40, n_blades=params.n_blades, phasing="collective")
    rm = root_matched_wake(lin, bal, 4, n_blades=params.n_blades)
    assert rm.converged and rm.iterations < 10
    assert rm.space.A.shape[0] == 4 + 4 * len(direct)             # Hermite: 4 real vectors per root
    previous = root_matched_wake(lin, bal, 4, n_blades=params.n_blades, memory="previous")
    assert previous.converged and previous.space.A.shape[0] <= 4 + 4 * len(direct)
    with pytest.raises(ValueError, match="memory"):
        root_matched_wake(lin, bal, 4, n_blades=params.n_blades, memory="none")
    assert rm.basis.n_available <= 4 + 4 * len(direct)
    roots = panel_roots(lin, blade, rm.space, coupling_steps=5)
    for a, b in zip(direct, roots):
        assert (a.mode, a.order) == (b.mode, b.order)
        assert abs(a.s - b.s) < 1e-7, (a.mode, a.order, a.s, b.s)
    same_size = panel_roots(lin, blade, modal_wake_space(lin, bal, rm.basis.n_available), coupling_steps=5)
    assert max(abs(a.s - b.s) for a, b in zip(direct, same_size)) > 1e-2
    steps = round(10 * 2 * math.pi / lin.dpsi)
    rd = panel_time_response(lin, blade, direct_wake_space(lin), peq.equilibrium, steps)
    rr = panel_time_response(lin, blade, rm.space, peq.equilibrium, steps)
    for comp in ("tip_lag", "tip_flap", "tip_torsion"):
        a, b = getattr(rd, comp), getattr(rr, comp)
        assert np.max(np.abs(b - a)) < 0.005 * np.max(np.abs(a)), comp
