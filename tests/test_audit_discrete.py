"""Audit tests of rotorcore.aero.discrete: the documented input checks of WakeLayout and
DiscretePanelSystem, the body right-hand side convention w_b = [-S sigma; 0], and the wake bookkeeping
(Kutta strength into row 0, rows shifted by one, the last row kept with last_row_factor)."""

import numpy as np
import pytest

from rotorcore.aero import discrete
from rotorcore.aero.discrete import DiscretePanelSystem, WakeLayout


@pytest.mark.parametrize("n_strips, n_rows, factor", [(0, 3, 0.5), (2, 0, 0.5), (2, 3, -0.1), (2, 3, 1.5)])
def test_wake_layout_refuses_empty_wakes_and_factors_outside_0_1(n_strips, n_rows, factor):
    with pytest.raises(ValueError):
        WakeLayout(n_strips, n_rows, factor)


def _system(n_body=4, n_strips=2, n_rows=3, a12_cols=None):
    nb = n_body + n_strips
    rng = np.random.default_rng(0)
    return DiscretePanelSystem(A11=np.eye(nb), A12=np.zeros((nb, n_strips * n_rows if a12_cols is None else a12_cols)),
                               source_influence=rng.standard_normal((n_body, n_body)),
                               layout=WakeLayout(n_strips, n_rows, 0.5))


def test_panel_system_refuses_blocks_of_the_wrong_size():
    _system()                                                   # consistent sizes are accepted
    with pytest.raises(ValueError, match="A12"):
        _system(a12_cols=5)                                     # n_wake is 6
    with pytest.raises(ValueError, match="A11"):
        DiscretePanelSystem(A11=np.eye(5), A12=np.zeros((5, 6)), source_influence=np.eye(4),
                            layout=WakeLayout(2, 3, 0.5))       # 5 != 4 body + 2 Kutta


def test_body_rhs_is_minus_the_source_influence_with_zero_kutta_rows():
    system = _system()
    sigma = np.arange(1.0, 5.0)
    w = system.body_rhs(sigma)
    np.testing.assert_allclose(w[:4], -system.source_influence @ sigma, rtol=1e-15)
    assert np.all(w[4:] == 0.0)
    # linear in sigma, columns treated independently
    both = system.body_rhs(np.stack([sigma, 2 * sigma], axis=1))
    np.testing.assert_allclose(both[:, 1], 2 * both[:, 0], rtol=1e-15)


@pytest.mark.parametrize("compiled", [True, False])
def test_one_shedding_step_moves_each_row_down_and_accumulates_the_last(compiled, monkeypatch):
    """Phi_w^{n+1} = S_h Phi_w^n + P Phi_b^n on a 2-strip, 3-row wake, written out by hand."""
    lay = WakeLayout(2, 3, 0.25)
    n_body = 4
    phi_w = np.array([1.0, 2.0, 3.0, 10.0, 20.0, 30.0])        # strip-major, row 0 first
    phi_b = np.array([0.0, 0.0, 0.0, 0.0, 7.0, 8.0])            # body doublets, then mu_K of strips 0 and 1
    new = lay.shift_matrix() @ phi_w + lay.kutta_injection_matrix(n_body) @ phi_b
    np.testing.assert_array_equal(new, [7.0, 1.0, 2.0 + 0.25 * 3.0, 8.0, 10.0, 20.0 + 0.25 * 30.0])
    # last_row_factor = 0 drops the oldest row
    dropped = WakeLayout(2, 3, 0.0).shift_matrix() @ phi_w
    np.testing.assert_array_equal(dropped, [0.0, 1.0, 2.0, 0.0, 10.0, 20.0])
    # the resolvent (z I - S_h)^-1 of the same recursion, compiled row sweep and the numpy reference
    monkeypatch.setattr(discrete, "USE_COMPILED", compiled)
    z = 0.7 + 0.2j
    b = np.random.default_rng(1).standard_normal(6)
    x = lay.shift_resolve(z, b)
    np.testing.assert_allclose(z * x - lay.shift_matrix() @ x, b, rtol=0, atol=1e-13)
