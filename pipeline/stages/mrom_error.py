"""Stage ``mrom_error``: direct vs MROM for prescribed harmonic blade motion (issue 5, ``mrom_convergence``).

Config subset: rotor, structure, aero, panel settings, motions (pitch = first torsion mode, plunge = first
flap mode, unit amplitude of the generalised coordinate), frequencies_per_rev, n_modes list,
static_corrections. Upstream: ``linearize`` (the equilibrium panel model and its load sensitivities) and
``mrom`` (the basis: of the rigid geometry from the ``mrom`` stage, or for method band_balanced the
``band_basis`` stage's, of this equilibrium).

For q^n = q_hat z^n, z = exp(i k dpsi) (k per rev), the body input is u = A11^{-1} (rhs_q + i k rhs_y) q_hat
and the discrete-time harmonic body potential Phi_b of the linear wake model follows from
``(z I - A) x = B u_K``, ``Phi_b = u + C_body x + D_body u_K`` (direct: ``DirectWake.frequency_response``;
MROM: the blocks of ``rotorcore.aeroelastic3d.modal_wake_space``). The compared quantity is the
potential-dependent generalised aerodynamic force Q = (force_phi + (z - 1)/dpsi force_phi_rate) Phi_b
(n_dof,), and ``rel_error`` = ||Q_mrom - Q_direct|| / ||Q_direct|| (2-norm over the degrees of freedom);
and the potential-dependent sectional lift of blade 0, L = (strip_lift_phi + (z - 1)/dpsi
strip_lift_phi_rate) Phi_b (one value per spanwise strip): ``lift_rel_error`` = max_j |L_mrom - L_direct|_j /
max_j |L_direct|_j.  Both leave out the part of the loads that does not depend on the wake (the same in both
models), so they are stricter than relative errors of the total loads.

Datasets: ``rel_error``, ``lift_rel_error`` (n_motion, n_frequency, n_modes, n_static), ``n_kept``
(n_modes,), ``frequencies``.
"""

from __future__ import annotations

import math

import numpy as np

from . import StageOutput, importable, is_available, unavailable_output
from ._chain import CHAIN_MODULES
from ._wakes import BASIS_MODULES, basis_from_arrays, stored_linear_model


class MromErrorStage:
    name = "mrom_error"
    version = 2
    code_modules = ("pipeline.stages.mrom_error", *CHAIN_MODULES, *BASIS_MODULES)
    units = {"rel_error": "-", "lift_rel_error": "-", "n_kept": "-", "frequencies": "per rev"}

    def available(self) -> bool:
        return importable("rotorcore.mrom", "DirectWake")

    def compute(self, config, upstream) -> StageOutput:
        from rotorcore.aeroelastic3d import modal_wake_space
        from rotorcore.mrom import DirectWake

        if not is_available(upstream["linearize"]):
            return unavailable_output(upstream["linearize"].meta.get("reason", "no linear system"))
        blade, lin = stored_linear_model(config, upstream["linearize"])
        basis = basis_from_arrays(upstream["mrom"].arrays, upstream["mrom"].meta.get("method", ""))
        dpsi = lin.dpsi
        coordinate = {"pitch": blade.torsion_slice.start, "plunge": blade.flap_slice.start}
        direct = DirectWake(lin.wake)
        loads = lin.loads
        n_modes = [int(n) for n in config["n_modes"]]
        statics = [bool(s) for s in config["static_corrections"]]
        spaces = {(n, s): modal_wake_space(lin, basis, n, static_correction=s) for n in n_modes for s in statics}
        err = np.full((len(config["motions"]), len(config["frequencies_per_rev"]), len(n_modes), len(statics)), np.nan)
        lift_err = np.full_like(err, np.nan)
        has_lift = getattr(loads, "strip_lift_phi", None) is not None
        for a, motion in enumerate(config["motions"]):
            q_hat = np.zeros(blade.n_dof)
            q_hat[coordinate[motion]] = 1.0
            for b, k in enumerate(config["frequencies_per_rev"]):
                z = complex(math.cos(k * dpsi), math.sin(k * dpsi))
                u = loads.a11_solve((loads.rhs_q + 1j * k * loads.rhs_y) @ q_hat)
                force = loads.force_phi + (z - 1.0) / dpsi * loads.force_phi_rate
                phi_direct = direct.frequency_response(z, u)
                q_direct = force @ phi_direct
                if has_lift:
                    lift = loads.strip_lift_phi + (z - 1.0) / dpsi * loads.strip_lift_phi_rate
                    lift_direct = lift @ phi_direct
                for c, n in enumerate(n_modes):
                    for d, s in enumerate(statics):
                        sp = spaces[(n, s)]
                        u_k = u[sp.kutta_index]
                        x = np.linalg.solve(z * np.eye(sp.A.shape[0]) - sp.A, sp.B @ u_k)
                        phi_b = u + sp.C_body @ x + sp.D_body @ u_k
                        err[a, b, c, d] = np.linalg.norm(force @ phi_b - q_direct) / np.linalg.norm(q_direct)
                        if has_lift:
                            lift_err[a, b, c, d] = (np.abs(lift @ phi_b - lift_direct).max()
                                                    / np.abs(lift_direct).max())
        n_kept = np.array([spaces[(n, statics[0])].A.shape[0] for n in n_modes])
        return StageOutput(arrays={"rel_error": err, "lift_rel_error": lift_err, "n_kept": n_kept,
                                   "frequencies": np.asarray(config["frequencies_per_rev"], dtype=float)},
                           meta={"motions": list(config["motions"])})


STAGE = MromErrorStage()
