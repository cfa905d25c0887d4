"""Nonlinear Hodges-Dowell flap-lag-torsion beam in Galerkin form on rotating mode shapes (paper Eq. 11).

Uniform blade, elastic axis = mass axis = aerodynamic centre = tension axis at the quarter chord, no pretwist,
precone or offset; moderate deflections, second-order ordering (THEORY.md §2).  Generalised coordinates

    q = [V_1..V_nl, W_1..W_nf, Phi_1..Phi_nt],   v = sum V_i psi^v_i(x),  w = sum W_i psi^w_i(x),
                                                 phi = sum Phi_i psi^phi_i(x)

with mode shapes normalised to unit tip value, so V_i, W_i are tip deflections / R and Phi_i tip twists [rad].

The residual is evaluated by Gauss quadrature of the weak (virtual-work) form; M, C(q0), K(q0) come from
differentiating it (complex step, exact to round-off), never from tabulated tensors.  Every routine accepts
complex arrays so that complex-step differentiation works.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..params import RotorParameters
from . import modes as _modes


@dataclass(frozen=True)
class SectionKinematics:
    """Deflections and their derivatives at the quadrature points (arrays of shape (n_points,)).

    d = d/dx, dot = d/dpsi.  Lengths / R, angles in rad.
    """

    v: np.ndarray
    v1: np.ndarray
    v2: np.ndarray
    w: np.ndarray
    w1: np.ndarray
    w2: np.ndarray
    phi: np.ndarray
    phi1: np.ndarray
    v_dot: np.ndarray
    v1_dot: np.ndarray
    w_dot: np.ndarray
    w1_dot: np.ndarray
    phi_dot: np.ndarray
    v_ddot: np.ndarray
    w_ddot: np.ndarray
    phi_ddot: np.ndarray


def _cumulative_matrices(w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Running-integral matrices on quadrature points: (A_in f)_g ~ int_0^x_g f, (A_out f)_g ~ int_x_g^1 f.

    Half weight at the node itself; w_g (A_in)_gh = w_h (A_out)_hg, which keeps the linearised Coriolis
    matrix exactly skew-symmetric.
    """
    n = len(w)
    a_in = np.tril(np.broadcast_to(w, (n, n)), -1) + np.diag(0.5 * w)
    a_out = np.triu(np.broadcast_to(w, (n, n)), 1) + np.diag(0.5 * w)
    return a_in, a_out


@dataclass(frozen=True)
class BladeModel:
    """Galerkin Hodges-Dowell model of the uniform hingeless blade.

    Parameters
    ----------
    params : RotorParameters
    n_lag, n_flap, n_torsion : number of uncoupled rotating modes per direction (default 4/4/3)
    n_gauss : quadrature points on 0 <= x <= 1

    Derived (set on construction): the calibrated stiffnesses ``lag_stiffness`` = EI_z*, ``flap_stiffness``
    = EI_y*, ``torsion_stiffness`` = GJ* (all / (m Omega^2 R^4)), and the mode shapes.
    """

    params: RotorParameters
    n_lag: int = 4
    n_flap: int = 4
    n_torsion: int = 3
    n_gauss: int = 80
    lag_stiffness: float = field(init=False)
    flap_stiffness: float = field(init=False)
    torsion_stiffness: float = field(init=False)
    x: np.ndarray = field(init=False, repr=False)
    weights: np.ndarray = field(init=False, repr=False)
    lag_modes: _modes.ModeShapes = field(init=False, repr=False)
    flap_modes: _modes.ModeShapes = field(init=False, repr=False)
    torsion_modes: _modes.ModeShapes = field(init=False, repr=False)
    _cum_in: np.ndarray = field(init=False, repr=False)
    _cum_out: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        for name in ("n_lag", "n_flap", "n_torsion"):
            n = getattr(self, name)
            if not (isinstance(n, (int, np.integer)) and 1 <= n <= 8):
                raise ValueError(f"BladeModel.{name} must be an integer from 1 to 8, got {n!r}")
        if not (isinstance(self.n_gauss, (int, np.integer)) and self.n_gauss >= 20):
            raise ValueError(f"BladeModel.n_gauss must be an integer >= 20, got {self.n_gauss!r}")
        p = self.params
        bend = _modes.bending_operators()
        tors = _modes.torsion_operators()
        ei_z = _modes.calibrate_bending_stiffness(p.omega_v, True, bend)
        ei_y = _modes.calibrate_bending_stiffness(p.omega_w, False, bend)
        g = _modes.calibrate_torsion_stiffness(p.omega_phi, p.kA_over_km_sq, p.propeller_factor, tors)
        x, w = _modes.gauss_points(self.n_gauss)
        lag = _modes.sample_modes(bend, *reversed(_modes.bending_eigen(bend, ei_z, True)), self.n_lag, x)
        flap = _modes.sample_modes(bend, *reversed(_modes.bending_eigen(bend, ei_y, False)), self.n_flap, x)
        torsion = _modes.sample_modes(tors, *reversed(_modes.torsion_eigen(tors, g, p.kA_over_km_sq,
                                                                            p.propeller_factor)),
                                      self.n_torsion, x)
        cum_in, cum_out = _cumulative_matrices(w)
        for name, value in (("lag_stiffness", ei_z), ("flap_stiffness", ei_y),
                            ("torsion_stiffness", g * p.km_sq), ("x", x), ("weights", w),
                            ("lag_modes", lag), ("flap_modes", flap), ("torsion_modes", torsion),
                            ("_cum_in", cum_in), ("_cum_out", cum_out)):
            object.__setattr__(self, name, value)

    # ------------------------------------------------------------------ bookkeeping
    @property
    def n_dof(self) -> int:
        return self.n_lag + self.n_flap + self.n_torsion

    @property
    def lag_slice(self) -> slice:
        return slice(0, self.n_lag)

    @property
    def flap_slice(self) -> slice:
        return slice(self.n_lag, self.n_lag + self.n_flap)

    @property
    def torsion_slice(self) -> slice:
        return slice(self.n_lag + self.n_flap, self.n_dof)

    def tip_deflections(self, q: np.ndarray) -> tuple:
        """(tip lag v(1), tip flap w(1), tip twist phi(1)) for coordinates q (..., n_dof): R, R, rad."""
        q = np.asarray(q)
        return (q[..., self.lag_slice].sum(-1), q[..., self.flap_slice].sum(-1),
                q[..., self.torsion_slice].sum(-1))

    def kinematics(self, q, q_dot=None, q_ddot=None) -> SectionKinematics:
        """Section deflections, slopes, curvatures and rates at the quadrature points."""
        zero = np.zeros(self.n_dof)
        q_dot = zero if q_dot is None else q_dot
        q_ddot = zero if q_ddot is None else q_ddot
        lv, lf, lt = self.lag_modes, self.flap_modes, self.torsion_modes
        V, W, P = q[self.lag_slice], q[self.flap_slice], q[self.torsion_slice]
        Vd, Wd, Pd = q_dot[self.lag_slice], q_dot[self.flap_slice], q_dot[self.torsion_slice]
        Vdd, Wdd, Pdd = q_ddot[self.lag_slice], q_ddot[self.flap_slice], q_ddot[self.torsion_slice]
        return SectionKinematics(
            v=V @ lv.values, v1=V @ lv.slopes, v2=V @ lv.curvatures,
            w=W @ lf.values, w1=W @ lf.slopes, w2=W @ lf.curvatures,
            phi=P @ lt.values, phi1=P @ lt.slopes,
            v_dot=Vd @ lv.values, v1_dot=Vd @ lv.slopes, w_dot=Wd @ lf.values, w1_dot=Wd @ lf.slopes,
            phi_dot=Pd @ lt.values,
            v_ddot=Vdd @ lv.values, w_ddot=Wdd @ lf.values, phi_ddot=Pdd @ lt.values)

    def project(self, lag_density, flap_density, torsion_density,
                lag_slope_density=None, flap_slope_density=None) -> np.ndarray:
        """Generalised forces int psi_i f dx (+ int psi_i' g dx) of force densities sampled at the points."""
        w = self.weights
        out = [self.lag_modes.values @ (w * lag_density),
               self.flap_modes.values @ (w * flap_density),
               self.torsion_modes.values @ (w * torsion_density)]
        if lag_slope_density is not None:
            out[0] = out[0] + self.lag_modes.slopes @ (w * lag_slope_density)
        if flap_slope_density is not None:
            out[1] = out[1] + self.flap_modes.slopes @ (w * flap_slope_density)
        return np.concatenate(out)

    # ------------------------------------------------------------------ the weak form
    def structural_residual(self, pitch: float, q, q_dot=None, q_ddot=None) -> np.ndarray:
        """Inertial + elastic + centrifugal + Coriolis part of the residual (no aerodynamics), (n_dof,).

        R_struct(q, q_dot, q_ddot) - Q_aero = 0 are the equations of motion (THEORY.md §2.1); pitch in rad.
        """
        p = self.params
        k = self.kinematics(q, q_dot, q_ddot)
        x, w = self.x, self.weights
        theta_s = p.structural_coupling * pitch + k.phi
        c, s = np.cos(theta_s), np.sin(theta_s)
        curv_v = k.v2 * c + k.w2 * s          # chordwise (stiff-axis) curvature
        curv_w = k.w2 * c - k.v2 * s          # flatwise curvature
        ei_z, ei_y, gj = self.lag_stiffness, self.flap_stiffness, self.torsion_stiffness
        moment_v = ei_z * curv_v * c - ei_y * curv_w * s
        moment_w = ei_z * curv_v * s + ei_y * curv_w * c
        twist_rate = k.phi1 + (k.v2 * k.w1 if p.kinematic_torsion else 0.0)
        torque = gj * twist_rate
        tension = _modes.tension(x) + 2.0 * (self._cum_out @ k.v_dot)
        coriolis = 2.0 * (self._cum_in @ (k.v1 * k.v1_dot + k.w1 * k.w1_dot))
        theta1 = pitch + k.phi
        km2 = p.km_sq

        lv, lf, lt = self.lag_modes, self.flap_modes, self.torsion_modes
        f_v0 = k.v_ddot - coriolis - k.v
        f_v1 = tension * k.v1
        f_v2 = moment_v + (torque * k.w1 if p.kinematic_torsion else 0.0)
        f_w0 = k.w_ddot
        f_w1 = tension * k.w1 + (torque * k.v2 if p.kinematic_torsion else 0.0)
        f_w2 = moment_w
        f_p0 = (km2 * k.phi_ddot + (ei_z - ei_y) * curv_v * curv_w
                + 0.5 * km2 * p.propeller_factor * np.sin(2.0 * theta1))
        f_p1 = torque + p.kA_sq * _modes.tension(x) * k.phi1
        r_v = lv.values @ (w * f_v0) + lv.slopes @ (w * f_v1) + lv.curvatures @ (w * f_v2)
        r_w = lf.values @ (w * f_w0) + lf.slopes @ (w * f_w1) + lf.curvatures @ (w * f_w2)
        r_p = lt.values @ (w * f_p0) + lt.slopes @ (w * f_p1)
        return np.concatenate([r_v, r_w, r_p])

    def kinetic_energy(self, q_dot) -> float:
        """Relative kinetic energy 1/2 int (v_dot^2 + w_dot^2 + k_m^2 phi_dot^2) dx (per m Omega^2 R^2 * R)."""
        k = self.kinematics(np.zeros(self.n_dof), q_dot)
        return 0.5 * float(self.weights @ (k.v_dot ** 2 + k.w_dot ** 2 + self.params.km_sq * k.phi_dot ** 2))
