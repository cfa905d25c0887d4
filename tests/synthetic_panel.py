"""A small synthetic panel system for tests that need the discrete wake and coupling algebra but not a real
geometry (tests/test_coupled.py, tests/test_audit_coupled.py, tests/test_audit_mrom.py)."""

import numpy as np

from rotorcore.aero.discrete import DiscretePanelSystem, WakeLayout


def synthetic_panel(n_strips=3, n_rows=24, seed=1, wake_strength=1.0, last_row_factor=1 - 1e-4):
    """Body of 4 panels per strip (2 upper, 2 lower), Kutta rows mu_K = mu_up,TE - mu_low,TE,
    wake influence decaying with age plus a 'returning blade' bump, scaled by ``wake_strength`` (0: no wake
    feedback on the body).  seed: an int or a numpy Generator (then drawn from)."""
    rng = np.random.default_rng(seed)
    n_body = 4 * n_strips
    nb = n_body + n_strips
    c = np.eye(n_body) * -0.5 + 0.05 * rng.standard_normal((n_body, n_body))
    a11 = np.zeros((nb, nb))
    a11[:n_body, :n_body] = c
    a11[:n_body, n_body:] = 0.1 * rng.standard_normal((n_body, n_strips))
    for j in range(n_strips):
        a11[n_body + j, 4 * j] = -1.0        # upper TE
        a11[n_body + j, 4 * j + 3] = 1.0     # lower TE
        a11[n_body + j, n_body + j] = 1.0
    age = np.tile(np.arange(n_rows), n_strips)
    decay = 0.3 / (1 + age) ** 2 + 0.05 * np.exp(-((age - n_rows / 2) / 2.0) ** 2)
    a12 = np.zeros((nb, n_strips * n_rows))
    a12[:n_body] = wake_strength * decay * (0.5 + 0.5 * rng.random((n_body, n_strips * n_rows)))
    s = 0.2 * rng.standard_normal((n_body, n_body))
    return DiscretePanelSystem(A11=a11, A12=a12, source_influence=s,
                               layout=WakeLayout(n_strips, n_rows, last_row_factor))
