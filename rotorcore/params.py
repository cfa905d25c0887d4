"""Rotor and blade parameters (the paper's Table 1) and the quantities derived from them.

All values are nondimensional (see ``rotorcore`` for the scales).  Frequencies are rotating frequencies
divided by Omega at zero collective, including centrifugal stiffening (and, for torsion, the propeller
moment and the trapeze term T k_A^2 phi'').
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class RotorParameters:
    """Hingeless uniform blade in hover.

    omega_v, omega_w, omega_phi : first rotating lag, flap, torsion frequency / Omega at theta = 0  [-]
    kA_over_km_sq : (K_A/K_m)^2, polar radius of gyration of the tension-carrying area over K_m, squared  [-]
    km_over_R : K_m/R, mass radius of gyration of the section  [-]
    km1_over_km2 : K_m1/K_m2 (0 = flat-plate mass distribution, full propeller moment)  [-]
    lock_number : gamma = 3 rho a c R / m  [-]
    chord_over_R : c/R  [-]
    cd0 : profile drag coefficient  [-]
    lift_slope : a  [1/rad]
    n_blades : number of blades
    structural_coupling : R of Hodges-Ormiston: bending principal axes rotate by R*theta + phi (1 = uniform
        Hodges-Dowell blade, all flexibility outboard of the pitch bearing)
    kinematic_torsion : include the Hodges-Dowell kinematic torsion kappa = phi' + v'' w'
    """

    omega_v: float = 0.7
    omega_w: float = 1.15
    omega_phi: float = 5.0
    kA_over_km_sq: float = 1.5
    km_over_R: float = 0.025
    km1_over_km2: float = 0.0
    lock_number: float = 5.0
    chord_over_R: float = math.pi / 40.0
    cd0: float = 0.01
    lift_slope: float = 2.0 * math.pi
    n_blades: int = 2
    structural_coupling: float = 1.0
    kinematic_torsion: bool = True

    def __post_init__(self):
        positive = ("omega_v", "omega_w", "omega_phi", "km_over_R", "lock_number", "chord_over_R", "lift_slope")
        for name in positive:
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"RotorParameters.{name} must be a positive finite number, got {value!r}")
        for name in ("kA_over_km_sq", "km1_over_km2", "cd0"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                raise ValueError(f"RotorParameters.{name} must be a non-negative finite number, got {value!r}")
        if self.km1_over_km2 > 1:
            raise ValueError(f"RotorParameters.km1_over_km2 must lie in [0, 1], got {self.km1_over_km2!r}")
        if not (isinstance(self.n_blades, int) and self.n_blades >= 1):
            raise ValueError(f"RotorParameters.n_blades must be an integer >= 1, got {self.n_blades!r}")
        if not 0.0 <= self.structural_coupling <= 1.0:
            raise ValueError(f"RotorParameters.structural_coupling must lie in [0, 1], got {self.structural_coupling!r}")
        if self.omega_w <= 1.0:
            raise ValueError(
                f"RotorParameters.omega_w = {self.omega_w!r}: a cantilever's rotating flap frequency exceeds the "
                "centrifugal (rigid, root-hinged) value 1/rev; choose omega_w > 1")
        if self.chord_over_R * self.n_blades >= math.pi:
            raise ValueError(f"RotorParameters: solidity {self.solidity:.3f} >= 1 is not a rotor")
        # The torsion lower bound (GJ -> 0) depends on the trapeze term and is checked in calibration.

    @property
    def solidity(self) -> float:
        """sigma = N_b c / (pi R)."""
        return self.n_blades * self.chord_over_R / math.pi

    @property
    def density_ratio(self) -> float:
        """rho R^2 / m = gamma / (3 a c/R): the only air-density combination the 3-D BEM needs."""
        return self.lock_number / (3.0 * self.lift_slope * self.chord_over_R)

    @property
    def km_sq(self) -> float:
        """(k_m/R)^2."""
        return self.km_over_R ** 2

    @property
    def kA_sq(self) -> float:
        """(k_A/R)^2 = (K_A/K_m)^2 (k_m/R)^2."""
        return self.kA_over_km_sq * self.km_sq

    @property
    def propeller_factor(self) -> float:
        """(K_m2^2 - K_m1^2) / K_m^2 with K_m^2 = K_m1^2 + K_m2^2."""
        r = self.km1_over_km2 ** 2
        return (1.0 - r) / (1.0 + r)

    @property
    def drag_ratio(self) -> float:
        """Cd0 / a."""
        return self.cd0 / self.lift_slope
