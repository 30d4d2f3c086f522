"""Hyper-parameters per algorithm x task, from YAML keyed by task family or id, with a ``default``."""

from __future__ import annotations

from collections.abc import Mapping
from importlib import resources
from typing import Any

import yaml

from .errors import BenchsuiteError
from .specs import AlgorithmSpec


def _read(source: str) -> Any:
    package, _, name = source.partition(":")
    try:
        return yaml.safe_load(resources.files(package).joinpath(name).read_text()) or {}
    except (ModuleNotFoundError, FileNotFoundError) as exc:
        raise BenchsuiteError(f"hyper-parameter file {source!r} not found ({exc}); check the package:path") from exc
    except yaml.YAMLError as exc:
        raise BenchsuiteError(f"hyper-parameter file {source!r} is not valid YAML: {exc}".splitlines()[0]) from exc


def _table(source: Mapping[str, Any] | str) -> Mapping[str, Any]:
    table = _read(source) if isinstance(source, str) else source
    if not isinstance(table, Mapping) or not all(isinstance(v, Mapping) for v in table.values()):
        raise BenchsuiteError(f"hyper-parameters {source!r} must map task ids (or 'default') to mappings")
    return table


def hyperparameters(algorithm: AlgorithmSpec, task_id: str) -> dict[str, Any]:
    """``default``, overlaid with the task family's section (the id without its version, e.g.
    ``noisy-cartpole``, for every version), overlaid with the exact id's section, overlaid with
    the algorithm's own ``overrides``."""
    table = _table(algorithm.hyperparameters)
    family = task_id.rsplit("-v", 1)[0]
    return {**table.get("default", {}), **table.get(family, {}), **table.get(task_id, {}), **algorithm.overrides}
