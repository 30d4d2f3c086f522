"""Plugin loading: the registered tasks, algorithms and metrics, as plain data, lazily and once.

The entry points of group ``benchsuite`` load in a process of their own (`registration`): this process
gets what they registered as plain data, and `live` imports a plugin where a cell runs its code.

Every plugin, built-in or third-party, goes through `Suite.add_plugin`: pluggy registers its
module, then each of its hook implementations is called with a ``register`` callback bound to the
plugin's name, so every registration is attributed. A plugin that fails to import, implements an
unknown hook or a wrong signature, raises, or registers a duplicate id is disabled as a whole —
its registrations are rolled back — and reported by name; the other plugins are unaffected.

``BENCHSUITE_LOAD_PLUGINS`` pins which entry-point plugins load: a comma-separated list of
entry-point or distribution names (empty: none). The core metrics always load.
"""

from __future__ import annotations

import contextlib
import difflib
import os
from dataclasses import dataclass, field
from importlib.metadata import entry_points
from typing import Any

import pluggy

from . import hookspecs, registration
from .errors import BenchsuiteError, UnknownIdError
from .registry import Registry
from .specs import AlgorithmSpec, MetricSpec, TaskSpec

GROUP = "benchsuite"
PIN_VARIABLE = "BENCHSUITE_LOAD_PLUGINS"
HOOKS = {  # hook name -> (registry attribute, type it accepts); metrics first: tasks name them
    "benchsuite_register_metrics": ("metrics", MetricSpec),
    "benchsuite_register_tasks": ("tasks", TaskSpec),
    "benchsuite_register_algorithms": ("algorithms", AlgorithmSpec),
}


@dataclass
class PluginInfo:
    name: str
    distribution: str
    version: str
    registered: dict[str, list[str]] = field(default_factory=dict)
    error: str | None = None


class Suite:
    """The loaded plugins and the registries they filled."""

    def __init__(self):
        self.pm = pluggy.PluginManager(GROUP)
        self.pm.add_hookspecs(hookspecs)
        self.tasks: Registry[TaskSpec] = Registry("task")
        self.algorithms: Registry[AlgorithmSpec] = Registry("algorithm")
        self.metrics: Registry[MetricSpec] = Registry("metric")
        self.plugins: dict[str, PluginInfo] = {}

    @property
    def problems(self) -> list[str]:
        return [f"plugin {p.name!r} ({p.distribution}) is disabled: {p.error}" for p in self.plugins.values() if p.error]

    def add_plugin(self, plugin: Any, name: str, distribution: str = "", version: str = "") -> PluginInfo:
        """Register ``plugin`` and call its hooks; on any problem it is disabled as a whole."""
        if name in self.plugins:
            raise BenchsuiteError(f"a plugin named {name!r} is already loaded; unregister it first")
        info = PluginInfo(name, distribution or name, version)
        self.plugins[name] = info
        try:
            _check_hook_names(self.pm, plugin)
            self.pm.register(plugin, name=name)
            for hook_name, (attr, kind) in HOOKS.items():
                self._call_hook(name, hook_name, getattr(self, attr), kind, info)
        except Exception as exc:  # a bad plugin disables only itself
            self._disable(name, _describe(exc))
        return self.plugins[name]

    def add_failed(self, name: str, distribution: str, version: str, error: str) -> None:
        self.plugins[name] = PluginInfo(name, distribution, version, error=error)

    def add_described(self, entry: Any) -> None:
        """A plugin as the registration process describes it (`registration.describe`); one whose
        description does not hold together is disabled, with the reason."""
        if not (isinstance(entry, dict) and all(isinstance(entry.get(k), str) for k in ("name", "distribution", "version"))
                and isinstance(entry.get("items"), dict) and entry["name"] not in self.plugins):
            raise BenchsuiteError(f"the process that loads the plugins described one in an unknown shape ({str(entry)[:100]})")
        name = entry["name"]
        info = self.plugins[name] = PluginInfo(name, entry["distribution"], entry["version"])
        if entry.get("error") is not None:
            info.error = str(entry["error"])
            return
        try:
            for hook_name, (attr, kind) in HOOKS.items():
                for encoded in entry["items"].get(attr, []):
                    item = registration.decode(encoded, name)
                    if not isinstance(item, kind):
                        raise ValueError(f"{hook_name} registered a {type(item).__name__}; it takes a {kind.__name__}")
                    getattr(self, attr).add(item, name)
                    for stand_in in registration.deferred(item):
                        stand_in.owner = (attr, item.id)
                    info.registered.setdefault(getattr(self, attr).kind, []).append(item.id)
        except Exception as exc:  # what a plugin registered decides nothing beyond itself
            self._disable(name, _describe(exc))

    def disable_bad_tasks(self, resolve: bool = False) -> None:
        """Disable each plugin with a task that names a metric no loaded plugin registers or (``resolve``: only in
        the registration process) whose code does not resolve; again until none is left, as a disabled plugin's
        metrics go with it."""
        while True:
            problems = ((task, self._task_problem(task, resolve)) for task in self.tasks)
            task, reason = next(((t, r) for t, r in problems if r), (None, None))
            if task is None:
                return
            self._disable(self.tasks.plugin_of(task.id), reason)

    def _task_problem(self, task: TaskSpec, resolve: bool) -> str | None:
        unknown = [m for m in task.metrics if m not in self.metrics]
        if unknown:
            return str(UnknownIdError("metric", unknown[0], self.metrics.ids(), f"task {task.id!r}"))
        return task.unresolved_code() if resolve else None

    def _disable(self, name: str, error: str) -> None:
        """Plugin ``name`` disabled as a whole, its registrations rolled back, with the reason."""
        info = self.plugins[name]
        self.remove_plugin(name)
        self.plugins[name] = PluginInfo(name, info.distribution, info.version, error=error)

    def remove_plugin(self, name: str) -> None:
        for attr, _ in HOOKS.values():
            getattr(self, attr).remove_plugin(name)
        if self.pm.has_plugin(name):
            self.pm.unregister(name=name)
        self.plugins.pop(name, None)

    def _call_hook(self, name, hook_name, registry, kind, info):
        for impl in getattr(self.pm.hook, hook_name).get_hookimpls():
            if impl.plugin_name != name:
                continue

            def register(item, _kind=kind, _registry=registry):
                if not isinstance(item, _kind):
                    raise BenchsuiteError(f"{hook_name} registered a {type(item).__name__}; it takes a {_kind.__name__}")
                _registry.add(item, name)
                info.registered.setdefault(_registry.kind, []).append(item.id)

            impl.function(**({"register": register} if "register" in impl.argnames else {}))


def _check_hook_names(pm: pluggy.PluginManager, plugin: Any) -> None:
    known = [n for n in dir(hookspecs) if n.startswith("benchsuite_")]
    for attr in dir(plugin):
        if pm.parse_hookimpl_opts(plugin, attr) is not None and attr not in known:
            close = difflib.get_close_matches(attr, known, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else f"; hooks are {known}"
            raise BenchsuiteError(f"implements unknown hook {attr!r}{hint}")


def _describe(exc: Exception) -> str:
    if isinstance(exc, pluggy.PluginValidationError):  # pluggy's message spans lines: the problem is its last
        return f"hook with a wrong signature: {str(exc).strip().splitlines()[-1]}"
    return f"{type(exc).__name__}: {exc}" if not isinstance(exc, BenchsuiteError) else str(exc)


def _pinned() -> set[str] | None:
    value = os.environ.get(PIN_VARIABLE)
    return None if value is None else {v.strip() for v in value.split(",") if v.strip()}


def load(pending: registration.Pending | None = None) -> Suite:
    """A fresh suite: the core metrics, and every (pinned) entry-point plugin as the registration
    process describes it (``pending``: one started earlier, `start`). No plugin's code is imported here."""
    from . import metrics

    suite = Suite()
    suite.add_plugin(metrics, "benchsuite.metrics", "benchsuite", _version("benchsuite"))
    for entry in (pending or registration.Pending()).result()["plugins"]:
        suite.add_described(entry)
    suite.disable_bad_tasks()
    return suite


def load_here() -> Suite:
    """A fresh suite from the core metrics and every (pinned) entry-point plugin, imported in this process
    (the registration process's work)."""
    from . import metrics

    suite = Suite()
    suite.add_plugin(metrics, "benchsuite.metrics", "benchsuite", _version("benchsuite"))
    pinned = _pinned()
    # benchsuite's own plugins first: a third party that claims one of their ids is the one disabled
    for ep in sorted(entry_points(group=GROUP), key=lambda e: (getattr(e.dist, "name", "") != "benchsuite", e.name)):
        dist = ep.dist.name if ep.dist else ep.name
        version = ep.dist.version if ep.dist else ""
        if pinned is not None and ep.name not in pinned and dist not in pinned:
            continue
        if ep.name in suite.plugins:
            suite.add_failed(f"{ep.name} ({dist})", dist, version, f"entry-point name {ep.name!r} is taken")
            continue
        try:
            module = ep.load()
        except Exception as exc:
            suite.add_failed(ep.name, dist, version, f"failed to import {ep.value!r}: {type(exc).__name__}: {exc}")
            continue
        suite.add_plugin(module, ep.name, dist, version)
    for name in sorted((pinned or set()) - {ep.name for ep in entry_points(group=GROUP)}
                       - {ep.dist.name for ep in entry_points(group=GROUP) if ep.dist}):
        suite.add_failed(name, name, "", f"${PIN_VARIABLE} names it, but no installed plugin or distribution "
                                         "has that name; `benchsuite plugins` lists them")
    suite.disable_bad_tasks(resolve=True)
    return suite


def _entry_point(name: str):
    found = [ep for ep in entry_points(group=GROUP) if ep.name == name]
    if not found:
        raise BenchsuiteError(f"plugin {name!r} is no longer installed; reinstall it or rerun without it")
    return found[0]


def live(kind: str, item_id: str):
    """The ``kind`` ("tasks", "algorithms", "metrics") spec ``item_id`` with its code: its plugin is imported
    in this process if it registered callables (`registration.Deferred`) rather than "module:attr" names.
    A cell's processes call this where they run a plugin's code, never the sweep's."""
    registry = getattr(suite(), kind)
    spec = registry.get(item_id)
    if not registration.has_deferred(spec):
        return spec
    name = registry.plugin_of(item_id)
    ep = _entry_point(name)
    here = Suite()
    info = here.add_plugin(ep.load(), name, ep.dist.name if ep.dist else name, ep.dist.version if ep.dist else "")
    if info.error or item_id not in getattr(here, kind):
        raise BenchsuiteError(f"plugin {name!r} registers {item_id!r} differently when imported in a cell's "
                              f"process: {info.error or 'it is missing'}")
    spec = getattr(here, kind).get(item_id)
    registry.replace(item_id, spec)
    return spec


def _version(dist: str) -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version(dist)
    except PackageNotFoundError:
        return "0+unknown"


_suite: Suite | None = None
_pending: registration.Pending | None = None  # a registration process `start` began
_sealed = False


@contextlib.contextmanager
def sealed_while(sealed: bool = True):
    """While this runs, a plugin's callables (`registration.Deferred`) do not run in this process: a command
    (`cli.main`) and the workers it forks. `live`, which a cell's processes call where they mean to run a
    plugin's code, still imports it."""
    global _sealed
    before, _sealed = _sealed, sealed
    try:
        yield
    finally:
        _sealed = before


def sealed() -> bool:
    return _sealed


def start() -> None:
    """Start loading the process-wide suite: its registration process runs while this one goes on."""
    global _pending
    if _suite is None and _pending is None:
        _pending = registration.Pending()


def suite() -> Suite:
    """The process-wide suite, loaded on first use (or as `start` began)."""
    global _suite, _pending
    if _suite is None:
        pending, _pending = _pending, None
        _suite = load(pending)
    return _suite


def reset() -> None:
    """Forget the loaded suite (tests; a changed BENCHSUITE_LOAD_PLUGINS)."""
    global _suite, _pending
    if _pending is not None:
        _pending.cancel()
    _suite = _pending = None


def _get(registry, item_id: str):
    """An id from ``registry``; an unknown one's error also names the plugins disabled (where it may be)."""
    try:
        return registry.get(item_id)
    except UnknownIdError as exc:
        disabled = [name for name, info in suite().plugins.items() if info.error]
        if disabled:
            exc.args = (f"{exc.args[0]}; disabled plugin(s), see the warnings above: {', '.join(disabled)}",)
        raise


def get_task(task_id: str) -> TaskSpec:
    return _get(suite().tasks, task_id)


def get_algorithm(algorithm_id: str) -> AlgorithmSpec:
    return _get(suite().algorithms, algorithm_id)


def plugin_version(kind: str, item_id: str) -> tuple[str, str]:
    """(distribution, version) of the plugin that registered a task or algorithm."""
    s = suite()
    info = s.plugins[getattr(s, kind).plugin_of(item_id)]
    return info.distribution, info.version
