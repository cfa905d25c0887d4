"""Run a plan: skip what the cache already holds, send the rest to an executor, record what happened.

A task whose artifact exists and reads back (key, checksum) is ``cached`` and never submitted. A corrupt
or truncated artifact is reported, discarded and recomputed. Everything else is submitted in dependency
order, each task with its upstream futures as dependencies; a worker re-checks the cache just before
computing (another worker may have finished the same key) and writes atomically, so a killed run loses at
most the tasks that were in flight, and two writers of one key leave one valid file.
"""

from __future__ import annotations

import logging
import os
import socket
import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .plan import Plan, Task
from .stages import Stage
from .store import ArtifactStore

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class TaskRecord:
    """What happened to one task in this run.

    status : computed | cached.
    cpu_s, wall_s : spent in this run (0 for a cached task).
    artifact_cpu_s : CPU time the stored result took when it was computed (from its sidecar).
    """

    stage: str
    key: str
    status: str
    cpu_s: float
    wall_s: float
    artifact_cpu_s: float | None  # None if the sidecar is missing
    note: str = ""

    def as_dict(self) -> dict[str, Any]:
        return {"stage": self.stage, "key": self.key, "status": self.status, "cpu_s": self.cpu_s,
                "wall_s": self.wall_s, "artifact_cpu_s": self.artifact_cpu_s,
                **({"note": self.note} if self.note else {})}


class TaskFailed(RuntimeError):
    """A stage raised while computing one task; the message names the stage and the sweep point."""


def describe_task(task: Task) -> str:
    """'stage at key=value, ...' from the task's sweep labels (or its pitch), for error messages."""
    where = dict(task.labels) or ({"pitch_deg": task.config["pitch_deg"]} if "pitch_deg" in task.config else {})
    return f"{task.stage} at " + ", ".join(f"{k}={v}" for k, v in where.items()) if where else task.stage


def execute_task(task: Task, store_root: str, stage: Stage) -> TaskRecord:
    """Compute one task and store its artifact (runs on a worker). Upstream artifacts are read from disk."""
    store = ArtifactStore(store_root)
    status, _ = store.probe(task.stage, task.key)
    if status == "ok":
        artifact_cpu_s = store.timing(task.stage, task.key).get("cpu_s")
        return TaskRecord(task.stage, task.key, "cached", 0.0, 0.0, artifact_cpu_s, "finished by another worker")
    upstream = {role: store.read(name, key) for role, (name, key) in task.upstream.items()}
    wall0, cpu0 = time.perf_counter(), time.process_time()
    try:
        output = stage.compute(task.config, upstream)
    except Exception as exc:
        raise TaskFailed(f"{describe_task(task)}: {exc}") from exc
    cpu_s, wall_s = time.process_time() - cpu0, time.perf_counter() - wall0
    store.write(task.stage, task.key, output.arrays, config=task.config, stage_version=stage.version,
                units=stage.units, meta=output.meta, code=task.code,
                timing={"cpu_s": cpu_s, "wall_s": wall_s, "host": socket.gethostname(), "pid": os.getpid(),
                        "finished_unix": time.time()})
    return TaskRecord(task.stage, task.key, "computed", cpu_s, wall_s, cpu_s)


def run_plan(plan: Plan, store: ArtifactStore, executor, registry: Mapping[str, Stage],
             progress: bool = False) -> list[TaskRecord]:
    """Execute every task of ``plan`` not already in ``store``; return one record per task, plan order."""
    removed = store.clean_stale_temporaries()
    if removed:
        log.info("removed %d temporary file(s) left by an interrupted run", len(removed))
    records: dict[str, TaskRecord] = {}
    notes: dict[str, str] = {}
    futures: dict[str, Any] = {}
    for task in plan.ordered():
        status, reason = store.probe(task.stage, task.key)
        if status == "ok":
            timing = store.timing(task.stage, task.key)
            records[task.key] = TaskRecord(task.stage, task.key, "cached", 0.0, 0.0,
                                           timing.get("cpu_s"))
            continue
        if status == "corrupt":
            log.warning("corrupt artifact, recomputing: %s", reason)
            notes[task.key] = f"replaced corrupt artifact ({reason})"
            store.discard(task.stage, task.key)
        deps = [futures[key] for _, key in task.upstream.values() if key in futures]
        futures[task.key] = executor.submit(execute_task, task, str(store.root), registry[task.stage],
                                            deps=deps, name=f"{task.stage}-{task.key[:16]}")
    total, done = len(futures), 0
    if total:
        log.info("%d task(s) cached, %d to compute on %s", len(records), total, type(executor).__name__)
    failures: list[BaseException] = []
    for future in executor.as_completed(futures.values()):
        try:
            record: TaskRecord = future.result()
        except Exception as exc:
            failures.append(exc)
            continue
        done += 1
        if record.key in notes:
            record = TaskRecord(**{**record.__dict__, "note": notes[record.key]})
        records[record.key] = record
        if progress:
            log.info("[%d/%d] %s %s %s in %.2f s", done, total, record.stage, record.key[:12], record.status,
                     record.wall_s)
    if failures:
        raise failures[0]
    return [records[task.key] for task in plan.ordered()]
