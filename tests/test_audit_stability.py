"""Audit tests for rotorcore.stability: real (overdamped) roots, the damping-ratio sign, majority-energy labels,
the Hermitian energy measure, MAC-based tracking through a frequency crossing, and flutter_onset's guards."""

import math

import numpy as np
import pytest

from rotorcore.aero.strip import StripTheory
from rotorcore.params import RotorParameters
from rotorcore.stability import Roots, energy_fractions, flutter_onset, roots_from_state, track_roots
from rotorcore.structure.beam import BladeModel


@pytest.fixture(scope="module")
def blade():
    return BladeModel(RotorParameters(omega_v=1.5, omega_w=1.15, omega_phi=5.0), n_lag=2, n_flap=2, n_torsion=1)


def _state(m, c, k):
    n = m.shape[0]
    minv = np.linalg.inv(m)
    return np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ k, -minv @ c]])


def test_uncoupled_roots_including_overdamped_ones(blade):
    """Diagonal M = I, C, K: each coordinate's roots solve s^2 + c s + k = 0.  An overdamped coordinate has two
    real roots, both kept (no conjugate partner); complex pairs give one root with Im s > 0; zeta = -Re s/|s|."""
    c = np.array([3.0, 0.1, 0.6, 0.2, 0.5])
    k = np.array([1.0, 4.0, 1.3225, 9.0, 25.0])
    r = roots_from_state(blade, np.eye(5), _state(np.eye(5), np.diag(c), np.diag(k)))
    expected = []
    for ci, ki in zip(c, k):
        disc = complex(ci ** 2 - 4 * ki) ** 0.5
        pair = [(-ci + disc) / 2, (-ci - disc) / 2]
        expected += pair if ci ** 2 > 4 * ki else [max(pair, key=lambda z: z.imag)]
    assert len(r.s) == len(expected) == 6
    for e in expected:
        assert np.min(np.abs(r.s - e)) < 1e-10
    real = [i for i, s in enumerate(r.s) if abs(s.imag) < 1e-12]
    assert len(real) == 2 and all(r.mode[i] == "lag" for i in real)
    np.testing.assert_allclose(r.damping_ratio, -r.s.real / np.abs(r.s), rtol=1e-14)
    assert np.all(r.damping_ratio > 0)


def test_a_root_with_most_of_its_energy_in_one_direction_takes_its_name(blade):
    """Lag 1 and flap 1 coupled through K so that the lower root carries 70-90 % of its kinetic energy in
    lag (cos^2 22.5 deg = 0.854): it is labelled lag, the direction with most of the energy."""
    k = np.diag([1.0, 4.0, 1.6, 9.0, 25.0])
    k[0, 2] = k[2, 0] = 0.3         # the 2x2 block's eigenvectors are rotated by 22.5 deg (tan 2a = 1)
    r = roots_from_state(blade, np.eye(5), _state(np.eye(5), np.zeros((5, 5)), k))
    i = int(np.argmin(np.abs(r.s.imag)))
    assert r.energy_fractions[i, 0] == pytest.approx(math.cos(math.radians(22.5)) ** 2, rel=1e-10)
    assert r.mode[i] == "lag"


def test_energy_fractions_use_the_hermitian_form(blade):
    """Share of family f = |q_f^H M_ff q_f| / sum (documented): a complex shape (1, i) in the two lag
    coordinates has lag energy 2, not |1 + i^2| = 0."""
    v = np.array([1.0, 1.0j, 1.0, 0.0, 0.0])
    frac = energy_fractions(blade, np.eye(5), v)
    np.testing.assert_allclose(frac[0], [2 / 3, 1 / 3, 0.0], atol=1e-15)


def _roots(s, vecs, labels):
    s = np.asarray(s, dtype=complex)
    return Roots(s=s, mode=tuple(labels), order=(1,) * len(labels), damping_ratio=-s.real / np.abs(s),
                 energy_fractions=np.zeros((len(labels), 3)), vectors=np.asarray(vecs, dtype=complex).T)


def test_tracking_follows_the_mode_shape_through_a_frequency_crossing():
    """Two roots swap frequencies between consecutive points (a crossing): the assignment on |ds| plus
    (1 - MAC) must let each label follow its (complex) mode shape, not the nearer frequency."""
    a = np.array([1.0, 1.0j]) / math.sqrt(2)
    b = np.array([1.0, -1.0j]) / math.sqrt(2)          # MAC(a, b) = 0 with the conjugate, 1 without
    prev = _roots([-0.01 + 1.00j, -0.01 + 1.02j], [a, b], ["lag", "flap"])
    cur = _roots([-0.01 + 1.00j, -0.01 + 1.02j], [b, a], ["other", "other"])
    out = track_roots([prev, cur])
    assert out[1].mode == ("flap", "lag")


def test_flutter_onset_guards(blade):
    aero = StripTheory(blade.params)
    with pytest.raises(ValueError, match="increasing"):
        flutter_onset(blade, aero, "lag", (math.radians(5), math.radians(2)))
    with pytest.raises(ValueError, match="no root labelled"):
        flutter_onset(blade, aero, "pitch", (0.0, math.radians(2)), n_scan=1)


def test_flutter_onset_is_the_lower_end_when_already_unstable():
    """R = 0 stiff in-plane blade: flap-lag unstable beyond a few degrees (THEORY.md §3.3).  A bracket that
    starts inside the unstable range has its smallest unstable pitch at the lower end."""
    p = RotorParameters(omega_v=1.5, omega_w=1.15, omega_phi=5.0, structural_coupling=0.0)
    blade = BladeModel(p, n_lag=2, n_flap=2, n_torsion=2)
    aero = StripTheory(p)
    lo, hi = math.radians(10), math.radians(12)
    crit = flutter_onset(blade, aero, "lag", (0.0, hi), n_scan=4)
    assert crit is not None and crit < lo
    assert flutter_onset(blade, aero, "lag", (lo, hi), n_scan=1) == lo
