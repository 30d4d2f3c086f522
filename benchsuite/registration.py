"""Plugin registration in a process of its own, so that the planning process imports no plugin code.

The process that plans a sweep and writes the store never imports a plugin's code, so nothing a plugin
does at import time can patch the store, the runner or the evaluator there.

`load` starts ``python -m benchsuite.registration``, which imports every (pinned) entry-point plugin, calls
their hooks, and writes what they registered as plain data: specs as tagged JSON, whitelisted types only,
rebuilt here through their constructors (so their checks run) and checked against their fields' types. A
callable a plugin registered (a metric's function, a train function given as an object) arrives as a
`Deferred`: calling it here says where it runs. `plugins.live` imports a plugin in a cell's process, where
its code is needed; most specs name their code as ``"module:attr"`` strings and need no such import.
"""

from __future__ import annotations

import collections.abc
import dataclasses
import functools
import json
import os
import subprocess
import sys
import tempfile
import types
import typing
from pathlib import Path
from typing import Any

from . import specs
from .errors import BenchsuiteError

TIMEOUT = 300.0  # seconds the registration process may take
SIZE_LIMIT = 64 * 2**20  # bytes of registrations it may hand back
DEPTH_LIMIT = 64
TYPES = {cls.__name__: cls for cls in (specs.TaskSpec, specs.Protocol, specs.Budget, specs.ContextSpace,
                                       specs.Parameter, specs.Published, specs.Reference, specs.Side, specs.Claim,
                                       specs.AlgorithmSpec, specs.MetricSpec)}
KINDS = ("metrics", "tasks", "algorithms")


class Deferred:
    """A plugin's callable, in a process that has not imported the plugin: calling it imports the plugin
    here (`plugins.live`) and calls the real one, except in a sealed process (the sweep's, `plugins.seal`)."""

    def __init__(self, plugin: str, name: str, path: tuple = ()):
        self.plugin, self.name, self.path = plugin, name, path  # path: where it sits in its spec
        self.__qualname__ = name  # as `encode` names it
        self.owner: tuple[str, str] | None = None  # (registry, spec id), set as the spec registers

    def __call__(self, *args, **kwargs):
        from . import plugins

        if plugins.sealed() or self.owner is None:
            raise BenchsuiteError(f"{self.name} is plugin {self.plugin!r}'s code, which does not run in the sweep's "
                                  "process: a cell's own processes import it (benchsuite.plugins.live)")
        target = plugins.live(*self.owner)
        for step in self.path:
            target = target[step] if isinstance(target, (collections.abc.Mapping, tuple, list)) else getattr(target, step)
        return target(*args, **kwargs)

    def __eq__(self, other):
        return isinstance(other, Deferred) and (self.plugin, self.name, self.path) == (other.plugin, other.name, other.path)

    def __hash__(self):
        return hash((self.plugin, self.name, self.path))

    def __repr__(self):
        return f"<{self.name} of plugin {self.plugin!r}>"


def deferred(value: Any):
    """Every `Deferred` in ``value`` (a spec, a container)."""
    if isinstance(value, Deferred):
        yield value
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        for f in dataclasses.fields(value):
            yield from deferred(getattr(value, f.name))
    elif isinstance(value, collections.abc.Mapping):
        for v in value.values():
            yield from deferred(v)
    elif isinstance(value, (tuple, list, frozenset)):
        for v in value:
            yield from deferred(v)


def has_deferred(value: Any) -> bool:
    return next(deferred(value), None) is not None


# -- the registration process's side -----------------------------------------------------------
def encode(value: Any) -> Any:
    """``value`` as tagged JSON; raises TypeError on anything that is not plain data or a known spec."""
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    if callable(value) and not isinstance(value, type) and type(value).__name__ not in TYPES:
        return {"$": "callable", "name": getattr(value, "__qualname__", type(value).__name__)}
    if type(value).__name__ in TYPES and type(value) is TYPES[type(value).__name__]:
        return {"$": type(value).__name__, "fields": {f.name: encode(getattr(value, f.name))
                                                       for f in dataclasses.fields(value)}}
    if isinstance(value, frozenset):  # in one order: a set's iteration order varies with insertion and hash seed
        return {"$": "frozenset", "items": sorted((encode(v) for v in value), key=json.dumps)}
    if isinstance(value, (tuple, list)):
        return {"$": type(value).__name__, "items": [encode(v) for v in value]}
    if isinstance(value, collections.abc.Mapping):
        return {"$": "dict", "items": [[encode(k), encode(v)] for k, v in value.items()]}
    raise TypeError(f"a {type(value).__name__} is not plain data")


def describe(suite) -> dict:
    """What ``suite``'s entry-point plugins registered, as JSON; a plugin that registered anything that is
    not plain data is reported disabled, with the reason."""
    plugins = []
    for name, info in suite.plugins.items():
        if name == "benchsuite.metrics":  # the suite's own: the parent imports it itself
            continue
        entry = {"name": name, "distribution": info.distribution, "version": info.version, "error": info.error,
                 "items": {}}
        try:
            for kind in KINDS:
                registry = getattr(suite, kind)
                entry["items"][kind] = [encode(registry.get(i)) for i in info.registered.get(registry.kind, [])]
        except (TypeError, RecursionError) as exc:
            entry.update(error=f"registers something that is not plain data: {exc}", items={})
        plugins.append(entry)
    return {"plugins": plugins}


def main(out: str) -> None:
    os.dup2(2, 1)  # what a plugin prints goes to stderr: ``out`` holds only the registrations
    sys.stdout = sys.stderr
    from . import plugins

    Path(out).write_text(json.dumps(describe(plugins.load_here())))


# -- the parent's side ---------------------------------------------------------------------------
class Pending:
    """The registration process, started; `result` waits for its answer. Started early (`plugins.start`),
    it runs on another core while the parent imports what its command needs."""

    def __init__(self):
        self._folder = tempfile.TemporaryDirectory(prefix="benchsuite-registration-")
        self._out = Path(self._folder.name) / "registered.json"
        self._process = subprocess.Popen([sys.executable, "-m", "benchsuite.registration", str(self._out)],
                                         stdin=subprocess.DEVNULL, cwd=self._folder.name)

    def result(self) -> dict:
        """The registration process's answer (plugins pinned by ``BENCHSUITE_LOAD_PLUGINS`` as it started)."""
        try:
            self._process.wait(timeout=TIMEOUT)
        except subprocess.TimeoutExpired:
            self.cancel()
            raise BenchsuiteError(f"loading the plugins took over {TIMEOUT:g} s; find the slow one with "
                                  "BENCHSUITE_LOAD_PLUGINS=<name> benchsuite plugins") from None
        try:
            return self._read()
        finally:
            self._folder.cleanup()

    def _read(self) -> dict:
        out = self._out
        if self._process.returncode != 0 or not out.is_file():
            raise BenchsuiteError(f"the process that loads the plugins died (exit code {self._process.returncode}); "
                                  "find the plugin that ends it with BENCHSUITE_LOAD_PLUGINS=<name> benchsuite plugins")
        if out.stat().st_size > SIZE_LIMIT:
            raise BenchsuiteError(f"the plugins registered over {SIZE_LIMIT // 2**20} MB of specs; find the plugin "
                                  "with BENCHSUITE_LOAD_PLUGINS=<name> benchsuite plugins")
        try:
            data = json.loads(out.read_bytes())
        except (ValueError, RecursionError):
            raise BenchsuiteError("the process that loads the plugins wrote something that is not JSON; a plugin "
                                  "wrote to its output file") from None
        if not (isinstance(data, dict) and isinstance(data.get("plugins"), list)):
            raise BenchsuiteError("the process that loads the plugins answered in an unknown shape")
        return data

    def cancel(self) -> None:
        """Stop it (an answer no longer wanted: the environment it was started in has changed)."""
        self._process.kill()
        self._process.wait()
        self._folder.cleanup()


def decode(value: Any, plugin: str, path: tuple = ()) -> Any:
    """A value `encode` wrote, rebuilt (``path``: where it sits); raises ValueError on anything else."""
    if len(path) > DEPTH_LIMIT:
        raise ValueError(f"nested over {DEPTH_LIMIT} levels")
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    if not isinstance(value, dict) or not isinstance(value.get("$"), str):
        raise ValueError(f"an untagged {type(value).__name__}")
    tag, items = value["$"], value.get("items")
    if tag == "callable":
        return Deferred(plugin, str(value.get("name", "a callable"))[:200], path)
    if tag in ("tuple", "list", "frozenset") and isinstance(items, list):
        kind = {"tuple": tuple, "list": list, "frozenset": frozenset}[tag]
        return kind(decode(v, plugin, (*path, i)) for i, v in enumerate(items))
    if tag == "dict" and isinstance(items, list):
        if not all(isinstance(p, list) and len(p) == 2 and isinstance(p[0], (str, int)) for p in items):
            raise ValueError("a mapping whose items are not (name, value) pairs")
        return {k: decode(v, plugin, (*path, k)) for k, v in items}
    if tag in TYPES and isinstance(value.get("fields"), dict):
        return _build(TYPES[tag], {str(k): decode(v, plugin, (*path, str(k))) for k, v in value["fields"].items()})
    raise ValueError(f"an unknown tag {tag[:50]!r}")


@functools.cache
def _hints(cls: type) -> dict[str, Any]:
    return typing.get_type_hints(cls, vars(specs))


def _build(cls: type, fields: dict) -> Any:
    hints = _hints(cls)
    unknown = set(fields) - set(hints)
    if unknown:
        raise ValueError(f"{cls.__name__} has no field(s) {sorted(unknown)}")
    for name, value in fields.items():
        if not _conforms(value, hints[name]):
            raise ValueError(f"{cls.__name__}.{name} is a {type(value).__name__}, not {hints[name]}")
    try:
        return cls(**fields)
    except TypeError as exc:
        raise ValueError(f"{cls.__name__}: {exc}") from None


def _conforms(value: Any, hint: Any) -> bool:
    """Whether ``value`` has the type ``hint`` (the specs' annotations: unions, literals, containers)."""
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if hint is Any:
        return True
    if origin in (typing.Union, types.UnionType):
        return any(_conforms(value, a) for a in args)
    if origin is typing.Literal:
        return value in args
    if origin is collections.abc.Callable or hint is collections.abc.Callable:
        return callable(value)
    if origin is tuple:
        if not isinstance(value, tuple):
            return False
        if len(args) == 2 and args[1] is Ellipsis:
            return all(_conforms(v, args[0]) for v in value)
        return len(args) == len(value) and all(_conforms(v, a) for v, a in zip(value, args))
    if origin in (frozenset, collections.abc.Iterable):
        return isinstance(value, (frozenset, tuple, list)) and all(_conforms(v, args[0]) for v in value)
    if origin is collections.abc.Mapping:
        return isinstance(value, dict) and all(_conforms(k, args[0]) and _conforms(v, args[1])
                                               for k, v in value.items())
    if hint is float:
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    if hint is int:
        return isinstance(value, int) and not isinstance(value, bool)
    return isinstance(value, origin or hint)


if __name__ == "__main__":
    main(sys.argv[1])
