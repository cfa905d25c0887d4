"""The leading wake eigenmodes without the full eigendecomposition (rotorcore.mrom_resolvent), against the
dense basis of rotorcore.mrom on the small real rotor of tests/test_mrom.py."""

from __future__ import annotations

import numpy as np
import pytest

from rotorcore.mrom import ModalWake
from rotorcore.mrom_resolvent import resolvent_eigenbasis
from test_mrom import body_input, dense_transition, real_rotor, relative_error  # noqa: F401  (fixture)

# ---------------------------------------------------------------------------------------------------------
def _march_history(wake, panel, n_steps=144, seed=11):
    rng = np.random.default_rng(seed)
    u = body_input(panel)
    return (np.cos(np.deg2rad(10.0) * np.arange(n_steps))[:, None] * u[None, :]
            + 0.1 * rng.standard_normal((n_steps, wake.n_b)))


@pytest.mark.parametrize("n_modes", [4, 20])
def test_resolvent_basis_equals_the_dense_leading_modes(real_rotor, n_modes):
    panel, wake, dense = real_rotor
    fast = resolvent_eigenbasis(wake, n_modes)
    assert fast.method == "resolvent"
    r = fast.n_kept(n_modes)
    assert r == dense.n_kept(n_modes) == fast.n_available
    assert np.abs(fast.multipliers - dense.multipliers[:r]).max() < 1e-12
    t_ref = dense_transition(panel)
    x, y, z = fast.right, fast.left, fast.multipliers
    assert np.abs(y.T @ x - np.eye(r)).max() < 1e-10
    assert (np.linalg.norm(t_ref @ x - x * z, axis=0) / np.linalg.norm(x, axis=0)).max() < 1e-12
    assert (np.linalg.norm(y.T @ t_ref - z[:, None] * y.T, axis=1) / np.linalg.norm(y, axis=0)).max() < 1e-10
    history = _march_history(wake, panel)
    body_dense, _ = ModalWake(wake, dense, n_modes).march(history)
    body_fast, _ = ModalWake(wake, fast, n_modes).march(history)
    assert relative_error(body_fast, body_dense) < 1e-9


def test_resolvent_basis_resolves_an_exactly_repeated_multiplier(real_rotor):
    """With the accumulated rows cut off from the Kutta feedback, f = last_row_factor is a multiplier of T
    n_strips times over (eigenvectors: the last rows).  One vector per mode by inverse iteration would return
    the same vector n_strips times; the cluster's invariant subspace gives n_strips independent ones."""
    from dataclasses import replace

    panel, wake, _ = real_rotor
    lay = panel.layout
    feedback = wake.kutta_feedback.copy()
    feedback[:, lay.n_rows - 1::lay.n_rows] = 0.0
    cut = replace(wake, kutta_feedback=feedback, transition_dense=None)
    f = lay.last_row_factor
    z_all = np.linalg.eigvals(cut.transition_matrix())
    assert np.sum(np.abs(z_all - f) < 1e-12) == lay.n_strips and np.abs(z_all).max() == pytest.approx(f)
    fast = resolvent_eigenbasis(cut, lay.n_strips)
    assert fast.method == "resolvent" and fast.n_available == lay.n_strips
    assert np.abs(fast.multipliers - f).max() < 1e-12
    x = fast.right.real
    assert np.linalg.svd(x, compute_uv=False)[-1] > 0.1                    # independent (unit columns)
    last = np.arange(lay.n_strips) * lay.n_rows + lay.n_rows - 1
    assert np.abs(np.delete(x, last, axis=0)).max() < 1e-10                # the last rows, exactly
    assert np.abs(fast.left.T @ fast.right - np.eye(lay.n_strips)).max() < 1e-10


def test_resolvent_basis_falls_back_to_the_dense_decomposition(real_rotor, monkeypatch):
    import rotorcore.mrom_resolvent as fast

    panel, wake, dense = real_rotor
    def singular(*args, **kwargs):
        raise np.linalg.LinAlgError("Singular matrix")

    r = dense.n_kept(20)
    for unresolved in (lambda *args, **kwargs: None, singular):
        monkeypatch.setattr(fast, "_resolvent_modes", unresolved)
        basis = resolvent_eigenbasis(wake, 20)
        assert basis.method == "dense" and basis.n_available == r
        assert np.array_equal(basis.multipliers, dense.multipliers[:r])


def test_a_round_off_pair_of_nearly_equal_real_multipliers_comes_back_as_two_real_modes():
    """Two real multipliers equal to round-off can come out of eig as a conjugate pair with Im z ~ 1e-12 (seen
    in the last-row cluster of the paper's rotor at 8 deg).  The Rayleigh-Ritz step returns them as two real
    modes spanning the same invariant subspace; a genuine pair (Im z above the tolerance) stays a pair."""
    from rotorcore.mrom_resolvent import _ritz

    rng = np.random.default_rng(4)
    q = np.linalg.qr(rng.standard_normal((6, 6)))[0]
    for eps, pair_kept in ((1e-12, False), (1e-3, True)):
        block = np.array([[0.999, eps], [-eps, 0.999]])          # multipliers 0.999 +- i eps
        t = q @ la_block_diag(block, np.diag([0.5, 0.4, 0.3, 0.2])) @ q.T
        x, y = q[:, :2], q[:, :2]                                 # the exact invariant subspace, both sides
        z, right, left, residual = _ritz(_DenseWake(t), x, y, real_tol=1e-10)
        assert np.abs(left.T @ right - np.eye(2)).max() < 1e-12
        if pair_kept:
            assert np.allclose(np.sort(z.imag), [-1e-3, 1e-3]) and residual < 1e-13
        else:
            assert np.all(z.imag == 0.0) and np.allclose(z.real, 0.999, rtol=0.0, atol=1e-14)
            assert np.abs(right.imag).max() == 0.0 and np.abs(left.imag).max() == 0.0
            assert np.linalg.svd(right, compute_uv=False)[-1] > 0.5 and residual < 1e-11


@pytest.mark.parametrize("n_blades", [2, 3, 4])
def test_blade_symmetric_multipliers_are_the_eigenvalues_of_t(n_blades):
    """T of a rotor with identical, evenly spaced blades is block circulant over the blades (blade-major
    vectors): its eigenvalues are those of the blade-phasing blocks (collective, cos/sin pairs, alternating).
    An asymmetric T (one blade-to-blade block changed) is refused."""
    from rotorcore.mrom_resolvent import blade_symmetric_multipliers

    rng = np.random.default_rng(n_blades)
    m = 7
    shift = np.roll(np.eye(n_blades), 1, axis=0)
    t = sum(np.kron(np.linalg.matrix_power(shift, k), rng.standard_normal((m, m)) / (1.0 + k))
            for k in range(n_blades))
    z_full = np.linalg.eigvals(t)
    z = blade_symmetric_multipliers(t, n_blades)
    assert z is not None and z.size == z_full.size
    distance = np.abs(z_full[:, None] - z[None, :])
    assert distance.min(axis=1).max() < 1e-10 and distance.min(axis=0).max() < 1e-10
    t_asym = t.copy()
    t_asym[:m, m:2 * m] += 1e-6
    assert blade_symmetric_multipliers(t_asym, n_blades) is None
    assert blade_symmetric_multipliers(t, 1) is None and blade_symmetric_multipliers(t[:-1, :-1], n_blades) is None


def test_resolvent_basis_from_the_blade_phasing_blocks(real_rotor):
    """The two-bladed real rotor: multipliers from its collective and differential blocks, the same basis as
    from the whole T."""
    from rotorcore.mrom_resolvent import blade_symmetric_multipliers

    panel, wake, dense = real_rotor
    z_full = np.linalg.eigvals(wake.transition_matrix())
    z = blade_symmetric_multipliers(wake.transition_matrix(), 2)
    assert z is not None and z.size == z_full.size
    # the whole spectrum within 1e-9 (1.6e-10 measured: the inner multipliers of a delay line are
    # ill-conditioned), the leading ones the bases use to round-off
    assert np.abs(z_full[:, None] - z[None, :]).min(axis=1).max() < 1e-9
    lead = z_full[np.argsort(-np.abs(z_full))[:40]]
    assert np.abs(lead[:, None] - z[None, :]).min(axis=1).max() < 1e-12
    for n_modes in (4, 20):
        blocks = resolvent_eigenbasis(wake, n_modes, n_blades=2)
        whole = resolvent_eigenbasis(wake, n_modes)
        assert blocks.method == whole.method == "resolvent"
        assert blocks.n_available == whole.n_available == dense.n_kept(n_modes)
        assert np.abs(blocks.multipliers - whole.multipliers).max() < 1e-12
        assert np.abs(blocks.multipliers - dense.multipliers[:blocks.n_available]).max() < 1e-12


class _DenseWake:
    """A wake-only stand-in with a dense T (what ``_ritz`` uses of a WakeOnlySystem)."""

    def __init__(self, t):
        self.t = t

    def apply(self, x):
        return self.t @ x

    def apply_transpose(self, y):
        return self.t.T @ y


def la_block_diag(*blocks):
    from scipy.linalg import block_diag

    return block_diag(*blocks)


def test_a_round_off_pair_is_checked_on_its_invariant_subspace():
    """A non-normal 2 x 2 block [[a, b1], [-b2, a]] has the pair a +- i sqrt(b1 b2) (here 1e-11, a round-off
    pair) with the real and imaginary parts of its vector 1000 times apart in norm.  The two real modes of the
    conversion span the exact invariant subspace; their residual with the dropped Im z, b ||Re v|| / ||Im v||,
    would be 1e-8 and is not an inaccuracy: the residual reported is that of the Ritz pairs (as seen at 13, 14
    and 19 deg on the paper's rotor, where it sent the basis to the dense fallback)."""
    from rotorcore.mrom_resolvent import _ritz

    rng = np.random.default_rng(5)
    q = np.linalg.qr(rng.standard_normal((6, 6)))[0]
    block = np.array([[0.999, 1e-8], [-1e-14, 0.999]])
    t = q @ la_block_diag(block, np.diag([0.5, 0.4, 0.3, 0.2])) @ q.T
    x, y = q[:, :2], q[:, :2]
    z, right, left, residual = _ritz(_DenseWake(t), x, y, real_tol=1e-10)
    assert np.all(z.imag == 0.0) and np.abs(right.imag).max() == 0.0
    assert np.linalg.svd(right, compute_uv=False)[-1] > 1e-4          # two independent real modes
    basis = np.linalg.qr(right)[0]                                      # spanning the invariant subspace
    assert np.linalg.norm(t @ basis - basis @ (basis.T @ t @ basis)) < 1e-14
    assert np.abs(left.T @ right - np.eye(2)).max() < 1e-10
    assert residual < 1e-14
    converted = (np.linalg.norm(t @ right - right * z.real, axis=0)).max()
    assert converted > 1e-10                     # what the converted vectors alone would have reported


def test_a_wider_cluster_tolerance_is_tried_before_the_dense_fallback(real_rotor, monkeypatch):
    """If the modes do not resolve with clusters at 1e-8 (two clusters closer than their vectors tell apart),
    the same multipliers are clustered at 1e-7, then 1e-6, before the dense decomposition is used."""
    import rotorcore.mrom_resolvent as fast

    import inspect

    panel, wake, dense = real_rotor
    tried = []
    real = fast._modes_for_clusters
    signature = inspect.signature(real)

    def cluster_tol(*args, **kwargs):
        return signature.bind(*args, **kwargs).arguments["cluster_tol"]

    def fails_at_the_first(*args, **kwargs):
        tried.append(cluster_tol(*args, **kwargs))
        return None if tried[-1] < 1e-7 else real(*args, **kwargs)

    monkeypatch.setattr(fast, "_modes_for_clusters", fails_at_the_first)
    basis = fast.resolvent_eigenbasis(wake, 20)
    assert tried == [1e-8, 1e-7] and basis.method == "resolvent"
    r = dense.n_kept(20)
    assert np.abs(basis.multipliers - dense.multipliers[:r]).max() < 1e-12
    tried.clear()
    monkeypatch.setattr(fast, "_modes_for_clusters", lambda *a, **k: tried.append(cluster_tol(*a, **k)))
    assert fast.resolvent_eigenbasis(wake, 20).method == "dense" and tried == [1e-8, 1e-7, 1e-6]
