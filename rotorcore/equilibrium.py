"""Newton-Raphson equilibrium (steady deflections) of the blade in hover at a given collective pitch.

The aerodynamic model is a strategy object with

    generalized_forces(blade, pitch, q, q_dot=None) -> (n_dof,)   complex-safe in q and q_dot
    thrust_coefficient(blade, pitch, q) -> float
    inflow(pitch) -> float

so equilibrium, linearisation, eigen- and response code never ask which model they have.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .derivatives import complex_step_jacobian


class EquilibriumError(RuntimeError):
    """Newton-Raphson did not converge; the message names the pitch, the residual and the iteration count."""


@dataclass(frozen=True)
class Equilibrium:
    """Steady solution at one collective pitch.

    pitch : collective [rad], nose-up positive
    q : generalised coordinates (n_dof,)
    tip_lag, tip_flap : tip deflections / R (lead +, up +)
    tip_torsion : tip elastic twist [rad] (nose-up +)
    thrust_coefficient : C_T = T / (rho pi R^2 (Omega R)^2)
    inflow_ratio : lambda used by the aerodynamic model (uniform momentum value for strip theory)
    iterations, residual_norm : Newton iterations of the last solve and final ||R||_inf
    """

    pitch: float
    q: np.ndarray
    tip_lag: float
    tip_flap: float
    tip_torsion: float
    thrust_coefficient: float
    inflow_ratio: float
    iterations: int
    residual_norm: float

    @property
    def pitch_deg(self) -> float:
        return math.degrees(self.pitch)


def static_residual(blade, aero, pitch: float, q) -> np.ndarray:
    """R(q) = R_struct(q, 0, 0) - Q_aero(q, 0): zero at equilibrium, (n_dof,)."""
    return blade.structural_residual(pitch, q) - aero.generalized_forces(blade, pitch, q)


def static_jacobian(blade, aero, pitch: float, q) -> np.ndarray:
    """dR/dq of the static residual by complex step (n_dof, n_dof)."""
    return complex_step_jacobian(lambda z: static_residual(blade, aero, pitch, z), q)


def _newton(blade, aero, pitch, q, tol, max_iter):
    r = static_residual(blade, aero, pitch, q)
    for it in range(1, max_iter + 1):
        jac = static_jacobian(blade, aero, pitch, q)
        dq = np.linalg.solve(jac, -r)
        # Damped step: halve until the residual decreases (guards the first steps from a poor guess).
        step = 1.0
        for _ in range(20):
            q_new = q + step * dq
            r_new = static_residual(blade, aero, pitch, q_new)
            if np.all(np.isfinite(r_new)) and np.max(np.abs(r_new)) <= max(np.max(np.abs(r)), tol):
                break
            step *= 0.5
        q, r = q_new, r_new
        if np.max(np.abs(r)) < tol and np.max(np.abs(step * dq)) < 1e3 * tol:
            return q, r, it
    raise EquilibriumError(
        f"equilibrium at pitch {math.degrees(pitch):.4g} deg did not converge: ||R||_inf = "
        f"{np.max(np.abs(r)):.3e} after {max_iter} Newton iterations (tolerance {tol:.1e})")


def solve_equilibrium(blade, aero, pitch: float, initial: np.ndarray | None = None, tol: float = 1e-10,
                      max_iter: int = 50, continuation_step: float = math.radians(2.0)) -> Equilibrium:
    """Equilibrium deflections at collective ``pitch`` [rad] by Newton-Raphson.

    Without ``initial``, continuation in pitch from zero in steps of at most ``continuation_step``;
    with it, a single Newton solve from ``initial``.  Raises EquilibriumError if Newton fails.
    """
    if not math.isfinite(pitch):
        raise ValueError(f"pitch must be finite, got {pitch!r}")
    if initial is not None:
        q = np.asarray(initial, dtype=float).copy()
        if q.shape != (blade.n_dof,):
            raise ValueError(f"initial must have shape ({blade.n_dof},), got {q.shape}")
        path = [pitch]
    else:
        q = np.zeros(blade.n_dof)
        n = max(1, math.ceil(abs(pitch) / continuation_step))
        path = list(np.linspace(0.0, pitch, n + 1)[1:]) if pitch != 0 else [0.0]
    iterations = 0
    for p in path:
        q, r, iterations = _newton(blade, aero, float(p), q, tol, max_iter)
    lag, flap, tors = blade.tip_deflections(q)
    return Equilibrium(pitch=float(pitch), q=q, tip_lag=float(lag), tip_flap=float(flap),
                       tip_torsion=float(tors), thrust_coefficient=aero.thrust_coefficient(blade, pitch, q),
                       inflow_ratio=float(aero.inflow(pitch)), iterations=iterations,
                       residual_norm=float(np.max(np.abs(r))))


@dataclass(frozen=True)
class FrozenLoads:
    """Aerodynamic-model interface for a fixed generalised-load vector plus a q-dependent strip model
    (the inner structural Newton of the 3-D equilibrium, THEORY.md §4.5)."""

    loads: np.ndarray
    base: object
    thrust: float = 0.0

    name = "frozen"

    def inflow(self, pitch: float) -> float:
        return 0.0

    def generalized_forces(self, blade, pitch, q, q_dot=None):
        return self.loads + self.base.generalized_forces(blade, pitch, q, q_dot)

    def thrust_coefficient(self, blade, pitch, q) -> float:
        return self.thrust


@dataclass(frozen=True)
class LoadIteration:
    """Convergence record of the outer load/geometry loop: max |dq| and C_T per outer iteration."""

    step_norms: tuple
    thrust_history: tuple


def solve_loads_equilibrium(blade, load_fn, base_aero, pitch: float, initial: np.ndarray | None = None,
                            tol: float = 1e-6, relaxation: float = 0.5, max_outer: int = 60):
    """Equilibrium with loads from an expensive model, by the paper's outer fixed point (THEORY.md §4.5):

    loads Q(q_k) from ``load_fn(q) -> (Q, thrust_coefficient)`` (3-D panel solution on the deflected blade),
    then Newton on the structure with those loads frozen (plus ``base_aero``, e.g. profile drag), then
    q_{k+1} = q_k + relaxation (q_newton - q_k), until max |q_newton - q_k| < tol.  The relaxation is
    adapted by Aitken's delta-squared rule.  Returns (Equilibrium, LoadIteration); raises EquilibriumError
    (naming the pitch, the last step and the iteration count) if it does not converge.
    """
    q = np.zeros(blade.n_dof) if initial is None else np.asarray(initial, dtype=float).copy()
    steps, thrusts = [], []
    omega = relaxation
    prev_res = None
    for it in range(1, max_outer + 1):
        loads, ct = load_fn(q)
        thrusts.append(float(ct))
        inner = solve_equilibrium(blade, FrozenLoads(np.asarray(loads, float), base_aero, ct), pitch, initial=q)
        res = inner.q - q
        steps.append(float(np.max(np.abs(res))))
        if steps[-1] < tol:
            lag, flap, tors = blade.tip_deflections(inner.q)
            eq = Equilibrium(pitch=float(pitch), q=inner.q, tip_lag=float(lag), tip_flap=float(flap),
                             tip_torsion=float(tors), thrust_coefficient=float(ct), inflow_ratio=float("nan"),
                             iterations=it, residual_norm=steps[-1])
            return eq, LoadIteration(tuple(steps), tuple(thrusts))
        if prev_res is not None:
            d = res - prev_res
            dd = float(d @ d)
            if dd > 0:
                omega = float(np.clip(-omega * (prev_res @ d) / dd, 0.05, 1.0))
        q = q + omega * res
        prev_res = res
    raise EquilibriumError(
        f"3-D equilibrium at pitch {math.degrees(pitch):.4g} deg did not converge: outer step "
        f"{steps[-1]:.3e} after {max_outer} load iterations (tolerance {tol:.1e})")
