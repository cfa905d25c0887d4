"""No aerodynamics (in-vacuo blade): the null aerodynamic model, for structural checks."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class InVacuo:
    """Aerodynamic-model interface returning zero loads."""

    name = "vacuum"

    def inflow(self, pitch: float) -> float:
        return 0.0

    def generalized_forces(self, blade, pitch, q, q_dot=None):
        dtype = np.result_type(np.asarray(q), np.asarray(0.0 if q_dot is None else q_dot))
        return np.zeros(blade.n_dof, dtype=dtype)

    def thrust_coefficient(self, blade, pitch, q) -> float:
        return 0.0
