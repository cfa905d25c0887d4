"""Audit tests for rotorcore.equilibrium: the Equilibrium record's thrust and inflow, input guards, the damped
Newton step from poor guesses, and the relaxed outer load loop (THEORY.md §2.2, §3.1, §4.5)."""

import math

import numpy as np
import pytest

from rotorcore.aero.strip import StripTheory, momentum_inflow
from rotorcore.aero.vacuum import InVacuo
from rotorcore.equilibrium import solve_equilibrium, solve_loads_equilibrium, static_residual
from rotorcore.derivatives import complex_step_jacobian
from rotorcore.params import RotorParameters
from rotorcore.structure.beam import BladeModel

PITCH = math.radians(8.0)


@pytest.fixture(scope="module")
def case():
    p = RotorParameters(omega_v=0.7, omega_w=1.15, omega_phi=5.0)
    blade, strip = BladeModel(p, n_lag=2, n_flap=2, n_torsion=2), StripTheory(p)
    return blade, strip, solve_equilibrium(blade, strip, PITCH)


def test_equilibrium_reports_thrust_and_inflow_at_its_pitch(case):
    """C_T is the strip thrust at (pitch, q) and close to the momentum value 2 lambda^2 (the elastic nose-down
    twist lowers it a little); inflow_ratio is the uniform momentum inflow at that pitch."""
    blade, strip, eq = case
    lam = momentum_inflow(PITCH, blade.params)
    assert eq.inflow_ratio == pytest.approx(lam, rel=1e-14)
    assert eq.thrust_coefficient == pytest.approx(strip.thrust_coefficient(blade, PITCH, eq.q), rel=1e-14)
    assert 0.8 * 2 * lam ** 2 < eq.thrust_coefficient < 1.02 * 2 * lam ** 2
    assert eq.tip_flap == pytest.approx(eq.q[blade.flap_slice].sum(), rel=1e-14)


def test_bad_pitch_and_initial_shape_are_refused(case):
    blade, strip, _ = case
    for bad in (math.nan, math.inf):
        with pytest.raises(ValueError, match="finite"):
            solve_equilibrium(blade, strip, bad)
        with pytest.raises(ValueError, match="finite"):
            solve_equilibrium(blade, strip, bad, initial=np.zeros(blade.n_dof))
    with pytest.raises(ValueError, match="initial must have shape"):
        solve_equilibrium(blade, strip, PITCH, initial=np.zeros(blade.n_dof + 1))


@pytest.mark.parametrize("guess", [0.5, -0.5, 1.0, -1.0])
def test_newton_from_a_poor_guess_finds_the_continuation_solution(case, guess):
    """The damped step (THEORY.md §2.2 Newton-Raphson, halving until the residual falls) brings unphysical
    starting guesses (tip deflections of order R) back to the equilibrium reached by continuation."""
    blade, strip, eq = case
    got = solve_equilibrium(blade, strip, PITCH, initial=np.full(blade.n_dof, guess))
    np.testing.assert_allclose(got.q, eq.q, atol=1e-12)


def test_outer_load_loop_reproduces_the_strip_equilibrium(case):
    """With the strip loads as the 'expensive' model (or as the base model under zero frozen loads) the outer
    fixed point must land on the strip theory's own equilibrium."""
    blade, strip, eq = case

    def strip_loads(q):
        return strip.generalized_forces(blade, PITCH, q), strip.thrust_coefficient(blade, PITCH, q)

    got, hist = solve_loads_equilibrium(blade, strip_loads, InVacuo(), PITCH, tol=1e-10)
    np.testing.assert_allclose(got.q, eq.q, atol=1e-9)
    assert got.thrust_coefficient == pytest.approx(eq.thrust_coefficient, rel=1e-6)
    base, _ = solve_loads_equilibrium(blade, lambda q: (np.zeros(blade.n_dof), 0.0), strip, PITCH, tol=1e-10)
    np.testing.assert_allclose(base.q, eq.q, atol=1e-9)


def test_outer_load_loop_converges_where_plain_iteration_diverges(case):
    """Loads that over-react to the deflection, Q(q) = Q* - 1.5 K_s (q - q*), make the plain fixed point
    q_{k+1} = q_newton(q_k) diverge (error factor -1.5); the relaxed (Aitken) loop must still find q*."""
    blade, strip, eq = case
    q_star = eq.q
    load_star = blade.structural_residual(PITCH, q_star)
    k_s = complex_step_jacobian(lambda z: blade.structural_residual(PITCH, z), q_star)

    def loads(q):
        return load_star - 1.5 * k_s @ (np.asarray(q) - q_star), 0.0

    got, hist = solve_loads_equilibrium(blade, loads, InVacuo(), PITCH, tol=1e-10)
    np.testing.assert_allclose(got.q, q_star, atol=1e-9)
    r = static_residual(blade, InVacuo(), PITCH, got.q) - loads(got.q)[0]
    assert np.max(np.abs(r)) < 1e-8
