"""Run one study: plan -> cached/compute on the executor -> report -> manifest.

``run_study`` is what ``python -m pipeline`` calls after the config is composed and validated; tests call
it directly with ``cluster=sync`` and stand-in registries.
"""

from __future__ import annotations

import dataclasses
import json
from enum import Enum
import logging
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from . import __version__
from .cluster import make_executor
from .cache import to_plain
from .config import Config
from .plan import build_plan
from .report import report_is_current, report_key, write_report
from .stages import Stage, default_registry
from .store import ArtifactStore, atomic_write_bytes, clean_stale_temporaries
from .sweep import run_plan

log = logging.getLogger(__name__)


def cache_dir(cfg: Config) -> Path:
    return Path(cfg.paths.root) / "cache"


def study_dir(cfg: Config, study: str | None = None) -> Path:
    return Path(cfg.paths.root) / "studies" / (study or cfg.study_name)


def run_study(cfg: Config, registry: Mapping[str, Stage] | None = None, executor=None) -> dict[str, Any]:
    """Run the study described by ``cfg``; return the manifest (also written to the study folder)."""
    registry = dict(registry or default_registry())
    plan = build_plan(cfg, registry)  # raises before anything is written if a stage is unavailable
    store = ArtifactStore(cache_dir(cfg))
    own_executor = executor is None
    wall0 = time.perf_counter()
    if own_executor:
        executor = make_executor(cfg.cluster)
    try:
        records = run_plan(plan, store, executor, registry, progress=cfg.cluster.progress)
    finally:
        if own_executor:
            executor.close()

    out = study_dir(cfg)
    clean_stale_temporaries(out)
    summary = {"n_tasks": len(records), "config": report_summary(cfg)}
    key = report_key(plan, cfg.study_name, summary)
    if report_is_current(out, key):
        report_record = {"stage": "report", "key": key, "status": "cached", "cpu_s": 0.0, "wall_s": 0.0,
                         "artifact_cpu_s": None}
    else:
        cpu0, t0 = time.process_time(), time.perf_counter()
        write_report(plan, store, out, cfg.study_name, key, summary)
        report_record = {"stage": "report", "key": key, "status": "computed",
                         "cpu_s": time.process_time() - cpu0, "wall_s": time.perf_counter() - t0}
        report_record["artifact_cpu_s"] = report_record["cpu_s"]
    stages = [r.as_dict() for r in records] + [report_record]
    manifest = {
        "study": cfg.study_name, "package_version": __version__,
        "n_computed": sum(s["status"] == "computed" for s in stages),
        "n_cached": sum(s["status"] == "cached" for s in stages),
        "cpu_s": sum(s["cpu_s"] for s in stages),
        "wall_s": time.perf_counter() - wall0,
        "stages": stages,
        "skipped_stages": plan.skipped,
    }
    _write_json(out / "manifest.json", manifest)
    log.info("study %s: %d computed, %d cached -> %s", cfg.study_name, manifest["n_computed"],
             manifest["n_cached"], out)
    return manifest


def report_summary(cfg: Config) -> dict[str, Any]:
    """The config groups that shape the results, as plain data (printed in report.md)."""
    groups = {"rotor": cfg.rotor, "aero": cfg.aero, "structure": cfg.structure, "solver": cfg.solver,
              "sweep": cfg.sweep}
    parts = [getattr(p, "value", p) for p in cfg.parts]
    if cfg.aero.model.value == "panel3d" or "hover" in parts:
        groups.update(wake=cfg.wake, mrom=cfg.mrom)
    if "hover" in parts:
        groups["hover"] = cfg.hover
    plain = {name: to_plain(_as_dict(value)) for name, value in groups.items()}
    if parts != ["aeroelastic"]:
        plain["parts"] = {"parts": parts}
    if "hover" in parts:
        from .hover_report import reference_digests

        plain["reference_data"] = reference_digests(plain["hover"])
    if "sharpe" in parts:       # the measurements enter the report key through their digest
        from .sharpe import file_digest

        csv = cfg.sharpe.measured_damping_csv
        plain["sharpe"] = {"blade_properties": to_plain(dict(cfg.sharpe.blade_properties)),
                           "measured_damping_csv": csv, "measured_sha256": file_digest(csv) if csv else None,
                           "rotor_speed_rpm": cfg.sharpe.rotor_speed_rpm}
    plain["aero"] = {k: v for k, v in plain["aero"].items() if v is not None}
    return plain


def _as_dict(value: Any) -> Any:
    if dataclasses.is_dataclass(value):
        return {f.name: _as_dict(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, (list, tuple)):
        return [_as_dict(v) for v in value]
    if isinstance(value, Enum):
        return value.value
    return value


def _write_json(path: Path, data: Any) -> None:
    atomic_write_bytes(path, (json.dumps(data, indent=1) + "\n").encode())
