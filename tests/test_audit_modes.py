"""Audit tests for rotorcore.structure.modes / beam: documented ModeShapes fields, the stiff-blade (Southwell)
limit of the calibration, and input guards (THEORY.md §1-2)."""

import math

import numpy as np
import pytest

from rotorcore.params import RotorParameters
from rotorcore.structure import modes
from rotorcore.structure.beam import BladeModel

#: non-rotating clamped-free Euler-Bernoulli eigenvalues beta_k L (cos b cosh b = -1)
BETA = np.array([1.8751040687, 4.6940911330, 7.8547574382])
#: Southwell coefficient of the first flap mode of a uniform cantilever, omega^2 = omega_NR^2 + K1 (THEORY.md §1)
SOUTHWELL_1 = 1.193


@pytest.fixture(scope="module")
def blade():
    return BladeModel(RotorParameters(omega_v=0.7, omega_w=1.15, omega_phi=5.0), n_lag=3, n_flap=3, n_torsion=2)


def test_mode_frequencies_are_the_rotating_frequencies_per_rev(blade):
    """ModeShapes.frequencies is documented as the rotating frequencies /rev at zero pitch: the first of each
    direction is the calibration target, and they ascend."""
    p = blade.params
    for modes_, target in ((blade.lag_modes, p.omega_v), (blade.flap_modes, p.omega_w),
                           (blade.torsion_modes, p.omega_phi)):
        assert modes_.frequencies[0] == pytest.approx(target, rel=1e-9)
        assert np.all(np.diff(modes_.frequencies) > 0)


def test_non_rotating_cantilever_eigenvalues():
    """No tension: omega^2 = EI* beta^4 (EI* = 1), and torsion with G = 1, no trapeze or propeller term:
    omega = (2k - 1) pi / 2."""
    w2 = modes.bending_eigen(modes.bending_operators(), 1.0, False, tension_scale=0.0)[0][:3]
    np.testing.assert_allclose(np.sqrt(np.sqrt(w2)), BETA, rtol=1e-9)
    t2 = modes.torsion_eigen(modes.torsion_operators(), 1.0, 0.0, 0.0)[0][:3]
    np.testing.assert_allclose(np.sqrt(t2), (2 * np.arange(1, 4) - 1) * math.pi / 2, rtol=1e-9)


def test_stiff_blade_calibration_follows_southwell():
    """For a very stiff blade the centrifugal part is the Southwell increment: omega^2 - EI* beta_1^4 -> 1.193,
    and calibration recovers EI* = 1e4 (omega ~ 352/rev) and torsion G ~ 1e3 (omega = 50/rev)."""
    ops = modes.bending_operators()
    ei = 1.0e4
    w2 = modes.bending_eigen(ops, ei, False)[0][0]
    assert w2 - ei * BETA[0] ** 4 == pytest.approx(SOUTHWELL_1, abs=2e-3)
    assert modes.calibrate_bending_stiffness(math.sqrt(w2), False, ops) == pytest.approx(ei, rel=1e-8)
    # torsion without trapeze, propeller 1: omega^2 = G (pi/2)^2 + 1 exactly
    g = (50.0 ** 2 - 1.0) / (math.pi / 2) ** 2
    assert modes.calibrate_torsion_stiffness(50.0, 0.0, 1.0) == pytest.approx(g, rel=1e-8)


def test_evaluate_matches_sampled_shapes_and_derivatives(blade):
    """ModeShapes.evaluate(x, d) is the d-th x-derivative: equal to the sampled values/slopes/curvatures at the
    quadrature points, to a central difference of the lower derivative, and the tip value is 1."""
    for m in (blade.lag_modes, blade.flap_modes):
        np.testing.assert_allclose(m.evaluate(m.x, 0), m.values, atol=1e-12)
        np.testing.assert_allclose(m.evaluate(m.x, 1), m.slopes, atol=1e-10)
        np.testing.assert_allclose(m.evaluate(m.x, 2), m.curvatures, atol=1e-9)
        np.testing.assert_allclose(m.evaluate(1.0)[:, 0], 1.0, atol=1e-12)
        x, h = np.array([0.3, 0.6, 0.9]), 1e-5
        for d in (1, 2):
            fd = (m.evaluate(x + h, d - 1) - m.evaluate(x - h, d - 1)) / (2 * h)
            np.testing.assert_allclose(m.evaluate(x, d), fd, rtol=1e-6, atol=1e-6)
    t = blade.torsion_modes
    np.testing.assert_allclose(t.evaluate(t.x, 1), t.slopes, atol=1e-10)


def test_too_many_modes_for_the_ritz_basis_are_refused():
    ops = modes.bending_operators()
    w2, vecs = modes.bending_eigen(ops, 0.02, False)
    x = np.linspace(0.1, 1.0, 5)
    assert modes.sample_modes(ops, vecs, w2, ops.size // 3, x).n_modes == ops.size // 3
    with pytest.raises(ValueError, match="too many"):
        modes.sample_modes(ops, vecs, w2, ops.size // 3 + 1, x)


def test_too_few_gauss_points_are_refused():
    with pytest.raises(ValueError, match="n_gauss"):
        BladeModel(RotorParameters(), n_gauss=10)
