"""Stand-in stages for testing the pipeline machinery without the physics.

They return artifacts of the same layout as the real stage adapters (so the report can run on them), from
simple closed-form expressions of their config (not physics). They exist only in the tests. Setting
STANDIN_SLEEP (seconds) makes every stand-in equilibrium slow, for the kill/resume test.

Run as a script (``python pipeline_standin.py +study=smoke paths.root=...``) it runs a study with these
stages, the way ``python -m pipeline`` does with the real ones.
"""

from __future__ import annotations

import math
import os
import sys
import time

import numpy as np

from pipeline.stages import StageOutput, is_available, unavailable_output


class _Standin:
    version = 1
    units: dict[str, str] = {}

    def __init__(self, name: str):
        self.name = name

    def available(self) -> bool:
        return True

    def __reduce__(self):
        return (_by_name, (self.name,))


class Geometry(_Standin):
    def compute(self, config, upstream):
        return StageOutput(arrays={"panels": np.full(4, config["pitch_deg"])})


class Influence(_Standin):
    def compute(self, config, upstream):
        return StageOutput(arrays={"A": upstream["geometry"].arrays["panels"] * 2.0})


class Basis(_Standin):
    def compute(self, config, upstream):
        return StageOutput(arrays={"modes": upstream["influence"].arrays["A"] + 1.0})


class Equilibrium(_Standin):
    def compute(self, config, upstream):
        time.sleep(float(os.environ.get("STANDIN_SLEEP", "0")))
        pitch_deg = config["pitch_deg"]
        if pitch_deg > 40.0:  # lets a test exercise the not-converged path
            return StageOutput(meta={**unavailable_output("stand-in: no equilibrium").meta, "converged": False})
        pitch, omega_v = math.radians(pitch_deg), config["rotor"]["omega_v"]
        return StageOutput(
            arrays={"pitch": np.asarray(pitch), "q": np.array([pitch, omega_v]),
                    "tip_lag": np.asarray(-0.01 * pitch / omega_v), "tip_flap": np.asarray(0.3 * pitch),
                    "tip_torsion": np.asarray(-0.05 * pitch), "thrust_coefficient": np.asarray(0.02 * pitch),
                    "inflow_ratio": np.asarray(0.1 * pitch), "iterations": np.asarray(3),
                    "residual_norm": np.asarray(1e-12)},
            meta={"converged": True})


class Linearize(_Standin):
    def compute(self, config, upstream):
        if not is_available(upstream["equilibrium"]):
            return unavailable_output("no equilibrium")
        q = upstream["equilibrium"].arrays["q"]
        return StageOutput(arrays={"K": np.diag(q + 1.0)})


class Eigen(_Standin):
    def compute(self, config, upstream):
        if not is_available(upstream["linearize"]):
            return unavailable_output("no linear system")
        k = np.diag(upstream["linearize"].arrays["K"])
        shift = 1e-3 * config["n_modes"]
        s = np.array([complex(0.05 * (k[0] - 1.0) - 0.01 - shift, k[1]), complex(-0.3, 1.1)])
        return StageOutput(arrays={"s": s, "order": np.array([1, 1]),
                                   "damping_ratio": -s.real / np.abs(s)},
                           meta={"mode": ["lag", "flap"]})


class Response(_Standin):
    def compute(self, config, upstream):
        n = round(config["revolutions"] * 360.0 / config["dpsi_deg"])
        psi = np.radians(config["dpsi_deg"]) * np.arange(n + 1)
        q0 = upstream["equilibrium"].arrays["q"][0]
        decay = config["perturbation"] * q0 * np.exp(-0.01 * psi)
        return StageOutput(arrays={"psi": psi, "tip_lag": decay * np.cos(psi), "tip_flap": decay,
                                   "tip_torsion": 0.1 * decay})


class Flutter(_Standin):
    def compute(self, config, upstream):
        # strip model: the swept range; panel model: the pitch grid of its eigen results
        grid = config.get("pitch_grid_deg")
        low, high = config["pitch_bracket_deg"] if grid is None else (min(grid), max(grid))
        # the stand-in lag mode of Eigen crosses zero at pitch = 0.2 rad (11.46 deg) for omega_v-free q
        crossing = 0.2 if config["mode"] == "lag" and math.radians(low) <= 0.2 <= math.radians(high) else math.nan
        return StageOutput(arrays={"critical_pitch": np.asarray(crossing)}, meta={"found": crossing == crossing})


_CLASSES = {"geometry": Geometry, "influence": Influence, "mrom": Basis, "equilibrium": Equilibrium,
            "linearize": Linearize, "eigen": Eigen, "response": Response, "flutter": Flutter}


def _by_name(name: str):
    return REGISTRY[name]


REGISTRY = {name: cls(name) for name, cls in _CLASSES.items()}


if __name__ == "__main__":
    from pipeline.app import compose_config, run_interruptible

    manifest = run_interruptible(compose_config(sys.argv[1:]), registry=REGISTRY)   # as python -m pipeline
    print(f"{manifest['n_computed']} computed, {manifest['n_cached']} cached")


class FailingLinearize(Linearize):
    """Raises for one pitch, as a stage with a bug would."""

    def compute(self, config, upstream):
        if math.isclose(float(upstream["equilibrium"].arrays["pitch"]), math.radians(4.0)):
            raise RuntimeError("stand-in linearize failure at 4 deg")
        return super().compute(config, upstream)

    def __reduce__(self):  # stays the failing stand-in on a dask worker
        return (FailingLinearize, (self.name,))


FAILING_REGISTRY = {**REGISTRY, "linearize": FailingLinearize("linearize")}
