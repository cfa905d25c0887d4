"""Benchmark of the fixed cost of a study run: building its plan (stage keys with code fingerprints).

    python benchmarks/bench_plan_overhead.py [--study paper] [--repeat 3]

``python -m pipeline`` builds the plan twice (the precheck before Hydra starts, then the job), and every
stage's key carries the fingerprint of its code closure (``pipeline.fingerprint``: the ``ast`` of every
rotorcore module it imports). Most of rotorcore is in every stage's closure. Three ways, measured in this one
run on the same plan:

- per stage (the previous code): every stage parses its whole closure again (the memos are cleared before
  each stage's fingerprint);
- memo, first plan: each file parsed once per process;
- memo, second plan: what the job's plan costs after the precheck's.

The plans' keys are compared: all three give the same keys.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from pipeline import fingerprint  # noqa: E402
from pipeline.app import compose_config  # noqa: E402
from pipeline.plan import build_plan  # noqa: E402
from pipeline.stages import default_registry  # noqa: E402


def _clear():
    fingerprint._code_text_memo.cache_clear()
    fingerprint._imports_memo.cache_clear()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--study", default="paper")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    cfg = compose_config([f"+study={args.study}", "cluster=sync"])
    registry = default_registry()

    original = fingerprint.code_fingerprint

    def per_stage(modules, followed=fingerprint.FOLLOWED_PACKAGES):
        _clear()
        return original(modules, followed)

    times = {"per stage (previous)": [], "memo, first plan": [], "memo, second plan": []}
    keys = {}
    for _ in range(args.repeat):
        import pipeline.plan as plan_module

        plan_module.code_fingerprint = per_stage
        try:
            t = time.perf_counter()
            keys["per stage (previous)"] = sorted(build_plan(cfg, registry).tasks)
            times["per stage (previous)"].append(time.perf_counter() - t)
        finally:
            plan_module.code_fingerprint = original
        _clear()
        for name in ("memo, first plan", "memo, second plan"):
            t = time.perf_counter()
            keys[name] = sorted(build_plan(cfg, registry).tasks)
            times[name].append(time.perf_counter() - t)
    n_tasks = len(keys["memo, first plan"])
    print(f"study {args.study}: {n_tasks} tasks, best of {args.repeat} plan builds")
    base = min(times["per stage (previous)"])
    for name, values in times.items():
        print(f"  {name:22s} {min(values):7.3f} s   ratio to previous {min(values) / base:6.3f}")
    print("  same keys:", all(k == keys["per stage (previous)"] for k in keys.values()))
    cli_before = 2 * base
    cli_after = min(times["memo, first plan"]) + min(times["memo, second plan"])
    print(f"  per `python -m pipeline` run (two plans): {cli_before:.2f} s -> {cli_after:.2f} s "
          f"({cli_before / cli_after:.1f}x less)")


if __name__ == "__main__":
    main()
