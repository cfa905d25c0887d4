"""Balanced truncation of the wake-only system (rotorcore.mrom_balanced) on the small real rotor panel
system (2 blades x 4 strips x 8 chordwise, 10 deg wake step, two revolutions: n_wake = 288)."""

import numpy as np
import pytest
import scipy.linalg as la

from rotorcore.mrom import DirectWake, ModalWake, wake_eigenbasis, wake_only_system
from rotorcore.mrom_balanced import _RowSplit, _products, _stein, _stein_pair, balanced_basis, phasing_subspace


@pytest.fixture(scope="module")
def rotor():
    from rotorcore.aero.bem import assemble_panel_system
    from rotorcore.aero.geometry import rotor_blades
    from rotorcore.aero.wake import landgrebe_hover_wake

    surface = rotor_blades(n_blades=2, n_chord=8, n_span=4, collective=np.deg2rad(8.0))
    geometry = landgrebe_hover_wake(surface.te_points, thrust_coefficient=0.004, solidity=0.05,
                                    dpsi=np.deg2rad(10.0), n_revolutions=2.0)
    model = assemble_panel_system(surface, geometry, last_row_factor=1.0 - 1e-3)
    wake = wake_only_system(model.system)
    radius = np.hypot(model.panels.centroids[:, 0], model.panels.centroids[:, 1])
    sigma = model.panels.normals[:, 2] * radius          # flap-like source distribution, the same on both blades
    u = wake.body_input(model.system.body_rhs(sigma))
    return model, wake, u


def test_stein_solution_matches_scipy():
    rng = np.random.default_rng(1)
    a = rng.standard_normal((30, 30))
    a *= 0.97 / np.abs(la.eigvals(a)).max()
    q = rng.standard_normal((30, 3))
    q = q @ q.T
    np.testing.assert_allclose(_stein(a, q), la.solve_discrete_lyapunov(a, q), rtol=1e-9, atol=1e-11)
    with pytest.raises(ValueError, match="did not converge"):
        _stein(1.01 * a / 0.97, q)


def test_stein_pair_shares_the_powers():
    """Both gramians at once (the squared powers of a shared): P = a P a^T + q_r, Q = a^T Q a + q_o against
    scipy, each alone when the other is None, and a divergence is reported."""
    rng = np.random.default_rng(2)
    a = rng.standard_normal((30, 30))
    a *= 0.99 / np.abs(la.eigvals(a)).max()
    b, c = rng.standard_normal((30, 2)), rng.standard_normal((4, 30))
    p, q = _stein_pair(a, b @ b.T, c.T @ c)
    np.testing.assert_allclose(p, la.solve_discrete_lyapunov(a, b @ b.T), rtol=1e-9, atol=1e-11)
    np.testing.assert_allclose(q, la.solve_discrete_lyapunov(a.T, c.T @ c), rtol=1e-9, atol=1e-11)
    assert _stein_pair(a, None, c.T @ c)[0] is None
    np.testing.assert_array_equal(_stein_pair(a, None, c.T @ c)[1], q)
    with pytest.raises(ValueError, match="did not converge"):
        _stein_pair(1.02 * a, b @ b.T, c.T @ c)


def _delay_line(n: int = 320, n_dense: int = 8, radius: float = 0.995, seed: int = 3) -> np.ndarray:
    """A wake-like transition: each row convects to the next, the last accumulates (decay 1e-3), and n_dense
    dense 'Kutta' rows on top feed the whole state back; scaled to spectral radius ``radius``."""
    rng = np.random.default_rng(seed)
    a = np.zeros((n, n))
    a[np.arange(n_dense, n), np.arange(n - n_dense)] = 1.0
    a[n - 1, n - 1] = 1.0 - 1e-3
    a[:n_dense] = 0.02 * rng.standard_normal((n_dense, n))
    return a * (radius / np.abs(la.eigvals(a)).max())


def test_row_split_products_equal_the_dense_ones():
    """The split is taken on the side with the dense rows (T itself; T^T has dense columns) and both products
    are the dense ones to rounding; a dense matrix gets the plain products."""
    a = _delay_line()
    y = np.random.default_rng(4).standard_normal((a.shape[0], 7))
    for m in (a, a.T, a @ a):
        left, left_t = _products(m, 1 / 16)
        assert isinstance(getattr(left, "__self__", None), _RowSplit)
        np.testing.assert_allclose(left(y), m @ y, rtol=1e-13, atol=1e-15)
        np.testing.assert_allclose(left_t(y), m.T @ y, rtol=1e-13, atol=1e-15)
    split = _RowSplit(a, a.shape[0] // 16)
    assert split.dense_rows.tolist() == list(range(8))            # the Kutta rows, nothing else
    left, _ = _products(np.random.default_rng(5).standard_normal((40, 40)), 1 / 16)
    assert not isinstance(getattr(left, "__self__", None), _RowSplit)


def test_stein_pair_with_row_split_products_equals_the_dense_iteration():
    """On a wake-like delay line the row-split Smith iteration gives the dense one's gramians to rounding
    (and scipy's), and still reports a divergence."""
    a = _delay_line()
    rng = np.random.default_rng(6)
    b, c = np.zeros((a.shape[0], 8)), rng.standard_normal((5, a.shape[0]))
    b[:8] = np.eye(8)                                              # Kutta input into the first rows
    split = _stein_pair(a, b @ b.T, c.T @ c)
    dense = _stein_pair(a, b @ b.T, c.T @ c, sparse_fraction=0.0)
    for x, y in zip(split, dense):
        np.testing.assert_allclose(x, y, rtol=0, atol=1e-13 * np.abs(y).max())
    np.testing.assert_allclose(split[0], la.solve_discrete_lyapunov(a, b @ b.T), rtol=1e-8, atol=1e-10)
    np.testing.assert_allclose(split[1], la.solve_discrete_lyapunov(a.T, c.T @ c), rtol=1e-8, atol=1e-10)
    with pytest.raises(ValueError, match="did not converge"):
        _stein_pair(1.01 * a / 0.995, b @ b.T, c.T @ c)


def test_phasing_subspace_is_orthonormal_and_blade_major():
    e = phasing_subspace(3, 4, "collective")
    np.testing.assert_allclose(e.T @ e, np.eye(4), atol=1e-15)
    np.testing.assert_allclose(e[:4], e[8:], atol=0)
    d = phasing_subspace(2, 4, "differential")
    np.testing.assert_allclose(d[:4], -d[4:], atol=0)
    with pytest.raises(ValueError, match="2 blades"):
        phasing_subspace(3, 4, "differential")
    with pytest.raises(ValueError, match="phasing"):
        phasing_subspace(2, 4, "sideways")


def test_full_balanced_basis_is_exact_and_biorthogonal(rotor):
    """Every direction kept: W^T V = I and the frequency response equals the direct wake's (collective
    input, collective subspace: exact because the rotor's symmetry keeps the subspace invariant)."""
    model, wake, u = rotor
    basis = balanced_basis(wake, n_blades=2, phasing="collective")
    # directions of the collective subspace (288) that are not reachable or not visible (gramian
    # eigenvalues below 1e-14 of the largest, here 10) carry no Hankel value and are dropped
    assert 0.9 * (wake.n_wake // 2) < basis.hankel.size <= wake.n_wake // 2
    assert basis.n_available == int(np.sum(basis.hankel > 1e-12 * basis.hankel[0]))
    np.testing.assert_allclose(basis.left.T @ basis.right, np.eye(basis.n_available), atol=1e-8)
    assert np.all(np.diff(basis.hankel) <= 1e-12 * basis.hankel[0])
    direct = DirectWake(wake)
    full = ModalWake(wake, basis, basis.n_available, static_correction=False)
    for omega in (0.0, 0.5, 2.0):
        z = np.exp(1j * omega * np.deg2rad(10.0))
        ref = direct.frequency_response(z, u)
        assert np.abs(full.frequency_response(z, u) - ref).max() < 1e-8 * np.abs(ref).max()


def test_static_correction_is_exact_at_steady_state(rotor):
    model, wake, u = rotor
    basis = balanced_basis(wake, 12, n_blades=2, phasing="collective")
    ref = DirectWake(wake).frequency_response(1.0, u)
    for r in (2, 6, 12):
        m = ModalWake(wake, basis, r, static_correction=True)
        assert np.abs(m.frequency_response(1.0, u) - ref).max() < 1e-10 * np.abs(ref).max()


def test_error_within_the_hankel_bound_and_better_than_eigenmodes(rotor):
    """Without static correction the body-potential error over the unit circle stays below
    2 (sigma_{r+1} + ...) times the input size (the balanced-truncation bound); and at r = 8 the balanced
    model (static correction) is closer to the direct wake than the paper's largest-|z| eigenmodes for
    harmonic input at 0.5, 1 and 2/rev.  Measured (max error of the wake-induced body potential over its
    max): balanced 0.48 / 0.52 / 0.82, eigenmodes 1.58 / 2.11 / 1.44 -- on this coarse system neither is
    accurate at r = 8 (r = 32: 0.10-0.17 vs 0.69-4.7), so the test asserts the ranking only."""
    model, wake, u = rotor
    basis = balanced_basis(wake, n_blades=2, phasing="collective")
    eig = wake_eigenbasis(wake, method="dense")
    direct = DirectWake(wake)
    u_k = np.linalg.norm(wake.kutta_input(u))
    worst_bt, worst_eig = 0.0, 0.0
    for r in (4, 8, 16):
        m = ModalWake(wake, basis, r, static_correction=False)
        for omega in np.linspace(0.0, 18.0, 37):        # up to the Nyquist rate of the 10 deg step
            z = np.exp(1j * omega * np.deg2rad(10.0))
            err = np.linalg.norm(m.frequency_response(z, u) - direct.frequency_response(z, u))
            assert err <= basis.error_bound(r) * u_k * (1 + 1e-6), (r, omega)
    bt8 = ModalWake(wake, basis, 8, static_correction=True)
    eig8 = ModalWake(wake, eig, 8, static_correction=True)
    for omega in (0.5, 1.0, 2.0):
        z = np.exp(1j * omega * np.deg2rad(10.0))
        ref = direct.frequency_response(z, u) - u
        scale = np.abs(ref).max()
        worst_bt = max(worst_bt, np.abs(bt8.frequency_response(z, u) - u - ref).max() / scale)
        worst_eig = max(worst_eig, np.abs(eig8.frequency_response(z, u) - u - ref).max() / scale)
    assert worst_bt < 0.5 * worst_eig, (worst_bt, worst_eig)


def test_unstable_wake_is_balanced_after_scaling(rotor):
    """The same rotor with the shared 1 - 1e-4 last row has multipliers just above 1 (tests/test_mrom.py):
    the gramians of T do not exist, those of T / gamma do; the basis is still exact with every direction."""
    from rotorcore.aero.bem import assemble_panel_system
    from rotorcore.aero.geometry import rotor_blades
    from rotorcore.aero.wake import landgrebe_hover_wake

    surface = rotor_blades(n_blades=2, n_chord=8, n_span=4, collective=np.deg2rad(8.0))
    geometry = landgrebe_hover_wake(surface.te_points, thrust_coefficient=0.004, solidity=0.05,
                                    dpsi=np.deg2rad(10.0), n_revolutions=2.0)
    model = assemble_panel_system(surface, geometry, last_row_factor=1.0 - 1e-4)
    wake = wake_only_system(model.system)
    _, _, u = rotor
    with pytest.raises(ValueError, match="did not converge"):
        _stein(wake.transition_matrix(), np.eye(wake.n_wake))
    basis = balanced_basis(wake, n_blades=2, phasing="collective")
    assert basis.spectral_radius > 1.0 and basis.scale == pytest.approx(basis.spectral_radius / (1 - 1e-3))
    u = wake.body_input(model.system.body_rhs(model.panels.normals[:, 2]))
    full = ModalWake(wake, basis, basis.n_available, static_correction=True)
    for omega in (0.5, 2.0):
        z = np.exp(1j * omega * np.deg2rad(10.0))
        ref = DirectWake(wake).frequency_response(z, u)
        # (measured 1.6e-7: the directions below the 1e-12 Hankel / 1e-14 gramian cut-offs are dropped)
        assert np.abs(full.frequency_response(z, u) - ref).max() < 1e-6 * np.abs(ref).max()
    stable = balanced_basis(rotor[1], n_blades=2, phasing="collective")
    assert stable.scale == 1.0 and stable.spectral_radius < 1.0


@pytest.mark.parametrize("phasing, n_blades", [("collective", 3), ("differential", 2), (None, 2)])
def test_phasing_restrict_equals_products_with_the_subspace(phasing, n_blades):
    """The block sums of phasing_restrict are E^T M E, E^T M and M E with E = phasing_subspace."""
    from rotorcore.mrom_balanced import phasing_restrict
    rng = np.random.default_rng(5)
    m = rng.standard_normal((4 * n_blades, 6 * n_blades))
    e_r = phasing_subspace(n_blades, 4, phasing)
    e_c = phasing_subspace(n_blades, 6, phasing)
    if phasing is None:
        assert phasing_restrict(m, n_blades, phasing) is not None
        np.testing.assert_array_equal(phasing_restrict(m, n_blades, phasing), m)
        return
    np.testing.assert_allclose(phasing_restrict(m, n_blades, phasing), e_r.T @ m @ e_c, rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(phasing_restrict(m, n_blades, phasing, columns=False), e_r.T @ m, rtol=1e-14,
                               atol=1e-15)
    np.testing.assert_allclose(phasing_restrict(m, n_blades, phasing, rows=False), m @ e_c, rtol=1e-14, atol=1e-15)
