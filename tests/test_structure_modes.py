"""Tier 1 of the structural ladder: rotating cantilever operators, calibration (THEORY.md §6 items 1-2)."""

import numpy as np
import scipy.linalg as sla
import pandas as pd
import pytest

from rotorcore.params import RotorParameters
from rotorcore.structure import modes


@pytest.fixture(scope="module")
def reference(reference_dir):
    return pd.read_csv(reference_dir / "rotating_uniform_cantilever_frequencies.csv", comment="#")


def test_flap_frequencies_match_reference(reference):
    ops = modes.bending_operators()
    for _, row in reference.iterrows():
        mu = np.sqrt(modes.bending_eigen(ops, 1.0, in_plane=False, tension_scale=row["lambda"] ** 2)[0][:3])
        expected = row[["mu_flap1", "mu_flap2", "mu_flap3"]].to_numpy(float)
        np.testing.assert_allclose(mu, expected, rtol=1e-4)
        # the reference itself is good to ~5e-7; our Ritz basis should be at that level, not just 1e-4
        assert np.max(np.abs(mu / expected - 1)) < 2e-6


def test_lag_frequencies_match_reference(reference):
    ops = modes.bending_operators()
    for _, row in reference.iterrows():
        lam2 = row["lambda"] ** 2
        mu = np.sqrt(modes.bending_eigen(ops, 1.0, in_plane=True, tension_scale=lam2)[0][:3])
        np.testing.assert_allclose(mu, row[["mu_lag1", "mu_lag2", "mu_lag3"]].to_numpy(float), rtol=1e-4)
        # and the lag/flap relation omega_v^2 = omega_flap^2 - lambda^2 holds mode by mode: the in-plane
        # softening is the shift of the inverted pencil (modes._pencil), so only the rounding of 1/mu - s
        # separates the two (0 observed).  A wrong in-plane term is O(1).
        flap = modes.bending_eigen(ops, 1.0, in_plane=False, tension_scale=lam2)[0][:3]
        np.testing.assert_allclose(mu ** 2, flap - lam2, rtol=1e-13, atol=1e-10)


def test_inverted_pencil_agrees_with_the_direct_pencil():
    """The inverted-pencil solve (Cholesky of the stiffness part) and scipy's direct K x = w^2 M x (Cholesky
    of M, cond 1e9) give the same first eight frequencies and mode shapes, to the direct solve's own
    accuracy eps cond(M) ~ 3e-7; lag with the in-plane softening, torsion with the propeller term."""
    bend, tors = modes.bending_operators(), modes.torsion_operators()
    cases = [(bend, 0.02 * bend.stiffness + bend.tension - bend.mass,
              modes.bending_eigen(bend, 0.02, in_plane=True)),
             (tors, 20.0 * tors.stiffness + 1.5 * tors.tension + 1.0 * tors.mass,
              modes.torsion_eigen(tors, 20.0, 1.5, 1.0))]
    x = np.linspace(0.05, 1.0, 20)
    for ops, k, (w2, vecs) in cases:
        bound = np.finfo(float).eps * np.linalg.cond(ops.mass)
        w2_direct, vecs_direct = sla.eigh(k, ops.mass)
        np.testing.assert_allclose(w2[:8], w2_direct[:8], rtol=bound)
        shapes = modes.sample_modes(ops, vecs, w2, 8, x).values
        direct = modes.sample_modes(ops, vecs_direct, w2_direct, 8, x).values
        np.testing.assert_allclose(shapes, direct, atol=1e3 * bound)
    # (that the inverted solve is the more accurate one is test_ritz_basis_converges: it reaches 5e-15,
    # where the direct pencil on the x^2 P_k basis stalled at 1e-9)


def test_torsion_without_stiffness_falls_back_to_the_direct_pencil():
    """G = 0 and no trapeze term leaves only the propeller term: every frequency^2 is d_k."""
    w2, _ = modes.torsion_eigen(modes.torsion_operators(), 0.0, 0.0, 1.3)
    np.testing.assert_allclose(w2, 1.3, rtol=1e-12)


def test_ritz_basis_converges():
    """Spectral convergence to round-off: relative change of the first five frequencies (lambda = 12) against
    24 functions is 2.4e-4 with 10, 9.7e-11 with 16, 4.9e-15 with 20 (measured)."""
    lam2 = 12.0 ** 2
    f = {n: modes.bending_eigen(modes.bending_operators(n), 1.0, False, lam2)[0][:5] for n in (10, 16, 20, 24)}
    change = {n: np.max(np.abs(f[n] / f[24] - 1)) for n in (10, 16, 20)}
    assert change[16] < 1e-9
    assert change[20] < 1e-12
    assert change[10] > change[16] > change[20]
    ft = {n: modes.torsion_eigen(modes.torsion_operators(n), 20.0, 1.5, 1.0)[0][:5] for n in (16, 24, 32)}
    assert np.max(np.abs(ft[24] / ft[32] - 1)) < 1e-12 < np.max(np.abs(ft[16] / ft[32] - 1))


@pytest.mark.parametrize("in_plane", [False, True])
@pytest.mark.parametrize("stiffness", [0.003, 0.0145, 0.1, 2.0])
def test_bending_calibration_round_trip(in_plane, stiffness):
    ops = modes.bending_operators()
    freq = np.sqrt(modes.bending_eigen(ops, stiffness, in_plane)[0][0])
    back = modes.calibrate_bending_stiffness(freq, in_plane, ops)
    assert abs(back / stiffness - 1) < 1e-8


@pytest.mark.parametrize("g", [0.5, 9.0, 40.0])
def test_torsion_calibration_round_trip(g):
    ops = modes.torsion_operators()
    freq = np.sqrt(modes.torsion_eigen(ops, g, 1.5, 1.0)[0][0])
    assert abs(modes.calibrate_torsion_stiffness(freq, 1.5, 1.0, ops) / g - 1) < 1e-8


@pytest.mark.parametrize("g", [1.0, 9.0, 25.0])
def test_torsion_without_trapeze_is_analytic(g):
    """Uniform torsion with no trapeze term: omega^2 = G (pi/2)^2 + 1 (mode sin(pi x/2))."""
    ev = modes.torsion_eigen(modes.torsion_operators(), g, 0.0, 1.0)[0]
    np.testing.assert_allclose(ev[:3], g * (np.pi / 2 * np.array([1, 3, 5])) ** 2 + 1, rtol=1e-9)


def test_unreachable_frequencies_are_rejected():
    with pytest.raises(ValueError, match="omega_w"):
        RotorParameters(omega_w=0.95)
    with pytest.raises(ValueError, match="omega_v"):
        RotorParameters(omega_v=-0.7)
    with pytest.raises(ValueError, match="omega_phi"):
        # the trapeze term and the propeller moment alone give more than 1.2/rev
        modes.calibrate_torsion_stiffness(1.2, 1.5, 1.0)
    with pytest.raises(ValueError, match="lock_number"):
        RotorParameters(lock_number=0.0)
    with pytest.raises(ValueError, match="n_blades"):
        RotorParameters(n_blades=0)


@pytest.mark.parametrize("in_plane, name, floor", [(True, "omega_v", 0.048467), (False, "omega_w", 1.001174)])
def test_bending_below_the_ritz_floor_is_rejected_by_name(in_plane, name, floor):
    """Between the exact zero-stiffness frequency (lag 0, flap 1/rev) and the Ritz basis's own (it keeps some
    stiffness), the calibration has no bracket: the message names the frequency and the floor, instead of
    scipy's "f(a) and f(b) must have different signs"."""
    assert np.sqrt(modes.bending_eigen(modes.bending_operators(), 0.0, in_plane)[0][0]) == pytest.approx(floor,
                                                                                                        abs=1e-6)
    with pytest.raises(ValueError, match=rf"{name} = {floor - 0.0004:g}/rev is not reachable.*{floor:.6f}/rev"):
        modes.calibrate_bending_stiffness(floor - 0.0004, in_plane)
    assert modes.calibrate_bending_stiffness(floor + 0.0004, in_plane) > 0


def test_derived_parameters():
    p = RotorParameters()
    assert p.solidity == pytest.approx(0.05, rel=1e-12)
    # rho R^2 / m from gamma = 3 rho a c R / m.  THEORY.md §1 prints 2.026, which does not follow from
    # Table 1 (5 / (3 * 2 pi * pi/40) = 3.377); the definition is what we test.
    assert 3 * p.density_ratio * p.lift_slope * p.chord_over_R == pytest.approx(p.lock_number, rel=1e-14)
    assert p.density_ratio == pytest.approx(3.3774, abs=1e-4)
    assert p.km_sq == pytest.approx(6.25e-4, rel=1e-12)
    assert (p.lock_number / 48) * (p.chord_over_R ** 2 / p.km_sq) == pytest.approx(1.03, abs=5e-3)
