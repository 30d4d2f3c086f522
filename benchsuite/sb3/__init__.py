"""The stable-baselines3 adapter: a `TrainContext`'s envs, table, progress and checkpoints in SB3's terms.

Kept out of `TrainContext`, which is the plugin contract and knows no library: a plugin built on
SB3 calls ``sb3.train(ctx, PPO)`` for the whole of its ``train``, or the pieces (`vec_env`,
`hyperparameters`, `callback`, `policy`) when it drives SB3 itself. Importing this module imports
torch and stable-baselines3, so a plugin imports it inside ``train``: listing plugins stays instant.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from stable_baselines3.common import noise
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.logger import Logger
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize
from torch import nn

from ..errors import UnknownIdError
from ..hyperparams import ACTIVATIONS, NOISE_TYPES
from ..policies import Policy
from ..training import TrainContext
from . import state as _state

__all__ = ["SB3Policy", "callback", "hyperparameters", "policy", "quiet", "train", "vec_env"]


class SB3Policy(Policy):
    """A stable-baselines3 model (or a bare SB3 policy) as a suite policy; observations pass
    through the model's VecNormalize statistics, if it trained behind one."""

    def __init__(self, model, deterministic: bool = True, normalizer=None):
        self.model, self.deterministic = model, deterministic
        self.normalizer = model.get_vec_normalize_env() if hasattr(model, "get_vec_normalize_env") else normalizer

    def act(self, obs: np.ndarray) -> np.ndarray:
        if self.normalizer is not None:
            obs = self.normalizer.normalize_obs(obs)
        return self.model.predict(obs, deterministic=self.deterministic)[0]

    def artifact(self):
        from ..artifacts import from_sb3

        return from_sb3(getattr(self.model, "policy", self.model), self.normalizer, self.deterministic)


def train(ctx: TrainContext, algorithm_class, policy_class: str = "MlpPolicy") -> SB3Policy:
    """The whole train() of a stable-baselines3 plugin: the table (``n_envs`` and ``normalize`` are
    ours, the rest the algorithm's keyword arguments), ``ctx.steps`` of learning with progress and
    curve points reported, the trained model as a suite policy. Resumable: with checkpoints on, the
    model's state is saved between rollouts and restored on a rerun."""
    hp = hyperparameters(ctx)
    env = vec_env(ctx, hp.pop("n_envs", 1), normalize=hp.pop("normalize", False), gamma=hp.get("gamma", 0.99))
    model = quiet(algorithm_class(policy_class, env, seed=ctx.seed, device="cpu", verbose=0, **hp))
    done = _state.restore(model, ctx.resumed) if ctx.resumed else 0
    if done < ctx.steps:
        model.learn(ctx.steps - done, callback=[callback(ctx), _Saver(ctx)], reset_num_timesteps=not done)
    return policy(ctx, model)


def vec_env(ctx: TrainContext, n_envs: int = 1, *, normalize: bool = False, gamma: float = 0.99):
    """A DummyVecEnv of ``n_envs`` monitored training envs, optionally behind VecNormalize
    (observations and rewards; `policy` carries the observation statistics to evaluation)."""
    venv = DummyVecEnv([lambda i=i: Monitor(ctx.make_env(i)) for i in range(n_envs)])
    return VecNormalize(venv, gamma=gamma) if normalize else venv


def hyperparameters(ctx: TrainContext) -> dict[str, Any]:
    """The cell's table with what YAML cannot hold resolved: ``policy_kwargs.activation_fn`` names
    ("relu", "tanh") to torch modules; rl-baselines3-zoo's ``lin_<value>`` (a learning rate or clip
    range decaying linearly to 0 over training, or over ``schedule_horizon`` steps where the table sets
    it) to SB3 schedules; its ``noise_type`` ("normal", "ornstein-uhlenbeck") with ``noise_std`` to an
    ``action_noise`` object."""
    hp = dict(ctx.hyperparameters)
    horizon = hp.pop("schedule_horizon", None)
    hp = {k: _schedule(k, v, ctx.steps, horizon) for k, v in hp.items()}
    if "noise_type" in hp:
        hp["action_noise"] = _action_noise(ctx, hp.pop("noise_type"), hp.pop("noise_std", 0.1))
    policy_kwargs = dict(hp.get("policy_kwargs", {}))
    if isinstance(policy_kwargs.get("activation_fn"), str):
        policy_kwargs["activation_fn"] = getattr(nn, _named(ACTIVATIONS, "activation_fn", policy_kwargs["activation_fn"]))
        hp["policy_kwargs"] = policy_kwargs
    return hp


def callback(ctx: TrainContext) -> BaseCallback:
    """An SB3 callback that reports progress and curve points to the suite."""
    return _Reporter(ctx)


def quiet(model):
    """``model`` with a logger that writes nowhere (SB3 otherwise makes a folder in /tmp per learn)."""
    model.set_logger(Logger(folder=None, output_formats=[]))
    return model


def policy(ctx: TrainContext, model) -> SB3Policy:
    """The trained ``model`` as a suite policy, deterministic where the algorithm evaluates so."""
    return SB3Policy(model, deterministic=ctx.algorithm.deterministic_eval)


class _Reporter(BaseCallback):
    def __init__(self, ctx: TrainContext):
        super().__init__()
        self.ctx = ctx

    def _on_step(self) -> bool:
        self.ctx.report(self.num_timesteps, lambda: policy(self.ctx, self.model))
        return True


class _Saver(BaseCallback):
    """Saves the model's training state when a checkpoint is due, between rollouts."""

    def __init__(self, ctx: TrainContext):
        super().__init__()
        self.ctx = ctx

    def _on_rollout_start(self) -> None:  # the last rollout's updates are done: a consistent state
        if self.ctx.checkpoint_due():
            self.ctx.save_checkpoint(self.model.num_timesteps, **_state.state(self.model))

    def _on_step(self) -> bool:
        return True


def _named(classes: dict[str, str], kind: str, name: str) -> str:
    """The class that the YAML name ``name`` stands for (``hyperparams.check`` refuses others at plan time)."""
    if name not in classes:
        raise UnknownIdError(kind, name, classes)
    return classes[name]


def _action_noise(ctx: TrainContext, kind: str, std: float):
    n = ctx.action_space.shape[0]
    return getattr(noise, _named(NOISE_TYPES, "noise_type", kind))(mean=np.zeros(n), sigma=float(std) * np.ones(n))


def _schedule(name: str, value: Any, steps: int, horizon: int | None) -> Any:
    """``lin_<start>``: SB3 schedule falling linearly from start to 0 over ``horizon`` environment steps (None:
    over the cell's ``steps``), so that cells of every budget follow one schedule where a table fixes it."""
    if not (isinstance(value, str) and value.startswith("lin_")):
        return value
    try:
        start = float(value[4:])
    except ValueError:
        raise ValueError(f"{name}: {value!r} is not a linear schedule; write lin_<number>, e.g. lin_4.5e-4") from None
    over = horizon or steps
    return lambda progress_remaining: start * max(0.0, 1.0 - (1.0 - progress_remaining) * steps / over)  # SB3's
    # progress goes from 1 to 0 over the cell's steps
