"""pipeline: orchestration of rotor-mrom studies (Hydra configs, stage cache in HDF5, dask sweeps, reports).

All file I/O of the project lives here; the physics lives in :mod:`rotorcore`. A stage adapter is thin:
config subset -> rotorcore call -> artifact (see ``pipeline.stages``).
"""

from importlib.metadata import PackageNotFoundError, version as _dist_version

try:
    __version__ = _dist_version("rotor-mrom")
except PackageNotFoundError:  # running from a source tree that was never installed
    __version__ = "0.0.0+unknown"
