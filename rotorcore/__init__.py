"""rotorcore: physics of a hingeless rotor blade in hover (pure numpy/scipy, numba for one kernel; no I/O).

Conventions (stated once, used everywhere)
-----------------------------------------
Frames
    Rotating blade frame: x radial along the undeformed elastic axis (quarter chord), y = z cross x in the
    direction of rotation (towards the leading edge), z along the rotor angular velocity Omega (thrust up).
Signs
    Lead-lag v is positive in lead (+y), flap w positive up (+z), elastic twist phi positive nose-up.
    Collective pitch theta positive nose-up; theta1 = theta + phi.
Nondimensionalisation
    Lengths by R, time by 1/Omega (psi = Omega t), distributed forces by m Omega^2 R, distributed moments by
    m Omega^2 R^2, stiffnesses EI* = EI / (m Omega^2 R^4), GJ* = GJ / (m Omega^2 R^4). Eigenvalues s are per rev
    (divided by Omega); damping is reported as -Re(s) (the Hodges-Ormiston sigma/Omega) and as zeta = -Re s/|s|.
Units at the API
    Angles are radians inside rotorcore unless a name ends in ``_deg``.
"""

__version__ = "0.1.0"

from .params import RotorParameters
from .structure.beam import BladeModel
from .aero.strip import ProfileDrag, StripTheory
from .equilibrium import Equilibrium, EquilibriumError, solve_equilibrium
from .linear import LinearSystem, linearize
from .stability import Roots, eigenanalysis, flutter_onset, root_locus
from .response import TimeResponse, time_response

__all__ = ["RotorParameters", "BladeModel", "StripTheory", "ProfileDrag", "Equilibrium", "EquilibriumError",
           "solve_equilibrium", "LinearSystem", "linearize", "Roots", "eigenanalysis", "flutter_onset",
           "root_locus", "TimeResponse", "time_response"]
