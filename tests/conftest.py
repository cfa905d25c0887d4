import os

# The suite's matrices are small, so BLAS threads only oversubscribe the cores the dask-worker tests use
# (2 cores, test_panel_aeroelastic + test_pipeline_local_cluster back to back: 53-55 s with 2 BLAS threads,
# 32-40 s with 1; the whole suite in one process 7:19 uncapped, 6:00 capped, at the time). The README's command runs
# two pytest-xdist processes, one per core, so one BLAS thread each is all the cores there are. A cap the user
# set wins.
# This runs before numpy is first imported (pytest loads this file before any test module).
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
REFERENCE = REPO.parent / "shared" / "reference"


@pytest.fixture(scope="session")
def reference_dir() -> Path:
    if not REFERENCE.is_dir():
        pytest.fail(f"reference data not found at {REFERENCE} (the repository expects ../shared/reference)")
    return REFERENCE


def _coarse_flutter_case(n_chord: int, dpsi_deg: float, pitch_deg: float):
    """The flutter_boundary blade (omega 1.2 / 1.15 / 2.5; 2 lag, 2 flap, 2 torsion modes) on a coarse prescribed
    panel wake (n_chord x 6 panels, dpsi_deg step): (params, blade, aero, q0) with q0 the 2-D equilibrium."""
    import math

    from rotorcore.aero.panel_aero import PanelAerodynamics, PanelSettings, hover_wake
    from rotorcore.aero.strip import StripTheory
    from rotorcore.equilibrium import solve_equilibrium
    from rotorcore.params import RotorParameters
    from rotorcore.structure.beam import BladeModel

    params = RotorParameters(omega_v=1.2, omega_w=1.15, omega_phi=2.5)
    blade = BladeModel(params, n_lag=2, n_flap=2, n_torsion=2)
    settings = PanelSettings(wake_model="prescribed", n_chord=n_chord, n_span=6, dpsi=math.radians(dpsi_deg),
                             last_row_factor=1 - 1e-3)
    pitch = math.radians(pitch_deg)
    aero = PanelAerodynamics(params, settings, pitch, hover_wake(params, settings, pitch).model.wake)
    return params, blade, aero, solve_equilibrium(blade, StripTheory(params), pitch).q


@pytest.fixture(scope="session")
def coarse_flutter_case():
    """Builder of the coarse 3-D flutter-case chain: coarse_flutter_case(n_chord, dpsi_deg, pitch_deg)."""
    return _coarse_flutter_case
