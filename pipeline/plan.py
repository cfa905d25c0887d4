"""Expansion of a study config into a deduplicated graph of stage tasks with content keys.

The sweep is the cross product configurations x omega_v x pitch_deg x methods x n_modes. Each task's key is
``cache.stage_key(stage, version, config subset, upstream keys, code fingerprint)``, and tasks are deduplicated by key, so a
point shared by two sweep entries (e.g. the strip model for several n_modes) is computed once. What each
stage's subset contains decides what a config change recomputes:

- geometry (panel): blade geometry fields of the rotor, aero panel fields, wake, time step, pitch
- influence, mrom basis (panel): only their upstream keys
- equilibrium: the whole rotor, structure, aero model, Newton settings, pitch (+ influence key)
- linearize: rotor, structure, aero (+ equilibrium key)
- eigen / response: method, n_modes, static correction, time-step settings (+ linearize, mrom keys)
- flutter: rotor, structure, aero, mode family, pitch bracket [min, max] of sweep.pitch_deg

So changing rotor.omega_v keeps geometry/influence/mrom, changing n_modes keeps everything up to linearize,
and adding a pitch adds only that pitch's tasks (the flutter search is redone only if the pitch range grows).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from .cache import stage_key, to_plain
from .config import AeroModel, Config, Method, rotor_variants
from .fingerprint import code_fingerprint
from .stages import STAGE_ORDER, Stage, StageUnavailable


@dataclass(frozen=True)
class Task:
    """One stage evaluation.

    upstream : role -> (stage name, key) of the artifacts this task reads.
    labels : sweep coordinates of the (first) point that needs this task, used by the report.
    code : fingerprint of the source code that computes the stage (part of the key).
    """

    stage: str
    key: str
    config: dict[str, Any]
    upstream: dict[str, tuple[str, str]]
    labels: dict[str, Any] = field(default_factory=dict)
    code: str = ""


@dataclass
class Plan:
    """Tasks in dependency order (upstream first), keyed by stage key."""

    tasks: dict[str, Task] = field(default_factory=dict)
    skipped: dict[str, str] = field(default_factory=dict)  # stage -> why it is not part of this study

    def add(self, task: Task) -> Task:
        return self.tasks.setdefault(task.key, task)

    def by_stage(self, stage: str) -> list[Task]:
        return [t for t in self.tasks.values() if t.stage == stage]

    def ordered(self) -> list[Task]:
        rank = {name: i for i, name in enumerate(STAGE_ORDER)}
        return sorted(self.tasks.values(), key=lambda t: rank[t.stage])  # stable: keeps insertion order


_GEOMETRY_ROTOR_FIELDS = ("chord_over_R", "n_blades")


def _unique_floats(values) -> list[float]:
    return sorted({float(v) for v in values})


def build_plan(cfg: Config, registry: Mapping[str, Stage]) -> Plan:
    """Expand ``cfg`` into tasks; raise StageUnavailable if a selected stage has no physics yet."""
    plan = Plan()
    aero_model = AeroModel(cfg.aero.model)
    panel = aero_model is AeroModel.panel3d
    aero = to_plain({"model": aero_model.value} if not panel else
                    {"model": aero_model.value, "n_chordwise": cfg.aero.n_chordwise,
                     "n_spanwise": cfg.aero.n_spanwise, "root_cutout": cfg.aero.root_cutout,
                     "airfoil": cfg.aero.airfoil})
    structure = to_plain(vars(cfg.structure))
    newton = to_plain({"tol": cfg.solver.equilibrium_tol, "max_iter": cfg.solver.equilibrium_max_iter,
                       "continuation_step_deg": cfg.solver.continuation_step_deg})
    wake = to_plain(vars(cfg.wake))
    eigen_pitches = _unique_floats(cfg.sweep.pitch_deg)
    response_pitches = _unique_floats(cfg.sweep.response_pitch_deg)
    all_pitches = sorted(set(eigen_pitches) | set(response_pitches))
    methods = [Method(m) for m in cfg.sweep.methods]
    n_modes_list = sorted({int(n) for n in cfg.sweep.n_modes})

    needed = ["equilibrium", "linearize", "eigen"]
    if panel:
        needed = ["geometry", "influence", "mrom", *needed]
    if response_pitches:
        needed.append("response")
    if cfg.sweep.flutter_modes:
        needed.append("flutter")
    reasons = {"geometry": f"aero={aero_model.value} has no panel geometry or wake",
               "influence": f"aero={aero_model.value} has no influence matrices",
               "mrom": f"aero={aero_model.value} has no wake eigenmodes",
               "response": "sweep.response_pitch_deg is empty",
               "flutter": "sweep.flutter_modes is empty"}
    plan.skipped = {name: why for name, why in reasons.items() if name not in needed}
    for name in needed:
        if name not in registry or not registry[name].available():
            if name in ("geometry", "influence", "mrom"):
                raise StageUnavailable(f"aero={aero_model.value} is not available yet (stage '{name}' has no "
                                       "implementation in this version)")
            raise StageUnavailable(f"stage '{name}' is not available: its rotorcore module cannot be imported")

    code = {name: code_fingerprint(getattr(registry[name], "code_modules", ())) for name in needed}

    def task(stage: str, config: dict[str, Any], upstream: dict[str, tuple[str, str]],
             labels: dict[str, Any]) -> Task:
        key = stage_key(stage, registry[stage].version, config, {r: k for r, (_, k) in upstream.items()},
                        code=code[stage])
        return plan.add(Task(stage=stage, key=key, config=config, upstream=upstream, labels=labels,
                             code=code[stage]))

    for label, rotor in rotor_variants(cfg):
        rotor = to_plain(rotor)
        point = {"aero_model": aero_model.value, "configuration": label, "omega_v": rotor["omega_v"],
                 "omega_w": rotor["omega_w"], "omega_phi": rotor["omega_phi"]}
        physics = {"rotor": rotor, "structure": structure, "aero": aero}
        panel_up: dict[float, dict[str, tuple[str, str]]] = {}
        for pitch in all_pitches:
            at = {**point, "pitch_deg": pitch}
            if panel:
                geometry = task("geometry", {
                    "rotor": {k: rotor[k] for k in _GEOMETRY_ROTOR_FIELDS}, "aero": aero, "wake": wake,
                    "dpsi_deg": float(cfg.solver.dpsi_deg), "pitch_deg": pitch}, {}, at)
                influence = task("influence", {}, {"geometry": ("geometry", geometry.key)}, at)
                basis = task("mrom", {}, {"influence": ("influence", influence.key)}, at)
                panel_up[pitch] = {"influence": ("influence", influence.key), "mrom": ("mrom", basis.key)}
            eq = task("equilibrium", {**physics, "newton": newton, "pitch_deg": pitch},
                      {r: v for r, v in panel_up.get(pitch, {}).items() if r == "influence"}, at)
            lin = task("linearize", physics, {"equilibrium": ("equilibrium", eq.key),
                                              **{r: v for r, v in panel_up.get(pitch, {}).items()
                                                 if r == "influence"}}, at)
            for method in methods:
                for n_modes in (n_modes_list if method is Method.mrom else [0]):
                    variant = {"method": method.value, "n_modes": n_modes,
                               "static_correction": bool(cfg.mrom.static_correction) if method is Method.mrom
                               else False}
                    if panel:
                        variant["dpsi_deg"] = float(cfg.solver.dpsi_deg)
                    labels = {**at, **variant}
                    up = {"linearize": ("linearize", lin.key), "equilibrium": ("equilibrium", eq.key)}
                    if method is Method.mrom:
                        up["mrom"] = panel_up[pitch]["mrom"]
                    if pitch in eigen_pitches:
                        task("eigen", {**physics, **variant}, up, labels)
                    if pitch in response_pitches:
                        task("response", {**physics, **variant,
                                          "dpsi_deg": float(cfg.solver.dpsi_deg),
                                          "revolutions": float(cfg.solver.response_revolutions),
                                          "perturbation": float(cfg.solver.response_perturbation)}, up, labels)
        bracket = [min(eigen_pitches), max(eigen_pitches)]
        for mode in (cfg.sweep.flutter_modes if bracket[1] > bracket[0] else []):
            mode_name = getattr(mode, "value", mode)
            task("flutter", {**physics, "mode": mode_name, "pitch_bracket_deg": bracket,
                             "n_scan": int(cfg.solver.flutter_n_scan)}, {},
                 {**point, "method": "direct", "n_modes": 0, "mode": mode_name})
    return plan
