"""A stable-baselines3 model's training state as safe checkpoint parts, and back (`benchsuite.sb3.train`).

What SB3's own ``save`` writes minus its pickled parts: every torch state dict and variable the algorithm
names in ``_get_torch_save_params`` (the policy, its optimizers, SAC's entropy coefficient), the step
and update counters, VecNormalize's running statistics and the filled part of an off-policy replay
buffer. The model is rebuilt from the same hyper-parameters first, so nothing else needs saving.
"""

from __future__ import annotations

from operator import attrgetter
from typing import Any

import numpy as np

from ..checkpoints import Saved

BUFFER_ARRAYS = ("observations", "next_observations", "actions", "rewards", "dones", "timeouts")
COUNTERS = ("num_timesteps", "_n_updates", "_episode_num")


def state(model) -> dict[str, Any]:
    """``tensors``, ``arrays`` and ``meta`` for `TrainContext.save_checkpoint`."""
    state_dicts, variables = model._get_torch_save_params()
    tensors = {name: attrgetter(name)(model).state_dict() for name in state_dicts}
    tensors |= {f"variable:{name}": attrgetter(name)(model).detach().clone() for name in variables}
    meta = {name: int(getattr(model, name)) for name in COUNTERS if hasattr(model, name)}
    arrays = {}
    for name, rms in _running_stats(model.get_vec_normalize_env()).items():
        arrays |= {f"{name}.mean": rms.mean, f"{name}.var": rms.var, f"{name}.count": np.asarray(rms.count)}
    buffer = getattr(model, "replay_buffer", None)
    if buffer is not None:
        filled = buffer.buffer_size if buffer.full else buffer.pos
        for name, array in _buffer_arrays(buffer).items():
            arrays[f"replay.{name}"] = array[:filled]
        meta["replay"] = {"pos": int(buffer.pos), "full": bool(buffer.full)}
    return {"tensors": tensors, "arrays": arrays, "meta": meta}


def restore(model, saved: Saved) -> int:
    """Load ``saved`` into ``model`` (built as the saved one was); returns the steps it had trained."""
    import torch

    state_dicts, variables = model._get_torch_save_params()
    for name in state_dicts:
        attrgetter(name)(model).load_state_dict(saved.tensors[name])
    with torch.no_grad():
        for name in variables:
            attrgetter(name)(model).copy_(saved.tensors[f"variable:{name}"])
    for name in COUNTERS:
        if name in saved.meta:
            setattr(model, name, saved.meta[name])
    for name, rms in _running_stats(model.get_vec_normalize_env()).items():
        rms.mean, rms.var = saved.arrays[f"{name}.mean"].copy(), saved.arrays[f"{name}.var"].copy()
        rms.count = float(saved.arrays[f"{name}.count"])
    buffer = getattr(model, "replay_buffer", None)
    if buffer is not None and "replay" in saved.meta:
        for name, array in _buffer_arrays(buffer).items():
            array[:len(saved.arrays[f"replay.{name}"])] = saved.arrays[f"replay.{name}"]
        buffer.pos, buffer.full = saved.meta["replay"]["pos"], saved.meta["replay"]["full"]
    return model.num_timesteps


def _running_stats(env) -> dict:
    """VecNormalize's RunningMeanStd objects by name (observations per key for dict spaces); ``env``
    is the model's VecNormalize, wherever it sits among its wrappers, or None."""
    if env is None:
        return {}
    found = {"ret_rms": env.ret_rms}
    if isinstance(env.obs_rms, dict):
        found |= {f"obs_rms.{key}": rms for key, rms in env.obs_rms.items()}
    else:
        found["obs_rms"] = env.obs_rms
    return found


def _buffer_arrays(buffer) -> dict[str, np.ndarray]:
    """The buffer's storage arrays by name (observations per key for a DictReplayBuffer)."""
    arrays = {}
    for name in BUFFER_ARRAYS:
        value = getattr(buffer, name, None)
        if isinstance(value, dict):
            arrays |= {f"{name}.{key}": array for key, array in value.items()}
        elif isinstance(value, np.ndarray):
            arrays[name] = value
    return arrays
