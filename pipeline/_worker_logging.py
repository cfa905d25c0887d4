"""Worker plugin that keeps a stage's error out of the dask worker log (imported only with a dask executor).

A stage that raises inside a task becomes a ``pipeline.sweep.TaskFailed`` naming the stage and the sweep point;
the run reports it as its one error line and writes its traceback to the run's log file (``pipeline.app``).
dask's worker would also log every such failure as a multi-line "Compute Failed" block on the console. The
filter drops exactly those records: a compute failure of any other exception type, and every other worker
message, is logged as before.
"""

from __future__ import annotations

import logging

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
