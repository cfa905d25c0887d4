"""Band-limited balanced wake (rotorcore.mrom_band): the quadrature gramians, the projection, and on a coarse
blade the generalised-force and sectional-lift errors against the direct wake falling with the state count."""

import math

import numpy as np
import pytest
import scipy.linalg as la

from rotorcore.aeroelastic3d import linearize_panel, modal_wake_space, solve_panel_equilibrium
from rotorcore.mrom import DirectWake
from rotorcore.mrom_balanced import _stein
from rotorcore.mrom_band import aeroelastic_ports, band_balanced_basis, band_gramian_factors, band_limited_basis


def test_full_band_quadrature_gramians_are_the_stein_gramians():
    """theta_max = pi: the band-limited gramians are the ordinary ones (T P T^T + B B^T = P), to quadrature
    accuracy, which converges exponentially with the node count (measured 6e-3 / 4e-5 / 1e-9 / 5e-15 at 16 / 32 /
    64 / 128 nodes, poles at |z| = 0.8); a half band gives a smaller P (the difference is positive semi-definite)."""
    rng = np.random.default_rng(5)
    n = 30
    t = rng.standard_normal((n, n))
    t *= 0.8 / np.abs(la.eigvals(t)).max()
    b, c = rng.standard_normal((n, 3)), rng.standard_normal((2, n))
    p_exact, q_exact = _stein(t, b @ b.T), _stein(t.T, c.T @ c)
    errs = []
    for nodes in (16, 32, 64, 128):
        lp, lq = band_gramian_factors(t, b, c, math.pi, nodes)
        errs.append(max(np.linalg.norm(lp @ lp.T - p_exact) / np.linalg.norm(p_exact),
                        np.linalg.norm(lq @ lq.T - q_exact) / np.linalg.norm(q_exact)))
    assert errs[-1] < 1e-13 and errs[0] > errs[1] > errs[2] > errs[3]
    lp_half, _ = band_gramian_factors(t, b, c, 0.5 * math.pi, 64)
    assert np.linalg.eigvalsh(p_exact - lp_half @ lp_half.T).min() > -1e-10


@pytest.fixture(scope="module")
def chain(coarse_flutter_case):
    """The flutter_boundary rotor at 10 deg, coarse: 12 x 6 panels, 15 deg step (Nyquist 12 per rev)."""
    params, blade, aero, q0 = coarse_flutter_case(n_chord=12, dpsi_deg=15.0, pitch_deg=10.0)
    peq = solve_panel_equilibrium(blade, aero, initial=q0)
    return params, blade, linearize_panel(blade, aero, peq)


def _errors(lin, blade, space, k):
    """(generalised-force, max-over-strips sectional-lift) relative errors of the wake-dependent loads for unit
    harmonic pitch (first torsion coordinate) at k per rev, reduced ``space`` vs the direct wake."""
    loads, dpsi = lin.loads, lin.dpsi
    q = np.zeros(blade.n_dof)
    q[blade.torsion_slice.start] = 1.0
    z = np.exp(1j * k * dpsi)
    u = loads.a11_solve((loads.rhs_q + 1j * k * loads.rhs_y) @ q)
    force = loads.force_phi + (z - 1.0) / dpsi * loads.force_phi_rate
    lift = loads.strip_lift_phi + (z - 1.0) / dpsi * loads.strip_lift_phi_rate
    phi_d = DirectWake(lin.wake).frequency_response(z, u)
    u_k = u[space.kutta_index]
    phi_r = u + space.C_body @ np.linalg.solve(z * np.eye(space.A.shape[0]) - space.A, space.B @ u_k) \
        + space.D_body @ u_k
    return (np.linalg.norm(force @ (phi_r - phi_d)) / np.linalg.norm(force @ phi_d),
            np.abs(lift @ (phi_r - phi_d)).max() / np.abs(lift @ phi_d).max())


def test_band_balanced_wake_converges_to_the_direct_loads_and_stays_stable(chain):
    """Errors at 0.5 / 1 / 2 per rev fall with the state count; every reduced multiplier is inside the unit
    circle; the biorthogonality of the balanced projection holds.  Measured on this coarse blade (12 x 6, 15 deg,
    2 revolutions = 48 rows, 576 wake unknowns; band 4 per rev): max force / lift error 4 states 0.44 / 0.59,
    8 states 0.027 / 0.077, 24 states 2.6e-4 / 5.0e-3 (the lift is not a balanced output)."""
    params, blade, lin = chain
    basis = band_balanced_basis(lin, 24, 4.0, n_blades=params.n_blades)
    assert np.allclose(basis.left.T @ basis.right, np.eye(basis.n_available), atol=1e-8)
    worst = []
    for n in (4, 8, 24):
        space = modal_wake_space(lin, basis, n, static_correction=True)
        assert np.abs(la.eigvals(space.A)).max() < 1.0
        assert basis.radius(n) == pytest.approx(np.abs(la.eigvals(space.A)).max(), abs=1e-12)
        worst.append(max(max(_errors(lin, blade, space, k)) for k in (0.5, 1.0, 2.0)))
    assert worst[0] > worst[1] > worst[2]
    assert worst[2] < 1e-2


def test_static_correction_keeps_the_steady_wake_exact_for_any_state_count(chain):
    params, blade, lin = chain
    basis = band_balanced_basis(lin, 8, 4.0, n_blades=params.n_blades)
    w = lin.wake
    u_k = np.random.default_rng(2).standard_normal(w.n_kutta)
    steady = w.static_solve(w.kutta_injection.toarray() @ u_k)
    for n in (2, 8):
        space = modal_wake_space(lin, basis, n, static_correction=True)
        x = np.linalg.solve(np.eye(space.A.shape[0]) - space.A, space.B @ u_k)
        assert np.linalg.norm(space.C_wake @ x + space.D_wake @ u_k - steady) < 1e-9 * np.linalg.norm(steady)


def test_ports_are_the_blade_inputs_and_generalised_forces(chain):
    """B = [U_q, W U_y] (n_kutta, 2 n_dof), C = [F_phi; W F_phi'] C_body (2 n_dof, n_wake)."""
    _, blade, lin = chain
    b, c = aeroelastic_ports(lin, 4.0)
    n = blade.n_dof
    assert b.shape == (lin.wake.n_kutta, 2 * n) and c.shape == (2 * n, lin.wake.n_wake)
    phi = np.random.default_rng(1).standard_normal(lin.wake.n_wake)
    body = -lin.wake.body_from_wake(phi)
    assert np.allclose(c[:n] @ phi, lin.loads.force_phi @ body)
    assert np.allclose(c[n:] @ phi, 4.0 * lin.loads.force_phi_rate @ body)
    assert np.allclose(b[:, :n], lin.loads.a11_solve(lin.loads.rhs_q)[lin.wake.kutta_index])
    assert np.allclose(b[:, n:], 4.0 * lin.loads.a11_solve(lin.loads.rhs_y)[lin.wake.kutta_index])


def test_bad_band_or_nodes_are_refused_with_the_reason(chain, monkeypatch):
    import rotorcore.mrom_band as mband

    params, _, lin = chain
    with pytest.raises(ValueError, match="Nyquist"):
        band_balanced_basis(lin, 8, 13.0, n_blades=params.n_blades)          # 15 deg step: Nyquist 12 per rev
    with pytest.raises(ValueError, match="positive"):
        band_balanced_basis(lin, 8, 0.0, n_blades=params.n_blades)
    b, c = aeroelastic_ports(lin, 1.0)
    with pytest.raises(ValueError, match="nodes"):
        band_limited_basis(lin.wake, b, c, 0.5, 4, nodes=1)
    with pytest.raises(ValueError, match="n_kutta"):
        band_limited_basis(lin.wake, b[:-1], c, 0.5, 4)
    monkeypatch.setattr(mband, "DENSE_BAND_LIMIT", 10)
    with pytest.raises(ValueError, match="dense"):
        band_limited_basis(lin.wake, b, c, 0.5, 4, n_blades=params.n_blades, phasing="collective")
