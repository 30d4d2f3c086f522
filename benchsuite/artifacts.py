"""Stored policies: a run's final policy as safetensors weights and JSON metadata, never pickle.

Each ok run whose policy can be stored leaves two files in the store's policy folder
(``<stem>-policies/``), named after the run: ``<name>.safetensors`` (every array: weights,
observation-normalization statistics, space bounds) and ``<name>.json`` (what to rebuild, in plain
JSON). The record's ``policy`` holds both files' SHA-256, so a file changed afterwards is refused.
`benchsuite export` copies them beside the committed results (``leaderboard/policies/``) and
`benchsuite rescore` evaluates them again on another protocol without retraining.

A policy says how it is stored (`Policy.artifact`); the ``kind`` in its metadata says how it is rebuilt:
- ``sb3``: a stable-baselines3 policy (an MLP: PPO, SAC, TD3, DQN, a fitted ActorCriticPolicy), the weights it
  acts with (its critic is not kept: ``not_stored``), and its VecNormalize statistics. Rebuilt here from its
  class and constructor arguments, without the training plugin's code: classes are named, and only classes
  of torch and stable-baselines3 are accepted.
- ``linear``: u = clip(-K x), a fixed controller.
- ``plugin``: anything else; the algorithm's ``load_policy`` function rebuilds it (in the plugin's process).
"""

from __future__ import annotations

import hashlib
import importlib
import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .errors import BenchsuiteError

FORMAT = 1
MAX_BYTES = 64 * 2**20  # one stored policy's weights (a course MLP is ~1 MB)
MAX_META_BYTES = 2**20
CLASS_PREFIXES = ("torch.", "stable_baselines3.")  # the only classes an sb3 artifact may name
ARRAY_KINDS = "biuf"


class ArtifactError(BenchsuiteError):
    """A stored policy that is missing, changed since its run, or not one we can rebuild."""


@dataclass
class Artifact:
    """A policy as named arrays and JSON metadata (``meta["kind"]`` says how to rebuild it)."""
    arrays: dict[str, np.ndarray] = field(default_factory=dict)
    meta: dict[str, Any] = field(default_factory=dict)


# -- files ------------------------------------------------------------------------------------------
def write(artifact: Artifact, folder: Path, name: str) -> dict:
    """Write ``name``.safetensors and ``name``.json into ``folder``; returns the record's ``policy``."""
    from safetensors.numpy import save

    arrays = {k: np.ascontiguousarray(v) for k, v in checked(artifact).arrays.items()}
    weights = save(arrays) if arrays else save({"_": np.zeros(0, np.float32)})
    meta = json.dumps({"format": FORMAT, **artifact.meta}, sort_keys=True, allow_nan=False).encode()
    folder.mkdir(parents=True, exist_ok=True)
    for suffix, data in ((".safetensors", weights), (".json", meta)):
        tmp = folder / f"{name}{suffix}.tmp"
        tmp.write_bytes(data)
        tmp.replace(folder / f"{name}{suffix}")
    return {"name": name, "weights_sha256": _sha(weights), "meta_sha256": _sha(meta), "bytes": len(weights) + len(meta)}


def files(folder: Path, policy: Mapping) -> dict[str, Path]:
    """The two files of a record's ``policy`` in ``folder``, by suffix (they may not exist)."""
    return {suffix: Path(folder) / f"{policy['name']}{suffix}" for suffix in (".safetensors", ".json")}


def missing(folder: Path, policy: Mapping) -> Path | None:
    """The first file of a record's ``policy`` that ``folder`` lacks, or None."""
    return next((path for path in files(folder, policy).values() if not path.is_file()), None)


def read(folder: Path, policy: Mapping) -> Artifact:
    """The artifact a record's ``policy`` names, from ``folder``; ArtifactError if a file is missing or changed."""
    from safetensors.numpy import load

    digests = {".safetensors": policy["weights_sha256"], ".json": policy["meta_sha256"]}
    data = {}
    for suffix, path in files(folder, policy).items():
        if not path.is_file():
            raise ArtifactError(f"stored policy {path} is missing; export the run's store with its policies folder "
                                "(`benchsuite export`) or rerun the cell")
        data[suffix] = path.read_bytes()
        if _sha(data[suffix]) != digests[suffix]:
            raise ArtifactError(f"stored policy {path} changed since its run (SHA-256 differs from the record's); "
                                "restore the file or rerun the cell")
    arrays = {k: v for k, v in load(data[".safetensors"]).items() if k != "_"}
    return Artifact(arrays, json.loads(data[".json"]))


def checked(artifact) -> Artifact:
    """The artifact a policy (possibly a plugin's) returned, if it is one we can store."""
    if not isinstance(artifact, Artifact) or not isinstance(artifact.meta, dict):
        raise ArtifactError(f"Policy.artifact returned {type(artifact).__name__}; it must return an Artifact")
    if not isinstance(artifact.meta.get("kind"), str):
        raise ArtifactError("a stored policy's metadata must name its kind (sb3, linear or plugin)")
    if len(json.dumps(artifact.meta, allow_nan=False)) > MAX_META_BYTES:
        raise ArtifactError(f"a stored policy's metadata is over {MAX_META_BYTES} bytes of JSON")
    total = 0
    for key, value in artifact.arrays.items():
        if not (isinstance(key, str) and isinstance(value, np.ndarray) and value.dtype.kind in ARRAY_KINDS):
            raise ArtifactError(f"a stored policy's array {key!r} is not a numeric numpy array")
        total += value.nbytes
    if total > MAX_BYTES:
        raise ArtifactError(f"a stored policy of {total} bytes is over the {MAX_BYTES}-byte limit")
    return artifact


def _sha(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


# -- stable-baselines3 ------------------------------------------------------------------------------
def from_sb3(policy, normalizer, deterministic: bool, prefix: str = "") -> Artifact:
    """An SB3 policy (``model.policy``) and its VecNormalize (or None) as an ``sb3`` artifact. ``prefix`` starts
    its array names: a plugin's policy made of several SB3 policies stores each under its own.

    Only what acting reads is stored: not the critic (`_critic`: half of a PPO policy's weights), and a
    module that SB3 registers under several names (PPO's shared features extractor) once."""
    critic = _critic(policy)
    arrays, seen = {}, set()
    for name, tensor in policy.state_dict().items():
        alias = (tensor.data_ptr(), tuple(tensor.shape), tuple(tensor.stride()))
        if name.startswith(critic) or (tensor.numel() and alias in seen):
            continue
        seen.add(alias)
        arrays[f"{prefix}policy.{name}"] = tensor.detach().cpu().numpy()
    kwargs = _encode(policy._get_constructor_parameters(), f"{prefix}kwargs", arrays)
    meta = {"kind": "sb3", "prefix": prefix, "class": _class_name(type(policy)), "kwargs": kwargs,
            "deterministic": bool(deterministic), "normalizer": _normalizer(normalizer, arrays, prefix),
            "not_stored": list(critic)}
    return Artifact(arrays, meta)


def _critic(policy) -> tuple[str, ...]:
    """The state-dict prefixes of what an SB3 policy learns with but never acts with: value networks, Q-networks
    and target networks. Their weights are not stored; the rebuilt policy keeps its fresh ones there."""
    from stable_baselines3.common.policies import ActorCriticPolicy
    from stable_baselines3.dqn.policies import DQNPolicy
    from stable_baselines3.sac.policies import SACPolicy
    from stable_baselines3.td3.policies import TD3Policy

    for kind, prefixes in ((ActorCriticPolicy, ("mlp_extractor.value_net.", "value_net.", "vf_features_extractor.")),
                           (SACPolicy, ("critic.", "critic_target.")),
                           (TD3Policy, ("critic.", "critic_target.", "actor_target.")),
                           (DQNPolicy, ("q_net_target.",))):
        if isinstance(policy, kind):
            return prefixes
    return ()


def sb3_policy(artifact: Artifact, classes: tuple[type, ...] = ()):
    """The SB3 policy an ``sb3`` artifact holds (``artifact.meta`` is `from_sb3`'s), its weights loaded, and its
    observation normalizer. ``classes``: a plugin's own classes the artifact may name besides torch's and SB3's."""
    import torch

    meta, arrays = artifact.meta, artifact.arrays
    allowed = {_class_name(c): c for c in classes}
    policy = _class(meta["class"], allowed)(**_decode(meta["kwargs"], arrays, allowed))
    head = f"{meta['prefix']}policy."
    weights = {k[len(head):]: torch.as_tensor(v) for k, v in arrays.items() if k.startswith(head)}
    try:
        unread = policy.load_state_dict(weights, strict=False)
    except RuntimeError as exc:  # a stored weight whose shape is not the module's
        why = str(exc).strip().splitlines()[-1].strip()
        raise ArtifactError(f"a stored policy's weights do not fit its class ({why})") from None
    _check_complete(policy, set(weights), unread, meta.get("not_stored", []))
    policy.set_training_mode(False)
    return policy, Normalizer.from_meta(meta.get("normalizer"), arrays)


def _check_complete(policy, loaded: set[str], unread, not_stored) -> None:
    """Every weight acting may read was loaded: a missing one is the critic the artifact declares it left out, or
    another name of a loaded module (SB3's shared extractor); weights the class does not have are refused."""
    if unread.unexpected_keys:
        raise ArtifactError(f"a stored policy holds weights its class does not have: {unread.unexpected_keys[:3]}")
    if not (isinstance(not_stored, list) and all(isinstance(p, str) and p for p in not_stored)):
        raise ArtifactError("a stored policy's not_stored must be a list of weight-name prefixes")
    state = policy.state_dict()
    read = {state[k].data_ptr() for k in loaded}
    missing = [k for k in unread.missing_keys if not (k.startswith(tuple(not_stored)) or
                                                      (state[k].numel() and state[k].data_ptr() in read))]
    if missing:
        raise ArtifactError(f"a stored policy lacks weights its class acts with: {missing[:3]}")


@dataclass
class Normalizer:
    """VecNormalize's ``normalize_obs``, from its saved statistics (per key for dict observations)."""
    stats: dict[str | None, tuple[np.ndarray, np.ndarray]]
    epsilon: float
    clip: float

    @classmethod
    def from_meta(cls, meta: Mapping | None, arrays: Mapping[str, np.ndarray]) -> Normalizer | None:
        if not meta:
            return None
        keys, at = meta["keys"], meta["at"]
        stats = {key: (arrays[f"{at}{'.' + key if key else ''}.mean"], arrays[f"{at}{'.' + key if key else ''}.var"])
                 for key in (keys if keys is not None else [None])}
        return cls(stats, float(meta["epsilon"]), float(meta["clip_obs"]))

    def normalize_obs(self, obs):
        if None in self.stats:
            return self._one(obs, *self.stats[None])
        return {**obs, **{key: self._one(obs[key], *stat) for key, stat in self.stats.items()}}

    def _one(self, obs: np.ndarray, mean: np.ndarray, var: np.ndarray) -> np.ndarray:
        return np.clip((obs - mean) / np.sqrt(var + self.epsilon), -self.clip, self.clip).astype(np.float32)


def _normalizer(env, arrays: dict, prefix: str) -> dict | None:
    if env is None or not env.norm_obs:
        return None
    at = f"{prefix}obs_rms"
    if isinstance(env.obs_rms, dict):
        keys = list(env.norm_obs_keys)
        for key in keys:
            arrays[f"{at}.{key}.mean"], arrays[f"{at}.{key}.var"] = env.obs_rms[key].mean, env.obs_rms[key].var
    else:
        keys = None
        arrays[f"{at}.mean"], arrays[f"{at}.var"] = env.obs_rms.mean, env.obs_rms.var
    return {"keys": keys, "at": at, "epsilon": float(env.epsilon), "clip_obs": float(env.clip_obs)}


def _class_name(cls: type) -> str:
    return f"{cls.__module__}:{cls.__qualname__}"


def _class(name: str, allowed: Mapping[str, type] | None = None) -> type:
    """A class of torch or stable-baselines3 by its ``module:qualname`` (or one of ``allowed``, a plugin's own);
    nothing else is imported."""
    if allowed and name in allowed:
        return allowed[name]
    module, _, qualname = name.partition(":")
    if not module.startswith(CLASS_PREFIXES) or not qualname.isidentifier():
        raise ArtifactError(f"a stored policy names class {name!r}; an sb3 artifact may name only classes of "
                            "torch and stable-baselines3 (store the policy as kind 'plugin' instead)")
    found = getattr(importlib.import_module(module), qualname, None)
    if not isinstance(found, type):
        raise ArtifactError(f"a stored policy names class {name!r}, which this installation does not have")
    import torch

    if not issubclass(found, (torch.nn.Module, torch.optim.Optimizer)):  # what a policy is built of; nothing
        # else of torch's (data loaders, stores, packages) is ever constructed from a stored policy
        raise ArtifactError(f"a stored policy names class {name!r}, which is not a torch module or optimizer")
    return found


def _encode(value, path: str, arrays: dict):
    """Constructor arguments as JSON: arrays go into ``arrays`` (by ``path``), classes by name, spaces by kind."""
    from gymnasium import spaces

    if isinstance(value, spaces.Box):
        arrays[f"{path}.low"], arrays[f"{path}.high"] = value.low, value.high
        return {"space": "Box", "at": path, "dtype": str(value.dtype)}
    if isinstance(value, spaces.Discrete):
        return {"space": "Discrete", "n": int(value.n), "start": int(value.start)}
    if isinstance(value, spaces.MultiDiscrete):
        arrays[f"{path}.nvec"] = value.nvec
        return {"space": "MultiDiscrete", "at": path}
    if isinstance(value, spaces.Dict):
        return {"space": "Dict", "spaces": {k: _encode(v, f"{path}.{k}", arrays) for k, v in value.spaces.items()}}
    if isinstance(value, type):
        return {"class": _class_name(value)}
    if callable(value):  # the dummy learning-rate schedule SB3 passes: not needed to act
        return {"schedule": 0.0}
    if isinstance(value, Mapping):
        return {"dict": {str(k): _encode(v, f"{path}.{k}", arrays) for k, v in value.items()}}
    if isinstance(value, (list, tuple)):
        return {"list": [_encode(v, f"{path}.{i}", arrays) for i, v in enumerate(value)]}
    if value is None or isinstance(value, (bool, int, float, str)):
        return {"value": value}
    raise ArtifactError(f"cannot store constructor argument {path} of type {type(value).__name__}")


def _decode(encoded: Mapping, arrays: Mapping[str, np.ndarray], allowed: Mapping[str, type] | None = None):
    from gymnasium import spaces

    kind = encoded.get("space")
    if kind == "Box":
        at = encoded["at"]
        return spaces.Box(arrays[f"{at}.low"], arrays[f"{at}.high"], dtype=np.dtype(encoded["dtype"]))
    if kind == "Discrete":
        return spaces.Discrete(encoded["n"], start=encoded["start"])
    if kind == "MultiDiscrete":
        return spaces.MultiDiscrete(arrays[f"{encoded['at']}.nvec"])
    if kind == "Dict":
        return spaces.Dict({k: _decode(v, arrays, allowed) for k, v in encoded["spaces"].items()})
    if "class" in encoded:
        return _class(encoded["class"], allowed)
    if "schedule" in encoded:
        value = float(encoded["schedule"])
        return lambda _: value
    if "dict" in encoded:
        return {k: _decode(v, arrays, allowed) for k, v in encoded["dict"].items()}
    if "list" in encoded:
        return [_decode(v, arrays, allowed) for v in encoded["list"]]
    if "value" in encoded:
        return encoded["value"]
    raise ArtifactError(f"a stored policy holds a constructor argument this version cannot read ({str(encoded)[:80]})")


# -- back to a policy -------------------------------------------------------------------------------
DATA_KINDS = ("sb3", "linear")  # rebuilt from arrays by the suite's own code: no plugin's code runs


def data_policy(artifact: Artifact):
    """The `Policy` a trained policy's artifact (not read from files) holds, rebuilt here if it is of a
    kind the suite rebuilds from its arrays alone (`DATA_KINDS`); else None."""
    if artifact.meta.get("kind") not in DATA_KINDS:
        return None
    return policy_from(Artifact(artifact.arrays, {**artifact.meta, "format": FORMAT}))


def policy_from(artifact: Artifact, load_policy=None):
    """The `Policy` an artifact stores: ``sb3`` and ``linear`` rebuilt here, ``plugin`` by ``load_policy``
    (the algorithm's function, called with the artifact)."""
    from .policies import LinearPolicy

    kind = artifact.meta.get("kind")
    if artifact.meta.get("format") != FORMAT:
        raise ArtifactError(f"a stored policy of format {artifact.meta.get('format')!r}; this version reads {FORMAT}")
    if kind == "sb3":
        from .sb3 import SB3Policy

        policy, normalizer = sb3_policy(artifact)
        return SB3Policy(policy, deterministic=bool(artifact.meta["deterministic"]), normalizer=normalizer)
    if kind == "linear":
        return LinearPolicy(*(artifact.arrays[k] for k in ("gain", "low", "high")))
    if kind == "plugin":
        if load_policy is None:
            raise ArtifactError("this stored policy is rebuilt by its algorithm's load_policy, which it does not declare")
        return load_policy(artifact)
    raise ArtifactError(f"a stored policy of kind {kind!r}; known kinds: sb3, linear, plugin")
