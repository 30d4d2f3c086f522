"""Lazy ``"module:attr"`` references (gymnasium-style): resolving one, or judging that one would.

The judging runs no module (the load-time check of task plugins)."""

from __future__ import annotations

import ast
import functools
import importlib
import importlib.util
import pkgutil
import sys
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

from .errors import BenchsuiteError, nearest


def load_object(target: str | Callable) -> Any:
    """Resolve a lazy ``"module:attr"`` reference (gymnasium-style); callables pass through."""
    if not isinstance(target, str):
        return target
    module, _, attr = target.partition(":")
    if not attr:
        raise BenchsuiteError(f"bad reference {target!r}: write it as 'module:attribute'")
    obj = importlib.import_module(module)
    for part in attr.split("."):
        obj = getattr(obj, part)
    return obj


def why_unresolved(target: str | Callable) -> str | None:
    """Why `load_object` would fail on ``target``, or None; judged without running the module itself (its
    spec, then the names its source binds), though its parent packages are imported: call it only where the
    plugin's code may run (the registration process)."""
    if not isinstance(target, str):
        return None
    module, _, attr = target.partition(":")
    if not attr:
        return f"{target!r} is not a reference: write it as 'module:attribute'"
    try:
        found = importlib.util.find_spec(module)
    except ModuleNotFoundError:
        found = None
    except Exception as exc:  # a parent package that fails to import, a relative name
        return f"{target!r} does not resolve: finding {module!r} raised {type(exc).__name__}: {exc}"
    if found is None:
        return f"{target!r} does not resolve: no module {module!r}{_hint(module, _modules_beside(module))}"
    first, names = attr.split(".")[0], _bound_names(found.origin)
    if names is None or first in names or (found.submodule_search_locations and _is_module(f"{module}.{first}")):
        return None
    return f"{target!r} does not resolve: module {module!r} defines no {first!r}{_hint(first, names)}"


def _hint(wanted: str, available: Iterable[str]) -> str:
    close = nearest(wanted, available)
    return f"; did you mean {close!r}?" if close else "; fix the 'module:attribute' path"


def _is_module(name: str) -> bool:
    try:
        return importlib.util.find_spec(name) is not None
    except Exception:
        return False


def _modules_beside(module: str) -> list[str]:
    """The modules importable beside ``module``: its package's, or the top-level ones."""
    parent = module.rpartition(".")[0]
    package = sys.modules.get(parent)
    if parent and hasattr(package, "__path__"):
        return [f"{parent}.{m.name}" for m in pkgutil.iter_modules(package.__path__)]
    return [m.name for m in pkgutil.iter_modules()]


@functools.lru_cache(maxsize=256)  # a module holds several tasks' code
def _bound_names(origin: str | None) -> frozenset[str] | None:
    """Every name a module's source binds, anywhere (more than its attributes: a typo still shows), or None
    where the source cannot tell (no source, a star import, a module ``__getattr__``, ``globals()``)."""
    if not (origin or "").endswith(".py"):
        return None
    try:
        tree = ast.parse(Path(origin).read_bytes())
    except (OSError, SyntaxError, ValueError):
        return None
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.Name) and (isinstance(node.ctx, ast.Store) or node.id == "globals"):
            names.add(node.id)
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            names.update((alias.asname or alias.name).split(".")[0] for alias in node.names)
    return None if names & {"*", "__getattr__", "globals"} else frozenset(names)
