"""A small synthetic panel system for tests that need the discrete wake and coupling algebra but not a real
geometry: 2 body panels per strip plus one Kutta unknown per strip (rows mu_K = mu_up - mu_low), the wake's
influence on the body decaying with its age."""

import numpy as np

from rotorcore.aero.discrete import DiscretePanelSystem, WakeLayout


def synthetic_panel(n_strips: int, n_rows: int, rng, wake_strength: float) -> DiscretePanelSystem:
    """A11 diagonal-dominant on the body rows with the Kutta rows written out; A12 = wake_strength x
    (0.5..1.5) / (1 + age)^2 on the body rows; a random source influence; last-row factor 1 - 1e-3."""
    n_body = 2 * n_strips
    nb = n_body + n_strips
    a11 = -0.5 * np.eye(nb) + 0.05 * rng.standard_normal((nb, nb))
    a11[n_body:, :] = 0.0
    for j in range(n_strips):
        a11[n_body + j, 2 * j], a11[n_body + j, 2 * j + 1], a11[n_body + j, n_body + j] = -1.0, 1.0, 1.0
    age = np.tile(np.arange(n_rows), n_strips)
    a12 = np.zeros((nb, n_strips * n_rows))
    a12[:n_body] = wake_strength * (0.5 + rng.random((n_body, n_strips * n_rows))) / (1.0 + age) ** 2
    return DiscretePanelSystem(A11=a11, A12=a12, source_influence=rng.standard_normal((n_body, n_body)),
                               layout=WakeLayout(n_strips, n_rows, 1.0 - 1e-3))
