"""Hyper-parameter tables: an algorithm's YAML resolved per task, and checked before any cell runs.

A table is keyed by task family or id, with a ``default``; its names are checked against what the
algorithm accepts.

A section keyed ``<family or id>@<name>`` is a named table (``cheetah@zoo``): ``--table zoo`` runs it
instead of the task's default section, and its rows are labelled ``ppo (zoo)``. A named table
replaces the family's and the id's sections whole (``default`` and the algorithm's ``overrides``
still apply), so it reads as the complete table it names.
"""

from __future__ import annotations

import copy
import functools
import inspect
import json
import math
import os
import subprocess
import sys
from collections.abc import Mapping
from importlib.util import find_spec
from pathlib import Path
from typing import Any

import yaml

from .errors import BenchsuiteError, UnknownIdError
from .nesting import walk
from .specs import AlgorithmSpec, load_object

SUITE_KEYS = {"n_envs", "normalize", "schedule_horizon"}  # TrainContext's own; the rest are the algorithm's arguments
NOISE_KEYS = {"noise_type", "noise_std"}  # rl-baselines3-zoo's spelling of an off-policy algorithm's action_noise
# The names YAML gives for what benchsuite.sb3.hyperparameters turns into objects, and those objects' classes.
NOISE_TYPES = {"normal": "NormalActionNoise", "ornstein-uhlenbeck": "OrnsteinUhlenbeckActionNoise"}
ACTIVATIONS = {"relu": "ReLU", "tanh": "Tanh", "elu": "ELU", "leaky_relu": "LeakyReLU"}  # torch.nn's
SUITE_OWNED = {"self", "policy", "env", "seed", "device", "verbose"}  # the suite passes these itself
CACHE = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "benchsuite" / "signatures.json"


def _read(source: str) -> Any:
    return copy.deepcopy(_parsed(source))  # callers may change what they get


YAML_LIMITS = {"bytes": 2**20, "items": 100_000, "depth": 32}  # what a hyper-parameter file may hold, aliases expanded


@functools.lru_cache(maxsize=64)
def _parsed(source: str) -> Any:
    package, _, name = source.partition(":")
    try:
        text = _package_file(package, name).read_text()
        if len(text) > YAML_LIMITS["bytes"]:
            raise BenchsuiteError(f"hyper-parameter file {source!r} is over {YAML_LIMITS['bytes']:,} bytes")
        return _bounded(yaml.safe_load(text) or {}, source)
    except (ModuleNotFoundError, FileNotFoundError) as exc:
        raise BenchsuiteError(f"hyper-parameter file {source!r} not found ({exc}); check the package:path") from exc
    except yaml.YAMLError as exc:
        raise BenchsuiteError(f"hyper-parameter file {source!r} is not valid YAML: {exc}".splitlines()[0]) from exc


def _package_file(package: str, name: str) -> Path:
    """The file ``name`` in ``package``, found without importing it (a plugin's package: its code must not
    run in the sweep's process)."""
    top, *inner = package.split(".")
    spec = find_spec(top)
    for folder in (spec.submodule_search_locations or []) if spec is not None else []:
        path = Path(folder, *inner, name)
        if path.is_file():
            return path
    raise FileNotFoundError(f"no file {name!r} in package {package!r}")


def _bounded(value: Any, source: str) -> Any:
    """``value`` if, with its YAML aliases expanded, it holds at most YAML_LIMITS' items and depth: nested
    aliases (a "billion laughs") or a recursive one would otherwise exhaust whatever copies or hashes it."""
    for items, (_, depth) in enumerate(walk(value), start=1):
        if items > YAML_LIMITS["items"] or depth > YAML_LIMITS["depth"]:
            raise BenchsuiteError(f"hyper-parameter file {source!r} expands to more than {YAML_LIMITS['items']:,} "
                                  f"values or {YAML_LIMITS['depth']} levels (nested or recursive YAML aliases?)")
    return value


def _table(source: Mapping[str, Any] | str) -> Mapping[str, Any]:
    table = _read(source) if isinstance(source, str) else source
    if not isinstance(table, Mapping) or not all(isinstance(v, Mapping) for v in table.values()):
        raise BenchsuiteError(f"hyper-parameters {source!r} must map task ids (or 'default') to mappings")
    return table


def hyperparameters(algorithm: AlgorithmSpec, task_id: str, table: str = "") -> dict[str, Any]:
    """``default``, overlaid with the task family's section (the id without its version, e.g.
    ``noisy-cartpole``, for every version), overlaid with the exact id's section, overlaid with
    the algorithm's own ``overrides``. With ``table``: the sections ``<family>@<table>`` and
    ``<id>@<table>`` in place of the family's and the id's."""
    sections = _table(algorithm.hyperparameters)
    family = task_id.rsplit("-v", 1)[0]
    if table and table not in tables(algorithm, task_id):
        raise UnknownIdError("hyper-parameter table", table, tables(algorithm, task_id), f"{algorithm.id} on {task_id}")
    suffix = f"@{table}" if table else ""
    return {**sections.get("default", {}), **sections.get(family + suffix, {}), **sections.get(task_id + suffix, {}),
            **algorithm.overrides}


def tables(algorithm: AlgorithmSpec, task_id: str) -> list[str]:
    """The names of the tables ``algorithm`` offers on ``task_id`` besides its default one."""
    family = task_id.rsplit("-v", 1)[0]
    return sorted({name.partition("@")[2] for name in _table(algorithm.hyperparameters)
                   if name.partition("@")[0] in (family, task_id) and "@" in name})


def table_of(algorithm: AlgorithmSpec, task_id: str, resolved: Mapping[str, Any]) -> str | None:
    """The name of the table whose resolution is ``resolved`` ("" for the default table; None for none
    of today's): how the rows of records made before records named their table get their label."""
    for name in ["", *tables(algorithm, task_id)]:
        if plain(hyperparameters(algorithm, task_id, name)) == plain(resolved):
            return name
    return None


def plain(value: Any) -> Any:
    """``value`` as JSON holds it (tuples as lists): the form records keep and fingerprints hash."""
    return json.loads(json.dumps(value, sort_keys=True))


def accepted(algorithm: AlgorithmSpec) -> set[str] | None:
    """The hyper-parameter names ``algorithm`` takes (None: it does not say): its ``accepts`` list, or
    the keyword arguments of the class it names ("stable_baselines3:SAC") plus the suite's own."""
    if algorithm.accepts is None or not isinstance(algorithm.accepts, str):
        return None if algorithm.accepts is None else set(algorithm.accepts)
    parameters = keyword_arguments(algorithm.accepts)
    noise = NOISE_KEYS if "action_noise" in parameters else set()
    return {name for name in parameters if not name.startswith("_")} - SUITE_OWNED | SUITE_KEYS | noise


def keyword_arguments(target: str) -> list[str]:
    """The parameter names of the class ``target`` ("module:Class"), without importing it here: the
    planning process must not import torch before it forks cells (a fork after torch's threads start
    is unsafe, and `evaluate --dry-run` must answer at once). A child process reads them once per
    installation of the module (its file and modification time); the answer is cached in ``CACHE``."""
    module = target.partition(":")[0]
    if module in sys.modules:  # imported already (a test, a notebook): nothing to save
        return list(inspect.signature(load_object(target)).parameters)
    key = f"{target}@{_installation(module)}"
    cache = _read_cache()
    if key not in cache:
        cache[key] = _ask_a_child(target)
        _write_cache(cache)
    return cache[key]


def _installation(module: str) -> str:
    """Where ``module``'s top-level package is installed, and when: a reinstall or an upgrade changes it."""
    spec = find_spec(module.split(".")[0])
    if spec is None or not spec.origin:
        raise BenchsuiteError(f"cannot find the module {module!r}; install the package that provides it")
    return f"{spec.origin}:{Path(spec.origin).stat().st_mtime_ns}"


def _ask_a_child(target: str) -> list[str]:
    code = ("import inspect, json, sys; from benchsuite.specs import load_object; "
            "print(json.dumps(list(inspect.signature(load_object(sys.argv[1])).parameters)))")
    try:
        done = subprocess.run([sys.executable, "-c", code, target], capture_output=True, text=True, timeout=300)
    except subprocess.TimeoutExpired:
        raise BenchsuiteError(f"reading the keyword arguments of {target!r} took over 300 s; import it by hand "
                              "to see why") from None
    if done.returncode != 0:
        last = (done.stderr.strip().splitlines() or ["no output"])[-1]
        raise BenchsuiteError(f"cannot read the keyword arguments of {target!r}: {last}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def _read_cache() -> dict[str, list[str]]:
    try:
        cache = json.loads(CACHE.read_text())
    except (OSError, ValueError):
        return {}
    return {k: v for k, v in cache.items() if isinstance(v, list) and all(isinstance(x, str) for x in v)} \
        if isinstance(cache, dict) else {}


def _write_cache(cache: dict[str, list[str]]) -> None:
    try:
        CACHE.parent.mkdir(parents=True, exist_ok=True)
        tmp = CACHE.with_name(f"{CACHE.name}.{os.getpid()}.tmp")
        tmp.write_text(json.dumps(cache, sort_keys=True))
        tmp.replace(CACHE)
    except OSError:
        pass  # a read-only home: ask again next time


def check(algorithm: AlgorithmSpec, task_id: str, table: str = "") -> None:
    """Raise on a broken hyper-parameter file, an unknown table, a name the algorithm does not take (a
    typo), or, for an algorithm that names its SB3 class, a value the suite would fail to turn into an object."""
    given, names, where = hyperparameters(algorithm, task_id, table), accepted(algorithm), f"{algorithm.id} on {task_id}"
    for key, value in given.items():
        if not isinstance(key, str):
            raise BenchsuiteError(f"hyper-parameter name {key!r} for {where} is not a string: quote it in the YAML")
        if not _finite(value):
            raise BenchsuiteError(f"hyper-parameter {key} for {where} holds a NaN or infinite number; hyper-parameters "
                                  "must be finite (records hold finite numbers only)")
    for key in given if names is not None else ():
        if key not in names:
            raise UnknownIdError("hyper-parameter", key, names, where)
    if isinstance(algorithm.accepts, str):
        _check_named_values(given, where)


def _finite(value: Any) -> bool:
    """No NaN or infinity anywhere in ``value`` (which `_bounded` keeps shallow)."""
    stack = [value]
    while stack:
        node = stack.pop()
        if isinstance(node, float) and not math.isfinite(node):
            return False
        stack.extend(node.values() if isinstance(node, Mapping) else node if isinstance(node, (list, tuple)) else ())
    return True


def _check_named_values(given: Mapping[str, Any], where: str) -> None:
    if "noise_std" in given and "noise_type" not in given:
        raise BenchsuiteError(f"hyper-parameter noise_std for {where} needs a noise_type beside it "
                              f"({' or '.join(NOISE_TYPES)})")
    if "noise_type" in given and given["noise_type"] not in NOISE_TYPES:
        raise UnknownIdError("noise_type", str(given["noise_type"]), NOISE_TYPES, where)
    activation = (given.get("policy_kwargs") or {}).get("activation_fn")
    if isinstance(activation, str) and activation not in ACTIVATIONS:
        raise UnknownIdError("activation_fn", activation, ACTIVATIONS, where)
