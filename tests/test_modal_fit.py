"""Matrix-pencil fit of damped exponentials (rotorcore.modal_fit)."""

import numpy as np
import pytest

from rotorcore.modal_fit import fit_exponentials


def test_recovers_exact_exponentials_from_several_channels():
    dpsi = np.deg2rad(5.0)
    s_true = np.array([-0.02 + 1.3j, -0.3 + 0.9j, 0.01 + 4.2j])
    n = np.arange(400)
    rng = np.random.default_rng(3)
    signal = np.zeros((n.size, 3))
    for s in s_true:
        a = rng.standard_normal(3) + 1j * rng.standard_normal(3)
        signal += 2 * (a[None, :] * np.exp(s * dpsi * n)[:, None]).real
    fit = fit_exponentials(signal, dpsi, order=6)
    assert fit.residual < 1e-10
    for s in s_true:
        assert abs(fit.s[fit.nearest(s)] - s) < 1e-8


def test_noise_limits_but_does_not_break_the_fit():
    dpsi = np.deg2rad(5.0)
    s_true = -0.05 + 1.1j
    n = np.arange(720)
    signal = np.exp(s_true * dpsi * n).real + 1e-4 * np.random.default_rng(0).standard_normal(n.size)
    fit = fit_exponentials(signal, dpsi, order=2)
    i = fit.nearest(s_true)
    assert abs(fit.s[i].imag - s_true.imag) < 1e-3 * s_true.imag
    assert abs(fit.s[i].real - s_true.real) < 1e-2 * abs(s_true.real)


def test_too_short_a_history_is_refused():
    with pytest.raises(ValueError, match="cannot resolve order"):
        fit_exponentials(np.ones(10), 0.1, order=8)
    with pytest.raises(ValueError, match="dpsi"):
        fit_exponentials(np.ones(100), -1.0, order=2)


def test_residual_stays_meaningful_with_a_spurious_growing_component():
    """An order larger than the signal's fits round-off with spurious components, some with |z| > 1: the
    paper study's soft in-plane MROM-4 history at 11 deg (650 samples, order 40) got |z| = 1.31, 1e76 at the
    end, and the unscaled Vandermonde least squares lost every true component (reported residual 0.999,
    while the fitted roots were right to 1e-14).  With scaled columns the signal is reconstructed exactly."""
    from rotorcore.modal_fit import _amplitudes

    dpsi = np.deg2rad(5.0)
    n = np.arange(650)
    roots = np.exp(np.array([-0.02 + 1.3j, -0.15 + 1.1j, -0.3 + 2.2j]) * dpsi)
    z = np.concatenate([roots, roots.conj(), [1.31 * np.exp(0.4j), 1.31 * np.exp(-0.4j)]])
    a = np.random.default_rng(7).standard_normal((3, 4)) + 1j * np.random.default_rng(8).standard_normal((3, 4))
    signal = 2 * np.einsum("nk,kc->nc", roots[None, :] ** n[:, None], a).real
    amp, residual = _amplitudes(z, signal)
    assert residual < 1e-10
    np.testing.assert_allclose(amp[:3], a, rtol=1e-8)
    assert np.max(np.abs(amp[-2:])) * 1.31 ** 649 < 1e-8 * np.abs(signal).max()   # the spurious part ~ 0


def test_amplitudes_do_not_overflow_with_a_strongly_growing_spurious_component():
    """|z| = 5 over 650 samples (1e454) overflowed the unscaled powers: the least squares raised LinAlgError.
    In logarithms the true amplitudes come back and the spurious one is 0; a z = 0 column is [1, 0, ...]."""
    from rotorcore.modal_fit import _amplitudes

    dpsi = np.deg2rad(5.0)
    n = np.arange(650)
    roots = np.exp(np.array([-0.02 + 1.3j, -0.15 + 1.1j]) * dpsi)
    z = np.concatenate([roots, roots.conj(), [5.0 * np.exp(0.4j), 5.0 * np.exp(-0.4j), 0.0]])
    a = np.array([[1.0 + 0.5j], [-0.3 + 0.2j]])
    signal = 2 * np.einsum("nk,kc->nc", roots[None, :] ** n[:, None], a).real
    signal[0] += 0.7                                     # the z = 0 component: only the first sample
    amp, residual = _amplitudes(z, signal)
    assert residual < 1e-10
    np.testing.assert_allclose(amp[:2], a, rtol=1e-8)
    assert np.all(amp[4:6] == 0.0)
    assert amp[6, 0] == pytest.approx(0.7, abs=1e-8)
