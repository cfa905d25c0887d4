"""Code fingerprints: sha256 of the code (not the comments or docstrings) a stage's result depends on.

A stage lists the modules that compute its result (``code_modules``: its own adapter and the rotorcore
modules it calls); the fingerprint covers those files and, transitively, every ``rotorcore`` module they
import, found by reading their ``import`` statements with ``ast`` (nothing is executed). Modules outside
``rotorcore`` are hashed as listed, without following their imports. It enters the stage key, so editing
the physics invalidates exactly the cached results computed with the old code -- without it, DVC would
re-run a study after a change in ``rotorcore/`` and get the stale results back from the cache.
"""

from __future__ import annotations

import ast
import functools
import hashlib
import importlib.util
from collections.abc import Iterable
from pathlib import Path

FOLLOWED_PACKAGES = ("rotorcore",)


def _spec_origin(name: str) -> Path | None:
    try:
        spec = importlib.util.find_spec(name)
    except (ImportError, ValueError):
        return None
    if spec is None or not spec.origin or not spec.origin.endswith(".py"):
        return None
    return Path(spec.origin)


def _imports(path: Path, module: str, is_package: bool, followed: tuple[str, ...]) -> set[str]:
    return set(_imports_memo(path.read_bytes(), str(path), module, is_package, followed))


# The memos are keyed by the file's bytes (not its name or mtime), so an edited file is parsed again, however
# soon after: every stage's closure shares most of rotorcore, and a plan fingerprints a dozen stages.
@functools.lru_cache(maxsize=1024)
def _imports_memo(source: bytes, filename: str, module: str, is_package: bool,
                  followed: tuple[str, ...]) -> frozenset[str]:
    tree = ast.parse(source, filename=filename)
    package = module if is_package else module.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                parts = package.split(".")
                base = ".".join(parts[: len(parts) - node.level + 1])
                target = f"{base}.{node.module}" if node.module else base
            else:
                target = node.module or ""
            found.add(target)
            found.update(f"{target}.{alias.name}" for alias in node.names)  # kept if it is a module
    return frozenset(name for name in found if name.split(".")[0] in followed)


def module_closure(modules: Iterable[str], followed: tuple[str, ...] = FOLLOWED_PACKAGES) -> dict[str, Path]:
    """module name -> source file, for ``modules`` and everything of ``followed`` they import, transitively.

    Parent packages of followed modules (their ``__init__.py``) are included, since importing a submodule
    runs them.
    """
    todo = list(modules)
    seen: dict[str, Path] = {}
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        path = _spec_origin(name)
        if path is None:
            continue
        seen[name] = path
        if name.split(".")[0] not in followed:
            continue  # listed explicitly (e.g. the stage adapter itself): hashed, its imports not followed
        parts = name.split(".")
        todo += [".".join(parts[:i]) for i in range(1, len(parts))]
        todo += sorted(_imports(path, name, path.name == "__init__.py", followed) - set(seen))
    return seen


def _code_text(path: Path) -> bytes:
    """The module's code without comments, docstrings and layout: ``ast.dump`` of its syntax tree with every
    docstring removed.  Editing a comment or a docstring keeps the fingerprint (and every cached result);
    changing a statement, a constant or a default changes it.  (The dump format belongs to the Python
    version, so a different interpreter recomputes once.)"""
    return _code_text_memo(path.read_bytes(), str(path))


@functools.lru_cache(maxsize=1024)
def _code_text_memo(source: bytes, filename: str) -> bytes:
    tree = ast.parse(source, filename=filename)
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant) \
                    and isinstance(body[0].value.value, str):
                node.body = body[1:] or [ast.Pass()]
    return ast.dump(tree, annotate_fields=False, include_attributes=False).encode()


def code_fingerprint(modules: Iterable[str], followed: tuple[str, ...] = FOLLOWED_PACKAGES) -> str:
    """Hex sha256 over (module name, code without comments and docstrings) of ``module_closure(modules)``,
    sorted by name."""
    digest = hashlib.sha256()
    for name, path in sorted(module_closure(modules, followed).items()):
        digest.update(name.encode() + b"\0" + _code_text(path) + b"\0")
    return digest.hexdigest()
