"""Worker plugins: one keeps a stage's error out of the dask worker log, one leaves Ctrl-C to the run (imported
only with a dask executor).

A stage that raises inside a task becomes a ``pipeline.sweep.TaskFailed`` naming the stage and the sweep point;
the run reports it as its one error line and writes its traceback to the run's log file (``pipeline.app``).
dask's worker would also log every such failure as a multi-line "Compute Failed" block on the console. The
filter drops exactly those records: a compute failure of any other exception type, and every other worker
message, is logged as before.

Ctrl-C at a terminal signals the whole foreground process group, the local cluster's worker processes
included; each would print its own KeyboardInterrupt traceback while the run stops them anyway.  Local workers
ignore SIGINT (``IgnoreInterrupt``): the run (``pipeline.app.run_interruptible``) reports the interrupt once and
closes the cluster, which ends them.
"""

from __future__ import annotations

import logging
import signal
import threading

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


class QuietTaskFailures(WorkerPlugin):
    """Adds the filter to each worker's ``distributed.worker`` logger (once per worker process)."""

    name = "rotor-mrom-quiet-task-failures"

    def setup(self, worker) -> None:
        logger = logging.getLogger(WORKER_LOGGER)
        if not any(isinstance(f, _DropReportedTaskFailures) for f in logger.filters):
            logger.addFilter(_DropReportedTaskFailures())


class IgnoreInterrupt(WorkerPlugin):
    """SIGINT ignored in a local worker process (its handler can only be set from the process's main thread,
    where the worker's event loop, and so this setup, runs; elsewhere it is left as it is)."""

    name = "rotor-mrom-ignore-interrupt"

    def setup(self, worker) -> None:
        if threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGINT, signal.SIG_IGN)
