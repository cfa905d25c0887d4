"""Tests of the MROM wake model (rotorcore.mrom) on synthetic rotor-like panel systems.

Tier 1: exact algebra (operator = dense elimination, Woodbury = dense solve, det T from the block-companion
structure, bi-orthonormality); tier 2: the model identities of THEORY §5.2 (all modes = direct, static
correction exact at steady state for any r); tier 3: convergence of the harmonic response with mode count.
"""

from __future__ import annotations

import numpy as np
import pytest

from rotorcore.aero.discrete import DiscretePanelSystem, WakeLayout
from rotorcore.mrom import (
    DirectWake,
    ModalWake,
    WakeEigenbasis,
    mode_order,
    wake_eigenbasis,
    wake_only_system,
)


# ---------------------------------------------------------------------------------------------------------
# Synthetic rotor-like panel systems
# ---------------------------------------------------------------------------------------------------------
def synthetic_rotor_system(n_blades: int = 2, n_span: int = 3, n_chord: int = 6, n_rows: int = 72,
                           dpsi_deg: float = 10.0, last_row_factor: float = 1.0 - 1e-4,
                           feedback: float = 0.5, bump: float = 0.5, seed: int = 0) -> DiscretePanelSystem:
    """A panel system with the structure of the hovering rotor's (layout of rotorcore.aero.discrete).

    n_blades x n_span strips of n_chord body panels (chordwise index 0 = lower trailing edge, n_chord-1 =
    upper trailing edge), one Kutta panel per strip, n_rows wake rows per strip of dpsi_deg each.
    A11 = [[C, C_K], [-D, I]] with C = -1/2 I + off-diagonal coupling (row sums of |.| = 0.4, diagonally
    dominant), C_K antisymmetric about the chord line and D the upper-minus-lower trailing-edge difference.
    The body response to the wake, M = A11^{-1} A12, is prescribed: antisymmetric about the chord line,
    decaying with wake age as dpsi/(1 + age)^2 for a strip's own blade, plus a bump where a wake passes under
    a blade (the other blade at age 2 pi/n_blades, the own blade at 2 pi, ...), and scaled so that the largest
    total Kutta feedback of one strip is ``feedback``.  A12 = A11 M then has zero Kutta rows, as in the BEM.
    """
    rng = np.random.default_rng(seed)
    dpsi = np.deg2rad(dpsi_deg)
    n_strips = n_blades * n_span
    n_body = n_strips * n_chord
    layout = WakeLayout(n_strips=n_strips, n_rows=n_rows, last_row_factor=last_row_factor)
    blade = np.repeat(np.arange(n_blades), n_span)            # per strip
    span = np.tile(np.arange(n_span), n_blades)               # per strip
    strip_of_panel = np.repeat(np.arange(n_strips), n_chord)
    chord_pos = np.tile(np.arange(n_chord), n_strips)
    side = np.where(chord_pos >= n_chord // 2, 1.0, -1.0)      # upper +1, lower -1
    te_dist = np.minimum(chord_pos, n_chord - 1 - chord_pos)
    panel_blade, panel_span = blade[strip_of_panel], span[strip_of_panel]

    dist = np.abs(chord_pos[:, None] - chord_pos[None, :]) + np.abs(panel_span[:, None] - panel_span[None, :])
    off = rng.uniform(-1.0, 1.0, (n_body, n_body)) / (1.0 + dist) ** 2
    off *= np.where(panel_blade[:, None] == panel_blade[None, :], 1.0, 0.05)
    np.fill_diagonal(off, 0.0)
    off *= 0.4 / np.abs(off).sum(axis=1, keepdims=True)
    c_body = -0.5 * np.eye(n_body) + off
    c_kutta = 0.25 * side[:, None] / (1.0 + te_dist[:, None]) ** 2 / (1.0 + np.abs(panel_span[:, None] - span[None, :])) ** 2
    c_kutta *= np.where(panel_blade[:, None] == blade[None, :], 1.0, 0.02)
    d_kutta = np.zeros((n_strips, n_body))
    d_kutta[np.arange(n_strips), np.arange(n_strips) * n_chord + n_chord - 1] = 1.0
    d_kutta[np.arange(n_strips), np.arange(n_strips) * n_chord] = -1.0
    a11 = np.block([[c_body, c_kutta], [-d_kutta, np.eye(n_strips)]])

    age = (np.arange(n_rows) + 0.5) * dpsi
    coupling = (1.0 + 0.2 * rng.uniform(-1.0, 1.0, (n_strips, n_strips))) / (1.0 + np.abs(span[:, None] - span[None, :])) ** 2
    lag = ((blade[:, None] - blade[None, :]) % n_blades) * 2.0 * np.pi / n_blades   # (receiving, shedding)
    profile = np.where(lag[:, :, None] == 0.0, 1.0 / (1.0 + age) ** 2, 0.0)
    for k in range(3):
        pass_age = lag + 2.0 * np.pi * k
        valid = (pass_age > 0.0) & (pass_age < age[-1] - 1.0)
        profile += np.where(valid[:, :, None],
                            bump / (1.0 + ((age - pass_age[:, :, None]) / 0.3) ** 2) / (1.0 + pass_age[:, :, None]), 0.0)
    g = coupling[:, :, None] * profile * dpsi                  # (receiving strip, shedding strip, row)
    g *= feedback / g.sum(axis=(1, 2)).max()
    m_body = 0.5 * (side / (1.0 + te_dist) ** 2)[:, None] * g[strip_of_panel].reshape(n_body, -1)
    a12 = a11 @ np.vstack([m_body, d_kutta @ m_body])
    a12[n_body:] = 0.0
    source = -np.eye(n_body) / (4.0 * np.pi) + 0.01 * rng.uniform(-1.0, 1.0, (n_body, n_body))
    return DiscretePanelSystem(A11=a11, A12=a12, source_influence=source, layout=layout)


def dense_transition(panel: DiscretePanelSystem) -> np.ndarray:
    """T = S_h - P A11^{-1} A12 by plain dense elimination (independent of rotorcore.mrom)."""
    p = panel.layout.kutta_injection_matrix(panel.n_body).toarray()
    return panel.layout.shift_matrix().toarray() - p @ np.linalg.solve(panel.A11, panel.A12)


def body_input(panel: DiscretePanelSystem, seed: int = 3) -> np.ndarray:
    """u = A11^{-1} w_b for a random source distribution sigma."""
    sigma = np.random.default_rng(seed).standard_normal(panel.n_body)
    return np.linalg.solve(panel.A11, panel.body_rhs(sigma))


def relative_error(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(a - b).max() / np.abs(b).max())


@pytest.fixture(scope="module")
def small():
    panel = synthetic_rotor_system()
    wake = wake_only_system(panel)
    return panel, wake, wake_eigenbasis(wake, method="dense")


@pytest.fixture(scope="module")
def five_degree():
    """2 blades x 2 strips x 144 rows: two revolutions of wake at dpsi = 5 deg."""
    panel = synthetic_rotor_system(n_span=2, n_rows=144, dpsi_deg=5.0)
    wake = wake_only_system(panel)
    return panel, wake, wake_eigenbasis(wake, method="dense")


# ---------------------------------------------------------------------------------------------------------
# Tier 1: the wake-only operator
# ---------------------------------------------------------------------------------------------------------
def test_transition_operator_equals_dense_elimination(small):
    panel, wake, _ = small
    t_ref = dense_transition(panel)
    v = np.random.default_rng(1).standard_normal((wake.n_wake, 3))
    assert np.abs(wake.transition_matrix() - t_ref).max() < 1e-13
    assert np.abs(wake.apply(v) - t_ref @ v).max() < 1e-13
    assert np.abs(wake.apply_transpose(v) - t_ref.T @ v).max() < 1e-13
    # Eq. (8) step against the original body-then-shed recursion of rotorcore.aero.discrete
    u = body_input(panel)
    phi_b = np.linalg.solve(panel.A11, panel.A11 @ u - panel.A12 @ v[:, 0])
    shed = panel.layout.shift_matrix() @ v[:, 0] + panel.layout.kutta_injection_matrix(panel.n_body) @ phi_b
    assert np.abs(wake.step(v[:, 0], u) - shed).max() < 1e-13
    assert np.abs(wake.body_potential(v[:, 0], u) - phi_b).max() < 1e-13


def test_operator_path_without_dense_transition(small):
    panel, _, _ = small
    wake = wake_only_system(panel, dense_limit=0)
    assert wake.transition_dense is None
    v = np.random.default_rng(2).standard_normal(wake.n_wake)
    assert np.abs(wake.operator() @ v - dense_transition(panel) @ v).max() < 1e-13


def test_static_correction_woodbury_equals_dense_solve(small):
    panel, wake, _ = small
    t_ref = dense_transition(panel)
    p = panel.layout.kutta_injection_matrix(panel.n_body).toarray()
    h_ref = np.linalg.solve(np.eye(wake.n_wake) - t_ref, p)
    assert np.abs(h_ref[:, : panel.n_body]).max() == 0.0       # H = H_K E_K^T: only Kutta columns
    h_k = wake.static_correction()
    assert relative_error(h_k, h_ref[:, panel.n_body:]) < 1e-12
    assert relative_error(wake.static_correction_matrix(), h_ref) < 1e-12
    rhs = np.random.default_rng(4).standard_normal(wake.n_wake)
    assert relative_error(wake.static_solve(rhs), np.linalg.solve(np.eye(wake.n_wake) - t_ref, rhs)) < 1e-12


def test_static_correction_without_last_row_accumulation_fallback():
    panel = synthetic_rotor_system(n_span=2, n_rows=24, last_row_factor=1.0)
    t_ref = dense_transition(panel)
    p_k = panel.layout.kutta_injection_matrix(panel.n_body).toarray()[:, panel.n_body:]
    h_ref = np.linalg.solve(np.eye(panel.layout.n_wake) - t_ref, p_k)
    for dense_limit in (10**6, 0):                             # dense solve and GMRES
        h_k = wake_only_system(panel, dense_limit=dense_limit).static_correction()
        assert relative_error(h_k, h_ref) < 1e-9


def test_wake_spectrum_hover_like_and_determinant(small):
    """|z| < 1, and det T = (-1)^{n_K (N_r - 1)} det(f G_{N_r-2} - G_{N_r-1}) != 0: no zero eigenvalue.

    The determinant follows from the block-companion structure of T (THEORY §5.1): subtracting f times
    block column N_r-2 from block column N_r-1 leaves the identity shift and one n_K x n_K corner block.
    """
    panel, wake, basis = small
    z = basis.multipliers
    assert z.size == wake.n_wake
    assert np.abs(z).max() < 1.0
    lay = panel.layout
    g = wake.kutta_feedback.reshape(lay.n_strips, lay.n_strips, lay.n_rows)   # (kutta, strip, row)
    corner = lay.last_row_factor * g[:, :, -2] - g[:, :, -1]
    det_expected = (-1.0) ** (lay.n_strips * (lay.n_rows - 1)) * np.linalg.det(corner)
    det_from_eigs = np.prod(z)
    assert abs(det_from_eigs.imag) < 1e-10 * abs(det_from_eigs)
    assert det_from_eigs.real == pytest.approx(det_expected, rel=1e-8)
    assert np.abs(z).min() > 0.5                             # rings at |feedback|^(1/N_r), far from zero


def test_last_row_multipliers_first_order_estimate(small):
    """The n_kutta accumulation multipliers near f are predicted by first-order perturbation of S_h's f."""
    panel, wake, basis = small
    predicted = np.sort(wake.last_row_multipliers().real)
    computed = np.sort(basis.multipliers[: panel.n_kutta].real)
    shift = panel.layout.last_row_factor - computed
    assert np.all(np.abs(predicted - computed) < 0.1 * np.abs(shift))


# ---------------------------------------------------------------------------------------------------------
# Tier 1: eigenbasis
# ---------------------------------------------------------------------------------------------------------
def test_mode_order_ties_and_conjugate_pairs():
    z = np.array([0.5, 0.8 * np.exp(0.3j), 0.8 * np.exp(-0.3j), 0.8, -0.8, 0.9 * np.exp(-0.1j), 0.9 * np.exp(0.1j)])
    order = mode_order(z)
    assert list(order) == [6, 5, 3, 1, 2, 4, 0]
    assert list(mode_order(z, rule="nearest_one")) == [6, 5, 3, 1, 2, 0, 4]   # |z - 1| = .14, .2, .33, .5, 1.8
    sorted_z = z[order]
    basis = WakeEigenbasis(multipliers=sorted_z, right=np.zeros((3, 7)), left=np.zeros((3, 7)), method="test")
    assert [basis.n_kept(n) for n in (1, 2, 3, 4, 5, 6, 7)] == [2, 2, 3, 5, 5, 6, 7]


def test_dense_basis_biorthonormal_and_invariant(small):
    panel, _, basis = small
    t_ref = dense_transition(panel)
    x, y, z = basis.right, basis.left, basis.multipliers
    assert np.abs(y.T @ x - np.eye(z.size)).max() < 1e-8
    # residuals relative to the vector norms: with y^T x = 1 the left vectors carry the eigenvalue condition
    # numbers ||x|| ||y|| (up to ~1e5 here: T is strongly non-normal, THEORY §5.1)
    assert (np.linalg.norm(t_ref @ x - x * z, axis=0) / np.linalg.norm(x, axis=0)).max() < 1e-12
    assert (np.linalg.norm(y.T @ t_ref - z[:, None] * y.T, axis=1) / np.linalg.norm(y, axis=0)).max() < 1e-9
    assert np.all(np.diff(np.abs(z)) <= 1e-12)               # largest |z| first
    x_r, y_r, z_r = basis.real_form(20)
    assert np.isrealobj(x_r) and np.isrealobj(z_r)
    assert np.abs(y_r.T @ x_r - np.eye(z_r.shape[0])).max() < 1e-8
    assert np.abs(t_ref @ x_r - x_r @ z_r).max() < 1e-12 * np.abs(x_r).max()
    assert np.abs(y_r.T @ t_ref - z_r @ y_r.T).max() < 1e-9 * np.abs(y_r).max()
    assert np.allclose(np.sort_complex(np.linalg.eigvals(z_r)), np.sort_complex(z[: z_r.shape[0]]), atol=1e-12)


def test_a_round_off_pair_gives_two_independent_real_modes():
    """eig can return two nearly equal real multipliers as z, conj z with |Im z| ~ 1e-12 (the last-row cluster
    of the paper's rotor at 8 deg).  They count as real (imag_tol); their real modes are the real and the
    imaginary part of the vector, with left vectors 2 Re y, -2 Im y, so that the pair stays two independent,
    biorthonormal modes (the real parts alone are the same vector twice: rank 18 of 20 at 8 deg)."""
    import scipy.linalg as la

    from rotorcore.mrom import _paired_triplets

    rng = np.random.default_rng(7)
    q = np.linalg.qr(rng.standard_normal((6, 6)))[0]
    t = q @ la.block_diag(np.array([[0.999, 2e-12], [-2e-12, 0.999]]), np.diag([0.5, 0.4, 0.3, 0.2])) @ q.T
    z, vl, vr = la.eig(t, left=True, right=True)
    assert np.sum(np.abs(z.imag) > 0.0) == 2                  # eig itself returns the pair
    y = np.conj(vl) / np.sum(np.conj(vl) * vr, axis=0)
    z2, x2, y2 = _paired_triplets(z, vr, y, 1e-10, dedupe=False, rule="modulus")
    assert np.all(z2.imag == 0.0) and np.isrealobj(x2.real) and np.abs(x2.imag).max() == 0.0
    assert np.linalg.svd(x2[:, :2].real / np.linalg.norm(x2[:, :2], axis=0), compute_uv=False)[-1] > 0.5
    assert np.abs(y2.T @ x2 - np.eye(6)).max() < 1e-10
    assert np.abs(t @ x2[:, :2] - x2[:, :2] * 0.999).max() < 1e-11


def test_iterative_pairing_keeps_nearly_equal_modes_and_merges_repeats():
    """dedupe (the Arnoldi paths): a mode found twice (a complex pair's two members, or the same vector) is one
    mode; two modes with multipliers 1e-9 apart and independent vectors (a last-row cluster) stay two; a
    round-off pair becomes two independent real modes."""
    from rotorcore.mrom import _paired_triplets

    rng = np.random.default_rng(3)
    q = np.linalg.qr(rng.standard_normal((8, 8)) + 1j * rng.standard_normal((8, 8)))[0]
    z = np.array([0.9 + 0.1j, 0.9 - 0.1j, 0.999, 0.999 + 1e-9, 0.5 + 1e-13j, 0.5 - 1e-13j])
    x = np.column_stack([q[:, 0], np.conj(q[:, 0]), q[:, 1].real, q[:, 2].real, q[:, 3], np.conj(q[:, 3])])
    z2, x2, _ = _paired_triplets(z, x, x.copy(), 1e-10, dedupe=True, rule="modulus")
    assert z2.size == 6                                  # the pair (2), the two 0.999 modes, the round-off pair
    assert np.sum(np.abs(z2 - 0.999) < 1e-8) == 2 and np.sum(np.abs(z2 - 0.5) < 1e-12) == 2
    real = np.abs(z2.imag) == 0.0
    assert real.sum() == 4 and np.abs(x2[:, real].imag).max() == 0.0
    unit = x2 / np.linalg.norm(x2, axis=0)
    assert np.linalg.svd(unit, compute_uv=False)[-1] > 1e-3          # no duplicate vectors
    repeated = np.array([0.999, 0.999])
    z3, _, _ = _paired_triplets(repeated, np.column_stack([q[:, 1], 2.0 * q[:, 1]]), np.ones((8, 2)), 1e-10,
                                dedupe=True, rule="modulus")
    assert z3.size == 1                                  # the same vector twice


def test_dense_basis_left_vectors_biorthonormal_over_the_kept_modes(real_rotor):
    """With n_modes, the dense basis's left vectors are biorthonormalised over the kept modes only, and stay
    eigenvectors to round-off (over all modes, the ill-conditioned gram spoils them on the paper's rotor)."""
    panel, wake, _ = real_rotor
    t_ref = dense_transition(panel)
    basis = wake_eigenbasis(wake, n_modes=20, method="dense")
    x, y, z = basis.right, basis.left, basis.multipliers
    assert np.abs(y.T @ x - np.eye(z.size)).max() < 1e-10
    assert (np.linalg.norm(y.T @ t_ref - z[:, None] * y.T, axis=1) / np.linalg.norm(y, axis=0)).max() < 1e-11


@pytest.mark.slow
def test_dense_and_arnoldi_agree_on_leading_modes(small):
    panel, _, dense = small
    wake_op = wake_only_system(panel, dense_limit=0)           # no dense T: operator + Woodbury path
    arnoldi = wake_eigenbasis(wake_op, n_modes=20, method="arnoldi")
    r = arnoldi.n_kept(20)
    assert r >= 20 and dense.n_kept(20) == r
    assert np.abs(arnoldi.multipliers[:r] - dense.multipliers[:r]).max() < 1e-9
    assert np.abs(arnoldi.left.T @ arnoldi.right - np.eye(r)).max() < 1e-8
    t_ref = dense_transition(panel)
    assert np.abs(t_ref @ arnoldi.right - arnoldi.right * arnoldi.multipliers).max() < 1e-9
    # same reduced model: harmonic response of MROM-20 from either basis
    wake = wake_only_system(panel)
    u = body_input(panel)
    history = np.cos(0.5 * np.deg2rad(10.0) * np.arange(200))[:, None] * u[None, :]
    body_dense, _ = ModalWake(wake, dense, 20).march(history)
    body_arnoldi, _ = ModalWake(wake_op, arnoldi, 20).march(history)
    assert relative_error(body_arnoldi, body_dense) < 1e-8


def test_shift_invert_basis_equals_dense_nearest_one(small):
    panel, wake, _ = small
    dense = wake_eigenbasis(wake, method="dense", selection="nearest_one")
    wake_op = wake_only_system(panel, dense_limit=0)
    shift_invert = wake_eigenbasis(wake_op, n_modes=30, method="shift-invert")
    r = shift_invert.n_kept(30)
    assert r >= 30 and dense.n_kept(30) == r
    assert np.abs(shift_invert.multipliers[:r] - dense.multipliers[:r]).max() < 1e-9
    assert np.abs(shift_invert.left.T @ shift_invert.right - np.eye(r)).max() < 1e-8
    t_ref = dense_transition(panel)
    x, y, z = shift_invert.right, shift_invert.left, shift_invert.multipliers
    assert (np.linalg.norm(t_ref @ x - x * z, axis=0) / np.linalg.norm(x, axis=0)).max() < 1e-12
    assert (np.linalg.norm(y.T @ t_ref - z[:, None] * y.T, axis=1) / np.linalg.norm(y, axis=0)).max() < 1e-10
    rhs = np.random.default_rng(8).standard_normal(wake.n_wake)
    assert relative_error(wake.static_solve_transpose(rhs), np.linalg.solve((np.eye(wake.n_wake) - t_ref).T, rhs)) < 1e-12


# ---------------------------------------------------------------------------------------------------------
# Tier 2: model identities (THEORY §5.2, verification ladder item 10)
# ---------------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("projection", ["oblique", "orthogonal"])
@pytest.mark.parametrize("static_correction", [True, False])
def test_all_modes_reproduce_direct_march(small, static_correction, projection):
    panel, wake, basis = small
    rng = np.random.default_rng(5)
    u = body_input(panel)
    n_steps = 2 * panel.layout.n_rows
    history = (np.cos(0.7 * np.deg2rad(10.0) * np.arange(n_steps))[:, None] * u[None, :]
               + 0.3 * rng.standard_normal((n_steps, wake.n_b)))
    direct = DirectWake(wake)
    modal = ModalWake(wake, basis, basis.n_available, static_correction=static_correction, projection=projection)
    assert modal.n_modes == wake.n_wake
    phi0 = rng.standard_normal(wake.n_wake)                    # arbitrary initial wake
    body_d, phi_end = direct.march(history, state=phi0)
    body_m, state_end = modal.march(history, state=modal.state_from_wake(phi0, history[0]))
    assert relative_error(body_m, body_d) < 1e-10
    assert relative_error(modal.wake_potential(state_end, history[-1]), phi_end) < 1e-10


@pytest.mark.parametrize("projection", ["oblique", "orthogonal"])
@pytest.mark.parametrize("n_modes", [2, 4, 20])
def test_static_correction_exact_at_steady_state(small, n_modes, projection):
    panel, wake, basis = small
    u = body_input(panel)
    t_ref = dense_transition(panel)
    p = panel.layout.kutta_injection_matrix(panel.n_body).toarray()
    phi_w_steady = np.linalg.solve(np.eye(wake.n_wake) - t_ref, p @ u)
    phi_b_steady = np.linalg.solve(panel.A11, panel.A11 @ u - panel.A12 @ phi_w_steady)
    corrected = ModalWake(wake, basis, n_modes, static_correction=True, projection=projection)
    state = corrected.initial(u)
    assert np.abs(corrected.modal_coordinates(state, u)).max() == 0.0   # c = 0 at steady state
    assert relative_error(corrected.step(state, u), state) < 1e-12      # a fixed point of the recursion
    assert relative_error(corrected.wake_potential(state, u), phi_w_steady) < 1e-10
    assert relative_error(corrected.body_potential(state, u), phi_b_steady) < 1e-10
    # without the correction a truncated basis misses the steady wake
    uncorrected = ModalWake(wake, basis, n_modes, static_correction=False, projection=projection)
    steady_error = relative_error(uncorrected.body_potential(uncorrected.initial(u), u), phi_b_steady)
    assert steady_error > 1e-3


@pytest.mark.parametrize("n_modes, static_correction", [(20, True), (7, False)])
def test_truncated_model_equals_paper_form_complex_recursion(small, n_modes, static_correction):
    """The input-shifted real state chat is the paper's complex recursion in other coordinates.

    Independent reference: complex eigenvectors straight from scipy.linalg.eig, the full H = (I - T)^{-1} P,
    and c^{n+1} = Z c^n - Y^T H (u^{n+1} - u^n), Phi_w = H u + X c (or c^{n+1} = Z c^n + Y^T P u^n, Phi_w = X c).
    """
    import scipy.linalg as sla

    panel, wake, basis = small
    t_ref = dense_transition(panel)
    p = panel.layout.kutta_injection_matrix(panel.n_body).toarray()
    h = np.linalg.solve(np.eye(wake.n_wake) - t_ref, p)
    z, vl, vr = sla.eig(t_ref, left=True, right=True)
    keep = np.lexsort((np.abs(np.angle(z)), -np.abs(z)))[: basis.n_kept(n_modes)]
    x, z = vr[:, keep], z[keep]
    y_t = vl[:, keep].conj().T / np.sum(vl[:, keep].conj() * x, axis=0)[:, None]
    body_from_wake = np.linalg.solve(panel.A11, panel.A12)
    rng = np.random.default_rng(10)
    history = rng.standard_normal((60, wake.n_b))
    c = np.zeros(z.size, dtype=complex)
    body_ref = []
    for n, u in enumerate(history):
        phi_w = (h @ u + x @ c) if static_correction else x @ c
        body_ref.append(u - body_from_wake @ phi_w.real)
        if n + 1 < len(history):
            c = z * c - y_t @ (h @ (history[n + 1] - u)) if static_correction else z * c + y_t @ (p @ u)
    model = ModalWake(wake, basis, n_modes, static_correction=static_correction)
    start = model.initial(history[0]) if static_correction else np.zeros(model.n_state)   # c^0 = 0 either way
    body, _ = model.march(history, state=start)
    assert relative_error(body, np.array(body_ref)) < 1e-10


def test_state_space_blocks_reproduce_the_steppers(small):
    panel, wake, basis = small
    u_hist = np.random.default_rng(6).standard_normal((30, wake.n_b))
    for model in (DirectWake(wake), ModalWake(wake, basis, 20), ModalWake(wake, basis, 7, static_correction=False)):
        ss = model.state_space()
        x_step = model.initial(u_hist[0])
        x_ss = x_step.copy()
        for u in u_hist:
            u_k = u[ss.kutta_index]
            assert relative_error(ss.C_wake @ x_ss + ss.D_wake @ u_k, model.wake_potential(x_step, u)) < 1e-12
            assert relative_error(u + ss.C_body @ x_ss + ss.D_body @ u_k, model.body_potential(x_step, u)) < 1e-12
            body_adv, next_adv = model.advance(x_step, u)
            assert relative_error(body_adv, model.body_potential(x_step, u)) < 1e-12
            assert relative_error(next_adv, model.step(x_step, u)) < 1e-12
            x_step = model.step(x_step, u)
            x_ss = ss.A @ x_ss + ss.B @ u_k
        assert relative_error(x_ss, x_step) < 1e-12
    # the reduced state matrix carries exactly the selected multipliers
    ss = ModalWake(wake, basis, 20).state_space()
    assert np.allclose(np.sort_complex(np.linalg.eigvals(ss.A)), np.sort_complex(basis.multipliers[:20]), atol=1e-12)


def test_direct_state_space_as_operators_matches_dense(small):
    panel, wake, _ = small
    wake_op = wake_only_system(panel, dense_limit=0)
    ss_dense, ss_op = DirectWake(wake).state_space(), DirectWake(wake_op).state_space()
    v = np.random.default_rng(7).standard_normal(wake.n_wake)
    assert np.abs(ss_op.A @ v - ss_dense.A @ v).max() < 1e-13
    assert np.abs(ss_op.C_body @ v - ss_dense.C_body @ v).max() < 1e-12


def test_frequency_response(small):
    """Transfer functions: direct (Woodbury resolvent) = dense solve; all modes = direct; z = 1 exact for any r."""
    panel, wake, basis = small
    t_ref = dense_transition(panel)
    u = body_input(panel)
    p = panel.layout.kutta_injection_matrix(panel.n_body).toarray()
    direct = DirectWake(wake)
    for omega in (0.0, 0.5, 2.0):
        z = np.exp(1j * omega * np.deg2rad(10.0))
        phi_w = np.linalg.solve(z * np.eye(wake.n_wake) - t_ref, p @ u)
        reference = u - np.linalg.solve(panel.A11, panel.A12 @ phi_w)
        assert relative_error(direct.frequency_response(z, u), reference) < 1e-10
        assert relative_error(ModalWake(wake, basis, basis.n_available).frequency_response(z, u), reference) < 1e-9
        for r in (2, 20):
            error = relative_error(ModalWake(wake, basis, r).frequency_response(z, u), reference)
            assert (error < 1e-10) if omega == 0.0 else (error > 1e-6)
    # started on the periodic orbit, a time march follows Re(transfer function z^n) exactly
    z = np.exp(0.5j * np.deg2rad(10.0))
    n = np.arange(100)
    history = np.real(z ** n)[:, None] * u[None, :]
    modal = ModalWake(wake, basis, 20)
    orbit = np.linalg.solve(z * np.eye(modal.n_modes) - modal.multipliers, modal.input_map @ u[wake.kutta_index])
    body, _ = modal.march(history, state=orbit.real)
    assert relative_error(body, np.real(modal.frequency_response(z, u)[None, :] * (z ** n)[:, None])) < 1e-10
    body, _ = direct.march(history, state=wake.harmonic_wake(z, u[wake.kutta_index]).real)
    assert relative_error(body, np.real(direct.frequency_response(z, u)[None, :] * (z ** n)[:, None])) < 1e-10


# ---------------------------------------------------------------------------------------------------------
# Tier 3: convergence with the number of modes (harmonic input, dpsi = 5 deg, up to 2/rev)
# ---------------------------------------------------------------------------------------------------------
HARMONIC_FREQUENCIES = (0.25, 0.5, 1.0, 2.0)                  # per rev
MODE_COUNTS = (4, 8, 12, 20, 40, 80, 120, 200, 300, 400)


def harmonic_errors(panel, wake, basis, n_modes_list, static_correction, dpsi_deg=5.0):
    """Max relative error of Phi_b over the second half of 6 revolutions of u^n = cos(omega n dpsi) u."""
    dpsi = np.deg2rad(dpsi_deg)
    u = body_input(panel)
    n_steps = int(round(6 * 360.0 / dpsi_deg))
    tail = slice(n_steps // 2, None)
    errors = np.zeros((len(HARMONIC_FREQUENCIES), len(n_modes_list)))
    direct = DirectWake(wake)
    for i, omega in enumerate(HARMONIC_FREQUENCIES):
        history = np.cos(omega * dpsi * np.arange(n_steps))[:, None] * u[None, :]
        body_d, _ = direct.march(history)
        for j, r in enumerate(n_modes_list):
            body_m, _ = ModalWake(wake, basis, r, static_correction=static_correction).march(history)
            errors[i, j] = relative_error(body_m[tail], body_d[tail])
    return errors


@pytest.mark.slow
def test_harmonic_error_falls_with_mode_count(five_degree):
    """MROM with static correction: algebraic convergence in r at every frequency up to 2/rev.

    The fall is not monotone mode by mode (at 1-2/rev the error rises from r = 4 to r = 12: the slowest
    |z| modes are the last-row accumulation modes and low-|arg z| ring modes, not the ones the input
    excites), so the rate is fitted, as in a mesh-convergence test, over r = 4 ... 400.
    """
    panel, wake, basis = five_degree
    counts = MODE_COUNTS + (basis.n_available,)
    errors = harmonic_errors(panel, wake, basis, counts, static_correction=True)
    assert np.all(errors[:, -1] < 1e-10)                        # all modes: the direct model
    fit_counts = np.array(MODE_COUNTS)
    for i, omega in enumerate(HARMONIC_FREQUENCIES):
        slope = np.polyfit(np.log(fit_counts), np.log(errors[i, :-1]), 1)[0]
        assert slope < -0.5, (omega, slope, errors[i])
    assert np.all(errors[:, -2] < 0.25 * errors[:, 0])          # 400 modes beat 4 modes by > 4x everywhere
    assert np.all(np.diff(errors[:, -2]) > 0.0)                 # the quasi-static correction is best at low frequency
    # without the correction the paper's r = 20 is > 2x worse up to 1/rev (at 2/rev both are near 20 %)
    uncorrected = harmonic_errors(panel, wake, basis, (20,), static_correction=False)
    assert np.all(uncorrected[:3, 0] > 2.0 * errors[:3, MODE_COUNTS.index(20)])


# ---------------------------------------------------------------------------------------------------------
# The real rotor panel system (rotorcore.aero.bem), small: 2 blades x 4 strips x 8 chordwise, 10 deg wake
# ---------------------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def real_rotor():
    """Landgrebe-wake hover rotor at 8 deg collective; last row accumulated with 1 - 1e-3.

    With the shared default 1 - 1e-4 this system has two real multipliers just above 1 (|z| = 1.0004 here,
    1.00006 at the paper's 28 x 10 panels and 5 deg): the last-row self-feedback through the body exceeds the
    1e-4 accumulation margin.  1 - 1e-3 (THEORY §5.2 allows 1e-4 to 1e-3) keeps the wake-only system stable.
    """
    from rotorcore.aero.bem import assemble_panel_system
    from rotorcore.aero.geometry import rotor_blades
    from rotorcore.aero.wake import landgrebe_hover_wake

    surface = rotor_blades(n_blades=2, n_chord=8, n_span=4, collective=np.deg2rad(8.0))
    wake_geometry = landgrebe_hover_wake(surface.te_points, thrust_coefficient=0.004, solidity=0.05,
                                         dpsi=np.deg2rad(10.0), n_revolutions=2.0)
    panel = assemble_panel_system(surface, wake_geometry, last_row_factor=1.0 - 1e-3).system
    wake = wake_only_system(panel)
    return panel, wake, wake_eigenbasis(wake, method="dense")


def test_real_rotor_wake_spectrum(real_rotor):
    panel, wake, basis = real_rotor
    t_ref = dense_transition(panel)
    assert np.abs(wake.transition_matrix() - t_ref).max() < 1e-12
    z = basis.multipliers
    assert np.abs(z).max() < 1.0
    lay = panel.layout
    g = wake.kutta_feedback.reshape(lay.n_strips, lay.n_strips, lay.n_rows)
    det_expected = (-1.0) ** (lay.n_strips * (lay.n_rows - 1)) * np.linalg.det(lay.last_row_factor * g[:, :, -2] - g[:, :, -1])
    assert np.prod(z).real == pytest.approx(det_expected, rel=1e-6)
    assert np.abs(z).min() > 0.0 and det_expected != 0.0
    assert np.abs(basis.left.T @ basis.right - np.eye(z.size)).max() < 1e-8
    shift_invert = wake_eigenbasis(wake_only_system(panel, dense_limit=0), n_modes=20, method="shift-invert")
    dense_near_one = wake_eigenbasis(wake, n_modes=20, method="dense", selection="nearest_one")
    r = shift_invert.n_kept(20)
    assert np.abs(shift_invert.multipliers[:r] - dense_near_one.multipliers[:r]).max() < 1e-9
    assert np.abs(shift_invert.left.T @ shift_invert.right - np.eye(r)).max() < 1e-8


def test_real_rotor_last_row_accumulation_margin(real_rotor):
    """With 1 - 1e-4 the real rotor's accumulated last row is unstable (|z| > 1); the estimate says so too."""
    from rotorcore.aero.discrete import DiscretePanelSystem, WakeLayout

    panel, wake, basis = real_rotor
    for factor in (1.0 - 1e-3, 1.0 - 1e-4):
        layout = WakeLayout(panel.layout.n_strips, panel.layout.n_rows, factor)
        variant = wake_only_system(DiscretePanelSystem(panel.A11, panel.A12, panel.source_influence, layout))
        z = np.linalg.eigvals(variant.transition_matrix())
        leading = np.sort(z[np.argsort(-np.abs(z))][: panel.n_kutta].real)
        predicted = np.sort(variant.last_row_multipliers().real)
        assert np.all(np.abs(predicted - leading) < 0.1 * np.abs(factor - leading))
        assert (np.abs(z).max() > 1.0) == (factor == 1.0 - 1e-4) == (predicted.max() > 1.0)


@pytest.mark.parametrize("n_modes", [4, 20])
def test_real_rotor_modal_identities(real_rotor, n_modes):
    panel, wake, basis = real_rotor
    rng = np.random.default_rng(9)
    u = body_input(panel)
    history = np.cos(np.deg2rad(10.0) * np.arange(144))[:, None] * u[None, :] + 0.1 * rng.standard_normal((144, wake.n_b))
    direct = DirectWake(wake)
    body_d, _ = direct.march(history)
    body_all, _ = ModalWake(wake, basis, basis.n_available).march(history)
    assert relative_error(body_all, body_d) < 1e-10
    t_ref = dense_transition(panel)
    p = panel.layout.kutta_injection_matrix(panel.n_body).toarray()
    phi_w = np.linalg.solve(np.eye(wake.n_wake) - t_ref, p @ u)
    phi_b = np.linalg.solve(panel.A11, panel.A11 @ u - panel.A12 @ phi_w)
    model = ModalWake(wake, basis, n_modes)
    assert relative_error(model.body_potential(model.initial(u), u), phi_b) < 1e-10


def test_real_rotor_slowest_modes_are_the_accumulated_last_row(real_rotor):
    """The largest-|z| rule (THEORY §5.2) first keeps the n_kutta modes of the accumulated last row: one per
    Kutta strip, at |z| within 3 (1 - f) of the last-row factor f, non-oscillatory, as
    ``WakeOnlySystem.last_row_multipliers`` estimates (measured 8 modes 0.99792-0.99949 here, estimate within
    7e-5; the next mode 0.930 at 0.62 per rev).  So an MROM with r <= n_kutta keeps no wake dynamics at all --
    on the paper's rotor at 28 x 10 (n_kutta = 20) the paper's MROM-4 and -20 (benchmarks/mrom_mode_content.py).
    With the oldest row dropped (f = 0) the slowest modes are the wake's own oscillatory ones."""
    panel, wake, basis = real_rotor
    f, n_k = panel.layout.last_row_factor, wake.n_kutta
    z = basis.multipliers
    assert np.all(np.abs(z[:n_k] - f) < 3.0 * (1.0 - f)) and np.all(np.abs(np.angle(z[:n_k])) < 1e-6)
    estimate = np.sort(np.abs(wake.last_row_multipliers()))
    assert np.abs(np.sort(np.abs(z[:n_k])) - estimate).max() < 2e-4
    assert np.abs(z[n_k]) < f - 0.05 and np.abs(np.angle(z[n_k])) > 0.1 * np.deg2rad(10.0)   # > 0.1 per rev
    lay = panel.layout
    dropped = DiscretePanelSystem(A11=panel.A11, A12=panel.A12, source_influence=panel.source_influence,
                                  layout=WakeLayout(lay.n_strips, lay.n_rows, 0.0))
    z0 = wake_eigenbasis(wake_only_system(dropped), method="dense").multipliers
    assert np.abs(z0[0]) < 0.95 and np.abs(np.angle(z0[0])) > 0.1 * np.deg2rad(10.0)


def test_real_rotor_mode_selection_convergence(real_rotor):
    """Harmonic response of the real rotor (dpsi = 10 deg, up to 2/rev), static correction on.

    Measured (not tuned): the paper's largest-|z| rule does not converge on this strongly non-normal T
    (the error grows from r = 20 to 400 at every frequency, fitted rates +0.38..+0.49), while the
    nearest-to-1 rule converges despite a bump at r = 40: fitted rates -1.05 / -1.03 / -0.98 / -0.83 at
    0.5 / 1 / 1.5 / 2 per rev.  (With the abrupt far-field switch of the kernels, before their C1 blend,
    the rates were -1.50 .. -1.28: a ~1e-3 change of some influence coefficients moves them that much,
    which is how sensitive the truncations of this T are.)  At r = 400 the nearest-to-1 error is 3 / 5 / 11
    / 21 % of its r = 4 value (it was below 10 % at every frequency before the blend) and 27 / 26 / 22 / 15
    times smaller than the largest-|z| error at the same r.  Both reach the direct model with all modes.
    """
    panel, wake, _ = real_rotor
    counts = (4, 20, 40, 80, 120, 200, 300, 400)
    nearest = harmonic_errors(panel, wake, wake_eigenbasis(wake, method="dense", selection="nearest_one"),
                              counts, True, dpsi_deg=10.0)
    modulus = harmonic_errors(panel, wake, wake_eigenbasis(wake, method="dense", selection="modulus"),
                              counts, True, dpsi_deg=10.0)
    for i in range(len(HARMONIC_FREQUENCIES)):
        assert np.polyfit(np.log(counts[1:]), np.log(nearest[i, 1:]), 1)[0] < -0.7
        assert np.polyfit(np.log(counts[1:]), np.log(modulus[i, 1:]), 1)[0] > 0.0
    assert np.all(nearest[:, -1] < 0.3 * nearest[:, 0])
    assert np.all(nearest[:, -1] < 0.1 * modulus[:, -1])


def test_real_rotor_orthogonal_projection(real_rotor):
    """Same invariant subspace, orthonormal basis: the retained multipliers are kept, small-r errors shrink.

    Measured (dpsi = 10 deg, nearest-to-1 modes, static correction, errors as in harmonic_errors):
    r = 40: oblique 0.98 / 2.7, orthogonal 0.19 / 0.14 at 0.5 / 2 per rev (||X_r Y_r^T|| = 2e5).
    """
    panel, wake, _ = real_rotor
    basis = wake_eigenbasis(wake, method="dense", selection="nearest_one")
    orthogonal = ModalWake(wake, basis, 40, projection="orthogonal")
    assert np.allclose(np.sort_complex(np.linalg.eigvals(orthogonal.multipliers)),
                       np.sort_complex(basis.multipliers[: basis.n_kept(40)]), atol=1e-10)
    t_ref = dense_transition(panel)
    q = orthogonal.right
    assert np.abs(q.T @ q - np.eye(q.shape[1])).max() < 1e-12
    assert np.abs(t_ref @ q - q @ orthogonal.multipliers).max() < 1e-10
    counts = (20, 40, 80)
    errors = {}
    for projection in ("oblique", "orthogonal"):
        errors[projection] = np.array([[harmonic_errors_single(panel, wake, ModalWake(wake, basis, r, projection=projection), omega)
                                        for r in counts] for omega in (0.5, 2.0)])
    assert np.all(errors["orthogonal"] < 0.3)
    assert np.all(errors["orthogonal"][:, 1] < 0.5 * errors["oblique"][:, 1])


def harmonic_errors_single(panel, wake, model, omega, dpsi_deg=10.0):
    """harmonic_errors for one model and one frequency (per rev)."""
    dpsi = np.deg2rad(dpsi_deg)
    u = body_input(panel)
    n_steps = int(round(6 * 360.0 / dpsi_deg))
    history = np.cos(omega * dpsi * np.arange(n_steps))[:, None] * u[None, :]
    body_d, _ = DirectWake(wake).march(history)
    body_m, _ = model.march(history)
    tail = slice(n_steps // 2, None)
    return relative_error(body_m[tail], body_d[tail])


# ---------------------------------------------------------------------------------------------------------
# Last-row stabilisation (rotorcore.mrom.stabilise_last_row)
# ---------------------------------------------------------------------------------------------------------
def _with_factor(panel, factor):
    layout = WakeLayout(panel.layout.n_strips, panel.layout.n_rows, factor)
    return DiscretePanelSystem(panel.A11, panel.A12, panel.source_influence, layout)


def test_shifted_solve_and_multipliers_near_one(real_rotor):
    from rotorcore.mrom import multipliers_near_one

    panel, wake, basis = real_rotor
    t_ref = dense_transition(panel)
    b = np.random.default_rng(3).standard_normal((wake.n_wake, 2))
    for z in (1.005, 0.97 * np.exp(0.4j)):
        x = wake.resolvent_solver(z)(b)
        assert np.abs(z * x - t_ref @ x - b).max() < 1e-10 * np.abs(b).max()
    # the row-shift recursion alone, against a dense solve, including a one-row wake
    for n_rows in (1, 7):
        layout = WakeLayout(3, n_rows, 0.99)
        s_h = layout.shift_matrix().toarray()
        rhs = np.random.default_rng(n_rows).standard_normal((layout.n_wake, 2))
        for z in (1.3, 0.9 * np.exp(-0.7j)):
            expected = np.linalg.solve(z * np.eye(layout.n_wake) - s_h, rhs)
            assert np.abs(layout.shift_resolve(z, rhs) - expected).max() < 1e-12
    unstable = wake_only_system(_with_factor(panel, 1.0 - 1e-4), dense_limit=0)      # |z| = 1.0004 (measured)
    z_all = np.linalg.eigvals(unstable.transition_matrix())
    z_near = multipliers_near_one(unstable)
    assert np.abs(z_near).max() == pytest.approx(np.abs(z_all).max(), abs=1e-9)
    assert np.abs(z_all).max() > 1.0


def test_stabilise_last_row_reaches_the_margin_with_the_smallest_decay(real_rotor):
    from rotorcore.mrom import stabilise_last_row

    panel, _, _ = real_rotor
    margin = 5e-4
    out = stabilise_last_row(_with_factor(panel, 1.0 - 1e-4), margin=margin)
    assert out.raised and out.initial_decay == pytest.approx(1e-4)
    z = np.linalg.eigvals(wake_only_system(out.system).transition_matrix())
    assert np.abs(z).max() <= 1.0 - margin + 1e-9
    assert np.abs(z).max() == pytest.approx(out.max_abs_multiplier, abs=1e-9)
    # not much more decay than needed: 90 % of the raise leaves the margin unmet
    lower = 1e-4 + 0.9 * (out.decay - 1e-4)
    z_lower = np.linalg.eigvals(wake_only_system(_with_factor(panel, 1.0 - lower)).transition_matrix())
    assert np.abs(z_lower).max() > 1.0 - margin
    assert out.system.A11 is panel.A11 and out.system.A12 is panel.A12        # only the bookkeeping changes
    # a system already inside the margin is returned with its own decay
    kept = stabilise_last_row(out.system, margin=margin)
    assert not kept.raised and kept.decay == pytest.approx(out.decay)
    with pytest.raises(ValueError, match="margin"):
        stabilise_last_row(panel, margin=0.0)
    with pytest.raises(ValueError, match="exceed") as failure:
        stabilise_last_row(_with_factor(panel, 1.0 - 1e-4), margin=5e-4, max_decay=2e-4)
    # |z| > 1 at the decay reached: an unstable wake, not only a margin out of reach
    assert not failure.value.stable and failure.value.max_abs_multiplier > 1.0
    assert "another reason than the accumulated last row" in str(failure.value)


def test_real_times_equals_matmul():
    """real_times (a real matrix times a complex one through its real view) is a @ b, for vectors,
    matrices, non-contiguous and real right-hand sides."""
    from rotorcore.mrom import real_times
    rng = np.random.default_rng(4)
    a = rng.standard_normal((5, 7))
    vec = rng.standard_normal(7) + 1j * rng.standard_normal(7)
    mat = rng.standard_normal((7, 3)) + 1j * rng.standard_normal((7, 3))
    strided = (rng.standard_normal((3, 7)) + 1j * rng.standard_normal((3, 7))).T
    for b in (vec, mat, strided, mat.real.copy()):
        got = real_times(a, b)
        assert got.shape == (a @ b).shape and got.dtype == (a @ b).dtype
        np.testing.assert_allclose(got, a @ b, rtol=1e-14, atol=1e-14)
