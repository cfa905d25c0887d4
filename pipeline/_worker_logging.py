"""Worker plugins: one keeps a stage's error out of the dask worker log, one leaves Ctrl-C to the run (imported
only with a dask executor).

A stage that raises inside a task becomes a ``pipeline.sweep.TaskFailed`` naming the stage and the sweep point;
the run reports it as its one error line and writes its traceback to the run's log file (``pipeline.app``).
dask's worker would also log every such failure as a multi-line "Compute Failed" block on the console, and a
one-line warning for each running task that a worker close cancels (the run closes the cluster once it has
reported a failure or an interrupt), and, now and then when the run closes the cluster at its end (after a
successful run too), a 40-line "Failed to communicate with scheduler during heartbeat" traceback: a heartbeat
that was on its way when the worker began to close finds the worker's own connection pool closed. The filters
drop exactly those records: a compute failure of any other exception type, a heartbeat failure of a worker that
is running, and every other worker message, are logged as before.

Ctrl-C at a terminal signals the whole foreground process group, the local cluster's worker processes
included; each would print its own KeyboardInterrupt traceback while the run stops them anyway.  Local workers
ignore SIGINT (``IgnoreInterrupt``): the run (``pipeline.app.run_interruptible``) reports the interrupt once and
closes the cluster, which ends them.
"""

from __future__ import annotations

import logging
import signal
import threading
import weakref

from distributed.diagnostics.plugin import WorkerPlugin

WORKER_LOGGER = "distributed.worker"


def is_reported_task_failure(record: logging.LogRecord) -> bool:
    """True for distributed's "Compute Failed" record of a TaskFailed. Its fourth argument is the exception, or
    (distributed 2024+) the exception's repr."""
    args = record.args if isinstance(record.args, tuple) else ()
    if not (isinstance(record.msg, str) and record.msg.startswith("Compute Failed") and len(args) >= 4):
        return False
    exc = args[3]
    return type(exc).__name__ == "TaskFailed" or (isinstance(exc, str) and exc.startswith("TaskFailed("))


class _DropReportedTaskFailures(logging.Filter):
    def filter(self, record: logging.LogRecord) -> bool:
        return not is_reported_task_failure(record)


#: the worker's task state machine: it warns once per running task that a worker close cancels
STATE_MACHINE_LOGGER = "distributed.worker.state_machine"


def is_close_cancellation(record: logging.LogRecord) -> bool:
    """True for distributed's "Async instruction for <task> ended with CancelledError" warning, which it logs
    only when a worker is closed while a task runs (distributed.worker_state_machine): here, when the run closes
    the cluster after Ctrl-C or a failure it has already reported."""
    message = record.getMessage()
    return message.startswith("Async instruction for") and message.endswith("ended with CancelledError")


class _DropCloseCancellations(logging.Filter):
    def filter(self, record: logging.LogRecord) -> bool:
        return not is_close_cancellation(record)


#: distributed.worker.Worker.heartbeat's message when the heartbeat's connection fails (logged with its traceback)
HEARTBEAT_FAILURE = "Failed to communicate with scheduler during heartbeat"
#: worker states of a close under way (distributed.core.Status values)
CLOSING_STATES = frozenset({"closing", "closing_gracefully", "closed", "failed"})


def is_closing_heartbeat_failure(record: logging.LogRecord, worker_status) -> bool:
    """True for the worker's heartbeat-failure record when the worker itself is closing (``worker_status`` a
    ``distributed.core.Status`` or its value) or the failure is its connection pool's "ConnectionPool closing",
    which only the worker's close raises.  A heartbeat failure of a running worker (a lost scheduler, a network
    fault) is kept."""
    if not (isinstance(record.msg, str) and record.msg.startswith(HEARTBEAT_FAILURE)):
        return False
    status = getattr(worker_status, "value", worker_status)
    exc = record.exc_info[1] if record.exc_info else None
    return status in CLOSING_STATES or (exc is not None and "ConnectionPool closing" in str(exc))


class _DropClosingHeartbeatFailures(logging.Filter):
    """Holds the workers of this process (one for a local cluster's worker process, several for in-process
    workers); the record says which worker's heartbeat failed only in its traceback, so it is dropped when any
    of them is closing."""

    def __init__(self):
        super().__init__()
        self.workers = weakref.WeakSet()

    def filter(self, record: logging.LogRecord) -> bool:
        statuses = [getattr(w, "status", None) for w in list(self.workers)] or [None]
        return not any(is_closing_heartbeat_failure(record, status) for status in statuses)


class QuietTaskFailures(WorkerPlugin):
    """Adds the filters to each worker's ``distributed.worker`` and task-state-machine loggers (once per worker
    process; the heartbeat filter also keeps each worker it was set up on, to read its status)."""

    name = "rotor-mrom-quiet-task-failures"

    def setup(self, worker) -> None:
        for name, kind in ((WORKER_LOGGER, _DropReportedTaskFailures),
                           (STATE_MACHINE_LOGGER, _DropCloseCancellations)):
            logger = logging.getLogger(name)
            if not any(isinstance(f, kind) for f in logger.filters):
                logger.addFilter(kind())
        logger = logging.getLogger(WORKER_LOGGER)
        heartbeat = next((f for f in logger.filters if isinstance(f, _DropClosingHeartbeatFailures)), None)
        if heartbeat is None:
            heartbeat = _DropClosingHeartbeatFailures()
            logger.addFilter(heartbeat)
        heartbeat.workers.add(worker)


class IgnoreInterrupt(WorkerPlugin):
    """SIGINT ignored in a local worker process (its handler can only be set from the process's main thread,
    where the worker's event loop, and so this setup, runs; elsewhere it is left as it is)."""

    name = "rotor-mrom-ignore-interrupt"

    def setup(self, worker) -> None:
        if threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGINT, signal.SIG_IGN)
