"""Audit test of rotorcore.mrom: the uncorrected MROM's documented discrete steady state (small synthetic
panel system, fast)."""

import numpy as np
import pytest

from rotorcore.mrom import DirectWake, ModalWake, wake_eigenbasis, wake_only_system
from synthetic_panel import synthetic_panel


def _panel(n_strips=3, n_rows=16, seed=2, wake_strength=0.4):
    return synthetic_panel(n_strips, n_rows, seed, wake_strength, last_row_factor=1 - 1e-3)


@pytest.fixture(scope="module")
def small():
    panel = _panel()
    wake = wake_only_system(panel)
    return panel, wake, wake_eigenbasis(wake, method="dense")


def test_uncorrected_initial_state_is_the_discrete_steady_state(small):
    """ModalWake.initial without the static correction: 'discrete steady state for a constant input', so a
    fixed point of step for any r; with every mode kept it is the direct model's steady wake and body
    solution (THEORY §5.2: all modes reproduce the full model)."""
    panel, wake, basis = small
    u = np.random.default_rng(1).standard_normal(wake.n_b)
    for r in (3, 8):
        model = ModalWake(wake, basis, r, static_correction=False)
        state = model.initial(u)
        np.testing.assert_allclose(model.step(state, u), state, rtol=0, atol=1e-12 * np.abs(state).max())
    full = ModalWake(wake, basis, basis.n_available, static_correction=False)
    direct = DirectWake(wake)
    phi_w = direct.initial(u)
    state = full.initial(u)
    np.testing.assert_allclose(full.wake_potential(state), phi_w, rtol=0, atol=1e-9 * np.abs(phi_w).max())
    body = direct.body_potential(phi_w, u)
    np.testing.assert_allclose(full.body_potential(state, u), body, rtol=0, atol=1e-9 * np.abs(body).max())


def test_last_row_decay_search_grows_the_decay_at_most_growth_times_per_step(monkeypatch):
    """stabilise_last_row: 'each [step] at most growth times the decay'.  With a |z|(decay) that falls slowly
    (a fifth of the first-order rate, as on fine steps) the first-order step would jump far past 4x; the
    decays tried must still grow by at most ``growth`` per step, and the search must end inside the margin."""
    from rotorcore import mrom

    tried = []

    def fake_radius(wake, *args, **kwargs):
        d = 1.0 - wake.panel.layout.last_row_factor
        tried.append(d)
        return np.array([1.01 - 0.2 * d])                     # |z| = 1 - margin at d = 0.0525

    monkeypatch.setattr(mrom, "multipliers_near_one", fake_radius)
    out = mrom.stabilise_last_row(_panel(), margin=5e-4, max_decay=0.2, growth=4.0)
    assert out.max_abs_multiplier <= 1.0 - 5e-4
    assert len(tried) >= 3 and tried[0] == pytest.approx(1e-3)
    ratios = np.array(tried[1:]) / np.array(tried[:-1])
    assert np.all(ratios <= 4.0 * (1 + 1e-12)) and np.all(ratios > 1.0)


def test_modal_wake_refuses_an_unknown_projection_and_a_corrected_wake_potential_without_input(small):
    """ModalWake: projection must be 'oblique' or 'orthogonal'; the statically corrected Phi_w = X_r chat +
    D_w u_K needs the current input u (without it the H u part would silently be dropped)."""
    panel, wake, basis = small
    with pytest.raises(ValueError, match="projection"):
        ModalWake(wake, basis, 4, projection="galerkin")
    corrected = ModalWake(wake, basis, 4, static_correction=True)
    u = np.random.default_rng(2).standard_normal(wake.n_b)
    with pytest.raises(ValueError, match="needs the current input"):
        corrected.wake_potential(corrected.initial(u))
    plain = ModalWake(wake, basis, 4, static_correction=False)
    state = plain.initial(u)
    np.testing.assert_array_equal(plain.wake_potential(state), plain.right @ state)
