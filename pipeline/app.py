"""Command line: ``python -m pipeline +study=NAME [overrides...]``.

The config is composed and validated *before* Hydra starts the job (and creates its run folder), so a
malformed override -- unknown key, wrong type, out-of-range value, empty sweep list, unknown study, a model
that is not available yet -- exits with status 2 and a one-line message naming the problem, and writes
nothing. Then ``hydra.main`` runs the study (logging to ``outputs/hydra/...``).
"""

from __future__ import annotations

import logging
import os
import sys
from collections.abc import Sequence
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from .config import Config, ConfigError, register_schema, validate

CONFIG_DIR = (Path(__file__).resolve().parent.parent / "conf").as_posix()
EXIT_BAD_CONFIG = 2
EXIT_FAILED = 1
EXIT_UNCONVERGED = 3        # the study ran to the end, but some equilibrium points did not converge, or the
                            # root continuation lost a root (a flutter search inside its bracket, an eigen point)
EXIT_INTERRUPTED = 130      # Ctrl-C (SIGINT): 128 + 2, as a shell reports it

log = logging.getLogger("pipeline")


def compose_config(overrides: Sequence[str] = ()) -> Config:
    """Compose ``conf/config.yaml`` with ``overrides`` (Hydra syntax), validate, return a ``Config``."""
    from hydra import compose, initialize_config_dir

    if not Path(CONFIG_DIR, "config.yaml").is_file():
        raise FileNotFoundError(f"config folder {CONFIG_DIR} not found: run from a source checkout installed "
                                "with `pip install -e .` (the YAML configs live in the repository's conf/)")
    register_schema()
    with initialize_config_dir(config_dir=CONFIG_DIR, version_base="1.3", job_name="pipeline"):
        cfg = compose(config_name="config", overrides=list(overrides))
    return validate(cfg)


def one_line(exc: BaseException) -> str:
    """A one-line description of a config/composition error, naming the key where one is known."""
    from hydra.errors import MissingConfigException

    chain: list[BaseException] = []
    while exc is not None and exc not in chain:
        chain.append(exc)
        exc = exc.__cause__ if exc.__cause__ is not None else (
            None if exc.__suppress_context__ else exc.__context__)
    missing = next((e for e in chain if isinstance(e, MissingConfigException)), None)
    if missing is not None:
        text = str(missing).strip().splitlines()[0]
        options = getattr(missing, "options", None) or []
        return f"{text} (available: {', '.join(sorted(options))})" if options else text

    def first_line(e: BaseException) -> str:
        lines = str(e).strip().splitlines()
        return lines[0].strip() if lines and "$VALUE" not in lines[0] else ""

    keyed = next((e for e in chain if getattr(e, "full_key", None) and first_line(e)), None)
    described = [e for e in chain if first_line(e)]
    main_exc = keyed or (described[-1] if described else chain[0])
    text = first_line(main_exc) or type(main_exc).__name__
    full_key = getattr(main_exc, "full_key", None)
    if full_key and not text.startswith(f"{full_key}:"):
        text = f"{full_key}: {text}"
    if described and described[0] is not main_exc:
        outer = first_line(described[0])
        text = outer if text in outer else f"{text} [{outer}]"     # a wrapper that quotes its cause: the wrapper
    return " ".join(text.split())


def _precheck(argv: Sequence[str]) -> int:
    job_overrides = [a for a in argv if not a.startswith("-") and not a.lstrip("+~").startswith("hydra.")]
    try:
        cfg = compose_config(job_overrides)
        from .plan import build_plan
        from .stages import default_registry

        build_plan(cfg, default_registry())
        _check_output_root(cfg.paths.root)
    except Exception as exc:  # every composition/validation failure becomes one line and status 2
        print(f"error: {one_line(exc)}", file=sys.stderr)
        return EXIT_BAD_CONFIG
    return 0


def _check_output_root(root: str) -> None:
    """Raise ConfigError naming ``paths.root`` unless the folder exists and is writable or can be created
    (its nearest existing ancestor is a writable folder); creates nothing."""
    path = Path(root).expanduser().absolute()
    probe = path
    while not probe.exists() and probe != probe.parent:
        probe = probe.parent
    if not probe.is_dir():
        raise ConfigError(f"paths.root: {root!r} cannot be a folder: {probe} is not a folder")
    if not os.access(probe, os.W_OK | os.X_OK):
        what = "is not writable" if probe == path else f"cannot be created ({probe} is not writable)"
        raise ConfigError(f"paths.root: {root!r} {what}")


def _log_traceback_to_files(exc: BaseException, message: str) -> list[str]:
    """Write ``message`` with the traceback of ``exc`` to the file handlers of the logging tree only (Hydra's
    ``outputs/hydra/<study>/<time>/pipeline.log``), so that the console shows one error line; return their paths."""
    record = log.makeRecord(log.name, logging.ERROR, __file__, 0, message, (), (type(exc), exc, exc.__traceback__))
    files = []
    for logger in (log, logging.getLogger()):
        for handler in logger.handlers:
            if (isinstance(handler, logging.FileHandler) and handler.baseFilename not in files
                    and handler.baseFilename != os.devnull):
                handler.handle(record)
                files.append(handler.baseFilename)
    return files


_SHOWN_FAILURES = 3     # unconverged points named on the command line (report.md lists them all)


def _shown_path(path: str) -> str:
    """``path`` relative to the working folder when it lies inside it."""
    try:
        return Path(path).resolve().relative_to(Path.cwd().resolve()).as_posix()
    except ValueError:
        return path


def run_interruptible(config: Config, **kwargs):
    """``pipeline.run.run_study(config, **kwargs)``; on Ctrl-C (KeyboardInterrupt) one line saying what is kept
    and how to resume, and exit status 130 instead of a traceback.  Every artifact finished before the
    interrupt is complete in the cache (written to a temporary file, then renamed); the one being written is
    not, and no tables or report of this run are written."""
    from .run import run_study

    try:
        return run_study(config, **kwargs)
    except KeyboardInterrupt:
        cache = _shown_path(str(Path(config.paths.root) / "cache"))
        print(f"interrupted: study {config.study_name} stopped; every result finished before is kept in {cache}, "
              "and the same command resumes from there", file=sys.stderr)
        raise SystemExit(EXIT_INTERRUPTED) from None


def _job(cfg: DictConfig) -> None:
    try:
        config = validate(cfg)
    except Exception as exc:    # reached only when a command-line flag skipped the precheck (e.g. -cd DIR)
        print(f"error: {one_line(exc)}", file=sys.stderr)
        raise SystemExit(EXIT_BAD_CONFIG) from None
    if config.dry_run:
        from .run import format_plan_status, plan_status

        print(format_plan_status(plan_status(config)))
        return
    try:
        manifest = run_interruptible(config)
    except Exception as exc:
        if os.environ.get("PIPELINE_DEBUG"):
            raise
        log_files = _log_traceback_to_files(exc, f"study {config.study_name} failed")
        where = (f"traceback in {_shown_path(log_files[0])}" if log_files
                 else "PIPELINE_DEBUG=1 for the traceback")
        print(f"error: study {config.study_name} failed: {one_line(exc)} ({where})", file=sys.stderr)
        raise SystemExit(EXIT_FAILED) from None
    print(f"study {config.study_name}: {manifest['n_computed']} computed, {manifest['n_cached']} cached; "
          f"tables and figures in {Path(config.paths.root) / 'studies' / config.study_name}")
    failed = manifest.get("unconverged_equilibria") or []
    stopped = manifest.get("stopped_flutter_searches") or []
    lost = manifest.get("lost_roots") or []
    if failed or stopped or lost:
        from .report import describe_point

        def listed(points):
            shown = points[:_SHOWN_FAILURES]
            more = f"; and {len(points) - len(shown)} more" if len(points) > len(shown) else ""
            return "; ".join(f"{describe_point(p)}: {p['reason']}" for p in shown) + more

        if failed:
            print(f"error: study {config.study_name}: {len(failed)} equilibrium point(s) did not converge (converged "
                  f"= False in equilibrium.csv, listed in report.md; raise solver.equilibrium_max_iter or lower "
                  f"solver.continuation_step_deg): " + listed(failed), file=sys.stderr)
        if stopped:
            print(f"error: study {config.study_name}: {len(stopped)} flutter search(es) lost the root inside the "
                  f"bracket (empty critical_pitch_deg and search_note in flutter_boundary.csv, listed in report.md; "
                  f"the roots on the pitch grid are not affected): " + listed(stopped), file=sys.stderr)
        if lost:
            print(f"error: study {config.study_name}: structural roots lost by the continuation at {len(lost)} eigen "
                  f"point(s) (absent from eigenvalues.csv, listed in report.md): " + listed(lost), file=sys.stderr)
        raise SystemExit(EXIT_UNCONVERGED)


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    flags = [a for a in argv if a.startswith("-")]
    if not flags:  # --help, --cfg job, ... go straight to Hydra
        code = _precheck(argv)
        if code:
            return code
    import hydra

    register_schema()
    sys.argv = [sys.argv[0], *argv]
    hydra.main(version_base="1.3", config_path=CONFIG_DIR, config_name="config")(_job)()
    return 0
