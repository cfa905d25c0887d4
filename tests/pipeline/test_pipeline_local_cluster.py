"""The default cluster=local path: 2 dask worker processes with BLAS capped at one thread give the same
tables as the in-process run."""

import os

from manifest_helpers import statuses
from pipeline_standin import REGISTRY

from pipeline.cluster import BLAS_ENV_VARS, make_executor
from pipeline.report import TABLES
from pipeline.run import run_study


def _blas_env():
    return {name: os.environ.get(name) for name in BLAS_ENV_VARS}


def _trim_env():
    return os.environ.get("MALLOC_TRIM_THRESHOLD_")


def _sigint_disposition():
    import signal

    return "ignored" if signal.getsignal(signal.SIGINT) is signal.SIG_IGN else "handled"


def test_local_cluster_runs_sweep_on_two_single_threaded_workers(compose, outputs, tmp_path):
    import signal

    local_cfg = compose("+study=smoke", "cluster=local", "sweep.pitch_deg=[0,3,6,9]")
    parent = _trim_env()
    # as in a terminal: this process handles Ctrl-C (a shell starting a job in the background, e.g. `cmd &` in a
    # script, hands it SIGINT ignored, which its workers would inherit whatever the executor does)
    inherited = signal.signal(signal.SIGINT, signal.default_int_handler)
    executor = make_executor(local_cfg.cluster)
    try:
        info = executor.client.scheduler_info()["workers"]
        assert len(info) == 2 and all(w["nthreads"] == 1 for w in info.values())
        env = executor.client.run(_blas_env)
        assert all(set(v.values()) == {"1"} for v in env.values()), env
        # dask's default MALLOC_TRIM_THRESHOLD_=65536 is not set on the workers (it costs the 3-D stages
        # 1.3-2.2x their wall time, benchmarks/worker_malloc_trim.py); one set for the run itself is passed on
        # (and starting them leaves this process's environment as it was)
        assert set(executor.client.run(_trim_env).values()) == {parent} and _trim_env() == parent
        # Ctrl-C signals the workers too (same process group): they ignore it and the run reports it once
        # (pipeline._worker_logging.IgnoreInterrupt, pipeline.app.run_interruptible); this process still handles it
        assert set(executor.client.run(_sigint_disposition).values()) == {"ignored"}
        assert _sigint_disposition() == "handled"
        manifest = run_study(local_cfg, registry=REGISTRY, executor=executor)
    finally:
        executor.close()
        signal.signal(signal.SIGINT, inherited)
    assert set(statuses(manifest)["eigen"]) == {"computed"}
    sync_out = tmp_path / "sync"
    sync_cfg = compose("+study=smoke", "sweep.pitch_deg=[0,3,6,9]", f"paths.root={sync_out}")
    run_study(sync_cfg, registry=REGISTRY)
    for name in TABLES:
        if name == "cpu_time":
            continue  # timings differ between runs
        local_csv = (outputs / "studies" / "smoke" / f"{name}.csv").read_bytes()
        assert local_csv == (sync_out / "studies" / "smoke" / f"{name}.csv").read_bytes(), name


def test_cluster_address_connects_to_an_existing_scheduler(compose):
    from distributed import LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None) as running:
        cfg = compose("+study=smoke", "cluster=address", f"cluster.address={running.scheduler_address}",
                      "sweep.pitch_deg=[0,5]", "sweep.response_pitch_deg=[]", "sweep.flutter_modes=[]")
        executor = make_executor(cfg.cluster)
        try:
            assert executor.n_workers == 1
            manifest = run_study(cfg, registry=REGISTRY, executor=executor)
        finally:
            executor.close()
    assert statuses(manifest)["eigen"] == ["computed", "computed"]


def test_a_stage_error_on_the_workers_is_reported_once_not_as_dask_compute_failed_blocks(compose, capfd):
    import logging

    import pytest
    from pipeline_standin import FAILING_REGISTRY

    from pipeline._worker_logging import is_reported_task_failure

    cfg = compose("+study=smoke", "cluster=local", "sweep.pitch_deg=[0,4,8]", "sweep.response_pitch_deg=[]",
                  "sweep.flutter_modes=[]")
    executor = make_executor(cfg.cluster)
    try:
        with pytest.raises(RuntimeError, match="stand-in linearize failure") as failure:
            run_study(cfg, registry=FAILING_REGISTRY, executor=executor)
    finally:
        executor.close()
    assert "linearize at" in str(failure.value) and "pitch_deg=4" in str(failure.value)
    assert "Compute Failed" not in capfd.readouterr().err
    # the filter drops only that record type: a compute failure of another exception is still logged
    def record(exc):
        return logging.LogRecord("distributed.worker", logging.ERROR, __file__, 0, "Compute Failed\nKey: %s",
                                 ("k", "executing", "task", exc, "tb"), None)
    from pipeline.sweep import TaskFailed

    assert is_reported_task_failure(record(TaskFailed("linearize at pitch_deg=4: x")))
    assert is_reported_task_failure(record(repr(TaskFailed("linearize at pitch_deg=4: x"))))
    assert not is_reported_task_failure(record(ValueError("a bug outside a stage")))
    assert not is_reported_task_failure(record(repr(ValueError("a bug outside a stage"))))


def test_the_close_cancellation_warning_alone_is_dropped():
    """distributed's warning for a task that a worker close cancels (after an interrupt or a reported failure)
    is dropped; another state-machine warning is kept."""
    import logging

    from pipeline._worker_logging import STATE_MACHINE_LOGGER, is_close_cancellation

    def warning(message):
        return logging.LogRecord(STATE_MACHINE_LOGGER, logging.WARNING, __file__, 0, message, (), None)

    assert is_close_cancellation(warning("Async instruction for <Task cancelled name=\"execute('eigen-1')\" "
                                         "coro=<Worker.execute() done>> ended with CancelledError"))
    assert not is_close_cancellation(warning("Async instruction for <Task> ended with ValueError"))
    assert not is_close_cancellation(warning("Compute Failed"))


def test_a_heartbeat_failure_is_dropped_only_while_the_worker_closes():
    """The worker's "Failed to communicate with scheduler during heartbeat" traceback, which a heartbeat under
    way when the run closes the cluster can print after a successful run, is dropped while the worker is
    closing or when its cause is the worker's own closing connection pool; a running worker's is kept."""
    import logging
    import sys

    from distributed.comm.core import CommClosedError
    from distributed.core import Status

    from pipeline._worker_logging import (WORKER_LOGGER, _DropClosingHeartbeatFailures,
                                          is_closing_heartbeat_failure)

    def error(message, exc=None):
        info = None
        if exc is not None:
            try:
                raise exc
            except type(exc):
                info = sys.exc_info()
        return logging.LogRecord(WORKER_LOGGER, logging.ERROR, __file__, 0, message, (), info)

    heartbeat = "Failed to communicate with scheduler during heartbeat."
    lost = error(heartbeat, OSError("Timed out trying to connect to tcp://127.0.0.1:1"))
    pool_closing = error(heartbeat, CommClosedError("ConnectionPool closing."))
    assert is_closing_heartbeat_failure(lost, Status.closing)
    assert is_closing_heartbeat_failure(lost, "closed")
    assert not is_closing_heartbeat_failure(lost, Status.running)
    assert is_closing_heartbeat_failure(pool_closing, Status.running)
    assert not is_closing_heartbeat_failure(error("Compute Failed"), Status.closing)

    class Worker:   # stands in for distributed.Worker (its status attribute)
        status = Status.running

    worker = Worker()
    dropper = _DropClosingHeartbeatFailures()
    dropper.workers.add(worker)
    assert dropper.filter(lost) and not dropper.filter(pool_closing)
    worker.status = Status.closing
    assert not dropper.filter(lost) and dropper.filter(error("Unexpected exception during heartbeat."))


def test_the_worker_plugin_installs_the_heartbeat_filter_on_every_worker(compose):
    """On the local cluster each worker process's distributed.worker logger gets the filter, holding that
    worker (so the filter can read its status)."""
    cfg = compose("+study=smoke", "cluster=local")
    executor = make_executor(cfg.cluster)
    try:
        held = executor.client.run(_heartbeat_filter_holds_this_worker)
    finally:
        executor.close()
    assert len(held) == 2 and set(held.values()) == {True}, held


def _heartbeat_filter_holds_this_worker(dask_worker):
    import logging

    from pipeline._worker_logging import WORKER_LOGGER, _DropClosingHeartbeatFailures

    filters = [f for f in logging.getLogger(WORKER_LOGGER).filters if isinstance(f, _DropClosingHeartbeatFailures)]
    return len(filters) == 1 and dask_worker in filters[0].workers
