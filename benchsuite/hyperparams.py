"""Hyper-parameters per algorithm x task, from YAML keyed by task family or id, with a ``default``;
names checked against what the algorithm accepts before any cell runs."""

from __future__ import annotations

import inspect
from collections.abc import Mapping
from importlib import resources
from typing import Any

import yaml

from .errors import BenchsuiteError, UnknownIdError
from .specs import AlgorithmSpec, load_object

SUITE_KEYS = {"n_envs", "normalize"}  # TrainContext.train_sb3's own; the rest are the algorithm's keyword arguments
NOISE_KEYS = {"noise_type", "noise_std"}  # rl-baselines3-zoo's spelling of an off-policy algorithm's action_noise
# The names YAML gives for what TrainContext.sb3_hyperparameters turns into objects, and those objects' classes.
NOISE_TYPES = {"normal": "NormalActionNoise", "ornstein-uhlenbeck": "OrnsteinUhlenbeckActionNoise"}
ACTIVATIONS = {"relu": "ReLU", "tanh": "Tanh", "elu": "ELU", "leaky_relu": "LeakyReLU"}  # torch.nn's
SUITE_OWNED = {"self", "policy", "env", "seed", "device", "verbose"}  # the suite passes these itself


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


def accepted(algorithm: AlgorithmSpec) -> set[str] | None:
    """The hyper-parameter names ``algorithm`` takes (None: it does not say): its ``accepts`` list, or
    the keyword arguments of the class it names ("stable_baselines3:SAC") plus the suite's own."""
    if algorithm.accepts is None or not isinstance(algorithm.accepts, str):
        return None if algorithm.accepts is None else set(algorithm.accepts)
    parameters = inspect.signature(load_object(algorithm.accepts)).parameters
    noise = NOISE_KEYS if "action_noise" in parameters else set()
    return {name for name in parameters if not name.startswith("_")} - SUITE_OWNED | SUITE_KEYS | noise


def check(algorithm: AlgorithmSpec, task_id: str) -> None:
    """Raise on a broken hyper-parameter file, a name the algorithm does not take (a typo), or, for an
    algorithm that names its SB3 class, a value the suite would fail to turn into an object."""
    given, names, where = hyperparameters(algorithm, task_id), accepted(algorithm), f"{algorithm.id} on {task_id}"
    for key in given if names is not None else ():
        if key not in names:
            raise UnknownIdError("hyper-parameter", key, names, where)
    if isinstance(algorithm.accepts, str):
        _check_named_values(given, where)


def _check_named_values(given: Mapping[str, Any], where: str) -> None:
    if "noise_std" in given and "noise_type" not in given:
        raise BenchsuiteError(f"hyper-parameter noise_std for {where} needs a noise_type beside it "
                              f"({' or '.join(NOISE_TYPES)})")
    if "noise_type" in given and given["noise_type"] not in NOISE_TYPES:
        raise UnknownIdError("noise_type", str(given["noise_type"]), NOISE_TYPES, where)
    activation = (given.get("policy_kwargs") or {}).get("activation_fn")
    if isinstance(activation, str) and activation not in ACTIVATIONS:
        raise UnknownIdError("activation_fn", activation, ACTIVATIONS, where)
