"""Audit tests for rotorcore.aero.strip_unsteady: the Kutta-Joukowski direction of the circulatory load, the
quasi-steady limit of Loewy's function, and the Loewy p-k root with the module's documented wake spacing and
phase (THEORY.md §3.1; module docstring)."""

import math

import numpy as np
import pytest

from rotorcore import BladeModel, RotorParameters, StripTheory, eigenanalysis, linearize, solve_equilibrium
from rotorcore.aero import strip_unsteady as su

P = RotorParameters(omega_v=1.5, omega_w=1.15, omega_phi=5.0)


def test_circulatory_load_is_perpendicular_to_the_relative_velocity():
    """Changing the bound circulation Gamma changes (L_v, L_w) by g dGamma (-u_P, u_T): perpendicular to the
    section velocity (u_T, u_P), of size g |dGamma| |u|, and leaves the (non-circulatory) moment alone."""
    blade = BladeModel(P, n_lag=2, n_flap=2, n_torsion=2)
    strip = StripTheory(P)
    rng = np.random.default_rng(7)
    q, qd = 0.05 * rng.standard_normal(blade.n_dof), 0.05 * rng.standard_normal(blade.n_dof)
    pitch, lam = math.radians(9.0), 0.045
    kin = blade.kinematics(q, qd)
    u_t = blade.x + kin.v_dot + kin.v * kin.v1
    u_p = lam + kin.w_dot + kin.v * kin.w1
    g1 = rng.standard_normal(blade.x.size)
    g2 = rng.standard_normal(blade.x.size)
    a = su.circulation_loads(strip, blade, pitch, lam, q, qd, gamma=g1)
    b = su.circulation_loads(strip, blade, pitch, lam, q, qd, gamma=g2)
    dv, dw = a[0] - b[0], a[1] - b[1]
    g = P.lock_number / 6.0
    np.testing.assert_allclose(dv * u_t + dw * u_p, 0.0, atol=1e-12)
    np.testing.assert_allclose(np.hypot(dv, dw), g * np.abs(g1 - g2) * np.hypot(u_t, u_p), rtol=1e-12)
    np.testing.assert_allclose(a[2], b[2], rtol=0, atol=0)


@pytest.mark.parametrize("h, alpha", [(3.0, 2.0), (0.5, 1.0), (10.0, 5.0)])
def test_loewy_quasi_steady_limit_is_a_lagging_inflow(h, alpha):
    """k -> 0 with layer spacing h semichords and layer phase alpha k (time between layers fixed):
    C' -> (h + i alpha) / (h + i alpha + pi), the lift deficiency of an inflow that lags the lift with time
    constant alpha / h (Im C' > 0 for exp(+i omega t), like (1 + i w tau) / (1 + g + i w tau)); the deficiency
    h / (h + pi) of the steady returning wake at zero frequency."""
    k = 1e-6
    got = su.loewy(k, k * h, k * alpha)
    expected = (h + 1j * alpha) / (h + 1j * alpha + math.pi)
    assert abs(got - expected) < 1e-4
    assert got.imag > 0
    assert abs(su.loewy(k, k * h, 0.0) - h / (h + math.pi)) < 1e-4


@pytest.fixture(scope="module")
def point():
    blade, strip = BladeModel(P), StripTheory(P)
    eq = solve_equilibrium(blade, strip, math.radians(10.0))
    lin = linearize(blade, strip, eq)
    roots = eigenanalysis(lin, blade)
    return blade, strip, eq, lin, roots.s[roots.find("lag")], su.circulation_sensitivities(strip, blade, eq)


def test_loewy_root_uses_the_documented_wake_spacing_and_phase(point):
    """At the converged p-k root, the corrected matrices built with Loewy's C'(k, k h, 2 pi m / N_b),
    k = m b / x, h = 2 pi lambda0 / (N_b b) (module docstring) have that root, and the reported deficiency is
    C' at the quadrature point nearest x = 0.75."""
    blade, strip, eq, lin, s0, sens = point
    lo = su.unsteady_lag_root(strip, blade, eq, lin, s0, "loewy", sens=sens)
    b = 0.5 * P.chord_over_R
    m = abs(lo.s.imag)
    h = 2 * math.pi * strip.inflow(eq.pitch) / (P.n_blades * b)
    x = blade.x
    cp = su.loewy(m * b / x, m * b / x * h, 2 * math.pi * m / P.n_blades)
    n = lin.n_dof
    lost = sens.force_gamma * (1 - cp)[None, :]
    a = np.block([[np.zeros((n, n)), np.eye(n)],
                  [-np.linalg.solve(lin.M, lin.K + lost @ sens.gamma_q),
                   -np.linalg.solve(lin.M, lin.C + lost @ sens.gamma_qdot)]])
    assert np.min(np.abs(np.linalg.eigvals(a) - lo.s)) < 1e-9
    i = int(np.argmin(np.abs(x - 0.75)))
    assert abs(x[i] - 0.75) < 0.02
    assert abs(lo.deficiency_075 - cp[i]) < 1e-8      # cp of the last p-k iterate (tol 1e-10)
