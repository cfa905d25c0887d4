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
from .report import (lost_roots, report_is_current, report_key, stopped_flutter_searches, unconverged_equilibria,
                     write_report)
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
    summary = _study_summary(plan, cfg)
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
        "unconverged_equilibria": unconverged_equilibria(plan, store),
        "stopped_flutter_searches": stopped_flutter_searches(plan, store),
        "lost_roots": lost_roots(plan, store),
    }
    _write_json(out / "manifest.json", manifest)
    log.info("study %s: %d computed, %d cached -> %s", cfg.study_name, manifest["n_computed"],
             manifest["n_cached"], out)
    return manifest


def _study_summary(plan, cfg: Config) -> dict[str, Any]:
    """What the report key and ``report.md`` carry besides the task keys (run_plan gives one record per task)."""
    return {"n_tasks": len(plan.tasks), "config": report_summary(cfg)}


def plan_status(cfg: Config, registry: Mapping[str, Stage] | None = None) -> dict[str, Any]:
    """What a run of ``cfg`` would do, without doing it: per stage (plan order) the number of tasks, how many
    the cache holds intact (``cached``) and how many would be computed (``to_compute``: missing, or corrupt,
    counted again in ``corrupt``), and whether the study's report is current.  Reads the cache; writes
    nothing."""
    registry = dict(registry or default_registry())
    plan = build_plan(cfg, registry)
    store = ArtifactStore(cache_dir(cfg))
    rows: dict[str, dict[str, Any]] = {}
    for task in plan.ordered():
        status, _ = store.probe(task.stage, task.key)
        row = rows.setdefault(task.stage, {"stage": task.stage, "tasks": 0, "cached": 0, "to_compute": 0,
                                           "corrupt": 0})
        row["tasks"] += 1
        row["cached" if status == "ok" else "to_compute"] += 1
        row["corrupt"] += status == "corrupt"
    key = report_key(plan, cfg.study_name, _study_summary(plan, cfg))
    return {"study": cfg.study_name, "stages": list(rows.values()), "n_tasks": len(plan.tasks),
            "n_cached": sum(r["cached"] for r in rows.values()),
            "n_to_compute": sum(r["to_compute"] for r in rows.values()),
            "report_current": report_is_current(study_dir(cfg), key), "skipped_stages": plan.skipped}


def format_plan_status(status: dict[str, Any]) -> str:
    """``plan_status`` as the text ``python -m pipeline ... dry_run=true`` prints."""
    lines = [f"study {status['study']} (dry run: nothing computed, no result written): "
             f"{status['n_tasks']} tasks, {status['n_cached']} cached, {status['n_to_compute']} to compute; report "
             f"{'current' if status['report_current'] else 'to write'}",
             f"  {'stage':14s} {'tasks':>6s} {'cached':>7s} {'to compute':>11s}"]
    for row in status["stages"]:
        corrupt = f"  ({row['corrupt']} corrupt)" if row["corrupt"] else ""
        lines.append(f"  {row['stage']:14s} {row['tasks']:6d} {row['cached']:7d} {row['to_compute']:11d}{corrupt}")
    return "\n".join(lines)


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
    if parts == ["hover"]:      # the rigid hover rotor is cfg.hover's: the Table-1 blade's groups do not enter
        for group in ("rotor", "structure", "mrom"):
            plain.pop(group, None)
        plain["solver"] = {"dpsi_deg": plain["solver"]["dpsi_deg"]}
        plain["sweep"] = {"pitch_deg": plain["sweep"]["pitch_deg"]}
        plain["wake"].pop("kind", None)            # hover.wake_models names the wakes the hover part runs
        for name in ("phasing", "blade_velocity"):   # perturbation settings of the aeroelastic chain
            plain["aero"].pop(name, None)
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
