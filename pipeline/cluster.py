"""Executors for the sweep, built from the ``cluster`` config group.

- ``sync``: in-process, tasks run one after the other at submission (tests, debugging, pdb), with the
  process's BLAS pool held at ``blas_threads`` while they run.
- ``local``: dask ``LocalCluster`` with ``n_workers`` worker processes x ``threads_per_worker`` threads and
  the BLAS/OpenMP thread pools capped at ``blas_threads`` in every worker, so 2 workers use 2 cores.  The
  workers start without dask's default ``MALLOC_TRIM_THRESHOLD_=65536`` (``WORKER_ENV_UNSET``): with it glibc
  hands every freed block above 64 KiB back to the kernel, and the panel stages, which allocate and free
  arrays of tens of MB, lose much of their time to page faults (3-D chain at one pitch, 8 deg: 1.3-2.2x the
  wall time with the host's state, system time 6x, ``benchmarks/worker_malloc_trim.py``).  An explicit
  ``MALLOC_TRIM_THRESHOLD_`` in the environment of the run is still passed on.
- ``address``: a ``distributed.Client`` connected to an existing scheduler (``cluster.address``), the way
  to use any real cluster whose workers see the same ``outputs/`` folder.
- ``slurm``: ``dask_jobqueue.SLURMCluster`` with the options under ``cluster.jobqueue`` (:func:`slurm_options`),
  scaled to ``n_workers`` jobs.  Each job script starts by capping BLAS at ``blas_threads`` and by taking
  ``MALLOC_TRIM_THRESHOLD_`` out of the compute node's ``pre-spawn-environ`` (the dask config variable of
  :data:`WORKER_CONFIG_ENV`), so the workers there run as the local ones do; a ``job_script_prologue`` of the
  site (``module load ...``) follows those lines.

All of them expose ``submit(fn, *args, deps=[...]) -> future`` and ``as_completed(futures)``.
"""

from __future__ import annotations

import contextlib
import logging
import os
from collections.abc import Iterable, Iterator
from typing import Any

from .config import ClusterConfig, ClusterKind

BLAS_ENV_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "VECLIB_MAXIMUM_THREADS",
                 "NUMEXPR_NUM_THREADS")
#: variables of dask's ``distributed.nanny.pre-spawn-environ`` that the local workers do not get
WORKER_ENV_UNSET = ("MALLOC_TRIM_THRESHOLD_",)
#: the same for workers started elsewhere (``cluster=slurm`` job scripts, or by hand for ``cluster=address``):
#: dask reads this variable as config, a None value drops the variable from what its nanny sets before
#: spawning the worker (a value exported in the worker's own environment still reaches it)
WORKER_CONFIG_ENV = ("DASK_DISTRIBUTED__NANNY__PRE_SPAWN_ENVIRON",
                     "{" + ", ".join(f"'{name}': None" for name in WORKER_ENV_UNSET) + "}")


class _DoneFuture:
    """Result holder of the sync executor (the task already ran when it was submitted)."""

    def __init__(self, fn, args):
        self._result = self._error = None
        try:
            self._result = fn(*args)
        except Exception as exc:  # re-raised by result(), as a dask future would
            self._error = exc

    def result(self) -> Any:
        if self._error is not None:
            raise self._error
        return self._result

    def exception(self) -> BaseException | None:
        return self._error


def _reraise(exc: BaseException):
    raise exc


class SyncExecutor:
    """Runs every task immediately, in the caller's process, with this process's BLAS thread pool held at
    ``blas_threads`` (threadpoolctl; restored by ``close``; None leaves it as the environment set it).

    One thread is the default, as in every worker of the dask executors: on this code's products (wake-sized
    matrices times a few dozen columns, hundreds of times per root search) a two-thread OpenBLAS pool costs more
    than it gains.  Measured on 2 cores (``benchmarks/bench_sync_blas_threads.py``, one pitch of the 3-D chain):
    the direct roots 4.7x / 4.5x faster with 1 thread at a 5 / 2.5 deg step, the chain 1.75x / 1.86x, the
    other parts within 10 %; the flutter onset at a 1.25 deg step (docs/VALIDATION.md, "Harmonic motion")
    7:00 wall with 2 threads, 3:41 with 1, the same to 2e-9 deg."""

    n_workers = 1

    def __init__(self, blas_threads: int | None = None):
        self._limits = None
        if blas_threads is not None:
            from threadpoolctl import threadpool_limits

            self._limits = threadpool_limits(limits=int(blas_threads), user_api="blas")

    def submit(self, fn, *args, deps: Iterable[Any] = (), name: str | None = None) -> _DoneFuture:
        failed = next((dep for dep in deps if dep.exception() is not None), None)
        if failed is not None:  # an upstream failure propagates to the dependants, as it does on dask
            return _DoneFuture(_reraise, (failed.exception(),))
        return _DoneFuture(fn, args)

    def as_completed(self, futures: Iterable[_DoneFuture]) -> Iterator[_DoneFuture]:
        yield from futures

    def close(self) -> None:
        if self._limits is not None:
            self._limits.restore_original_limits()
            self._limits = None


class DaskExecutor:
    """Wraps a ``distributed.Client``; dependencies are passed as futures so dask orders the tasks."""

    def __init__(self, client, cluster=None, local: bool = False):
        from ._worker_logging import IgnoreInterrupt, QuietTaskFailures

        self.client = client
        self.cluster = cluster
        # a stage's error is reported once by the run (pipeline.app); not also as the worker's "Compute Failed"
        client.register_plugin(QuietTaskFailures())
        if local:   # workers in this process group: Ctrl-C is the run's to report (pipeline._worker_logging)
            client.register_plugin(IgnoreInterrupt())

    @property
    def n_workers(self) -> int:
        return len(self.client.scheduler_info().get("workers", {}))

    def submit(self, fn, *args, deps: Iterable[Any] = (), name: str | None = None):
        return self.client.submit(_run_after, fn, args, list(deps), key=name, pure=False, retries=0)

    def as_completed(self, futures):
        from distributed import as_completed

        return as_completed(list(futures))

    def close(self) -> None:
        with contextlib.suppress(Exception):
            self.client.close()
        if self.cluster is not None:
            with contextlib.suppress(Exception):
                self.cluster.close()


def _run_after(fn, args, _deps):
    """Worker-side call; ``_deps`` are the (already resolved) upstream results, only an ordering device."""
    return fn(*args)


def blas_environment(threads: int) -> dict[str, str]:
    return {name: str(threads) for name in BLAS_ENV_VARS}


def slurm_options(cluster: ClusterConfig) -> dict[str, Any]:
    """Keyword arguments of ``dask_jobqueue.SLURMCluster`` for ``cluster=slurm``: everything under
    ``cluster.jobqueue``, with its ``job_script_prologue`` (if any) after the lines that cap BLAS at
    ``cluster.blas_threads`` and keep dask's ``MALLOC_TRIM_THRESHOLD_`` from the workers
    (:data:`WORKER_CONFIG_ENV`)."""
    options = dict(cluster.jobqueue)
    site = options.pop("job_script_prologue", None) or []
    if isinstance(site, str):
        site = [site]
    name, value = WORKER_CONFIG_ENV
    ours = [f"export {k}={v}" for k, v in blas_environment(cluster.blas_threads).items()]
    ours.append(f"export {name}=\"{value}\"")
    options["job_script_prologue"] = ours + [str(line) for line in site]
    return options


def make_executor(cluster: ClusterConfig):
    """Build the executor selected by ``cluster.kind`` (see module docstring)."""
    kind = ClusterKind(cluster.kind)
    if kind is ClusterKind.sync:
        return SyncExecutor(cluster.blas_threads)
    from distributed import Client

    # the scheduler runs in this process; its INFO chatter would drown the sweep's progress lines
    logging.getLogger("distributed").setLevel(logging.WARNING)
    if kind is ClusterKind.local:
        from distributed import LocalCluster

        env = blas_environment(cluster.blas_threads)
        # Worker processes start with these variables, before numpy loads its BLAS.
        saved = {name: os.environ.get(name) for name in env}
        os.environ.update(env)
        import dask

        # (a None value removes a pre-spawn variable; one set in os.environ still wins, as dask documents)
        unset = {f"distributed.nanny.pre-spawn-environ.{name}": None for name in WORKER_ENV_UNSET}
        try:
            with dask.config.set(unset):
                local = LocalCluster(n_workers=cluster.n_workers, threads_per_worker=cluster.threads_per_worker,
                                     processes=True, dashboard_address=None, env=env,
                                     silence_logs=logging.WARNING)
        finally:
            for name, value in saved.items():
                if value is None:
                    os.environ.pop(name, None)
                else:
                    os.environ[name] = value
        return DaskExecutor(Client(local), local, local=True)
    if kind is ClusterKind.address:
        return DaskExecutor(Client(cluster.address))
    if kind is ClusterKind.slurm:
        try:
            from dask_jobqueue import SLURMCluster
        except ImportError as exc:
            raise RuntimeError("cluster=slurm needs dask-jobqueue: pip install 'rotor-mrom[slurm]'") from exc
        slurm = SLURMCluster(**slurm_options(cluster))
        slurm.scale(jobs=cluster.n_workers)
        return DaskExecutor(Client(slurm), slurm)
    raise ValueError(f"cluster.kind: unknown kind {kind!r}")
