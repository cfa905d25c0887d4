"""Timing helper shared by the benchmark scripts. It imports nothing but the standard library and changes no
``sys.path``, so a script that measures another revision's rotorcore (bench_root_tracking.py) can use it."""

from __future__ import annotations

import math
import time


def best_of(fn, repeats=3):
    """(best wall time [s] over ``repeats`` calls of fn, fn's last result)."""
    best, out = math.inf, None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out
