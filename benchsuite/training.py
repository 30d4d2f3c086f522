"""What a plugin trains through: the protocol's training contexts, the budget, the seed.

A `TrainContext` never holds an evaluation context. The plugin reports progress with
``ctx.report(steps, policy)``; when a curve point is due the suite evaluates that policy on the
held-out contexts for the learning curve (the plugin never sees the scores). A *checkpoint* is saved
training state (`evaluate --checkpoint-every`), never an evaluation.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import gymnasium as gym
import numpy as np

from .checkpoints import Checkpoints, Saved
from .contexts import Context
from .errors import UnknownIdError
from .hyperparams import ACTIVATIONS, NOISE_TYPES
from .policies import Policy, SB3Policy
from .specs import AlgorithmSpec, Budget, Protocol, TaskSpec


def _named(classes: dict[str, str], kind: str, name: str) -> str:
    """The class that the YAML name ``name`` stands for (``hyperparams.check`` refuses others at plan time)."""
    if name not in classes:
        raise UnknownIdError(kind, name, classes)
    return classes[name]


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


class ContextSampler(gym.Wrapper):
    """Each episode runs in a context drawn uniformly from the training set (seeded)."""

    def __init__(self, env: gym.Env, contexts: Sequence[Context], seed: int):
        super().__init__(env)
        self.contexts = list(contexts)
        self._rng = np.random.default_rng(seed)

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        if len(self.contexts) > 1:
            self.env.unwrapped.set_context(self.contexts[self._rng.integers(len(self.contexts))])
        return self.env.reset(seed=seed, options=options)


@dataclass
class TrainContext:
    task: TaskSpec
    protocol: Protocol
    algorithm: AlgorithmSpec
    budget: Budget
    seed: int
    steps: int  # environment steps the plugin may take
    contexts: tuple[Context, ...]  # the protocol's TRAINING contexts, nothing else
    hyperparameters: dict[str, Any] = field(default_factory=dict)
    on_progress: Callable[[int], None] = lambda steps: None
    on_curve_point: Callable[[int, Policy], None] = lambda steps, policy: None
    curve_steps: tuple[int, ...] = ()  # the steps at which the learning curve gets a point
    interface: str | None = None  # the action interface this cell drives; None: the algorithm's default
    regime: str | None = None  # the observation regime of this cell; None: the algorithm's own
    checkpoints: Checkpoints | None = None  # with `evaluate --checkpoint-every`: where training state is saved
    resumed: Saved | None = None  # the saved state this cell continues from (restore it at the start of train)

    def __post_init__(self):
        done = self.resumed.steps if self.resumed else -1
        self._pending = [s for s in self.curve_steps if s > done]  # the curve's points still to come
        self.interface = self.interface or self.algorithm.default_interface(self.task)
        self.regime = self.regime or self.algorithm.regime

    # -- environments over the training contexts -------------------------------------------
    def make_env(self, index: int = 0) -> gym.Env:
        """One training env; env ``index`` starts in training context ``index`` (mod their number)."""
        first = self.contexts[index % len(self.contexts)]
        env = self.task.make_env(first, protocol=self.protocol, interface=self.interface,
                                 regime=self.regime, split="train")
        return ContextSampler(env, self.contexts, seed=self.seed + index)

    def make_vec_env(self, n_envs: int = 1, *, normalize: bool = False, gamma: float = 0.99):
        """A stable-baselines3 DummyVecEnv of monitored training envs, optionally behind VecNormalize
        (observations and rewards; `policy_from_sb3` carries the observation statistics to evaluation)."""
        from stable_baselines3.common.monitor import Monitor
        from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

        venv = DummyVecEnv([lambda i=i: Monitor(self.make_env(i)) for i in range(n_envs)])
        return VecNormalize(venv, gamma=gamma) if normalize else venv

    def sb3_hyperparameters(self) -> dict[str, Any]:
        """The hyper-parameters with what YAML cannot hold resolved: ``policy_kwargs.activation_fn`` names
        ("relu", "tanh") to torch modules, and rl-baselines3-zoo's ``lin_<value>`` (a learning rate or
        clip range decaying linearly to 0 over training, or over ``schedule_horizon`` steps where the table
        sets it) to SB3 schedules, and its ``noise_type``
        ("normal", "ornstein-uhlenbeck") with ``noise_std`` to an ``action_noise`` object."""
        from torch import nn

        hp = dict(self.hyperparameters)
        horizon = hp.pop("schedule_horizon", None)
        hp = {k: _schedule(k, v, self.steps, horizon) for k, v in hp.items()}
        if "noise_type" in hp:
            hp["action_noise"] = self._action_noise(hp.pop("noise_type"), hp.pop("noise_std", 0.1))
        policy_kwargs = dict(hp.get("policy_kwargs", {}))
        if isinstance(policy_kwargs.get("activation_fn"), str):
            policy_kwargs["activation_fn"] = getattr(nn, _named(ACTIVATIONS, "activation_fn", policy_kwargs["activation_fn"]))
            hp["policy_kwargs"] = policy_kwargs
        return hp

    def _action_noise(self, kind: str, std: float):
        from stable_baselines3.common import noise

        n = self.action_space.shape[0]
        return getattr(noise, _named(NOISE_TYPES, "noise_type", kind))(mean=np.zeros(n), sigma=float(std) * np.ones(n))

    @cached_property
    def _probe(self) -> gym.Env:
        return self.make_env()

    @property
    def observation_space(self) -> gym.Space:
        return self._probe.observation_space

    @property
    def action_space(self) -> gym.Space:
        return self._probe.action_space

    def capability(self, name: str) -> Any:
        """A task capability the algorithm declared in ``requires`` (e.g. ``linear_model``)."""
        return self.task.capability(name)

    # -- progress and curve points ----------------------------------------------------------
    def report(self, steps: int, policy: Policy | Callable[[], Policy] | None = None) -> None:
        """Training reached ``steps``; give the current policy (or a factory) for due curve points."""
        self.on_progress(steps)
        if policy is None or not self._pending or steps < self._pending[0]:
            return
        while self._pending and steps >= self._pending[0]:
            self._pending.pop(0)
        self.on_curve_point(steps, policy() if callable(policy) and not isinstance(policy, Policy) else policy)

    def sb3_callback(self):
        """A stable-baselines3 callback that reports progress and curve points to the suite, and saves checkpoints."""
        from stable_baselines3.common.callbacks import BaseCallback

        ctx = self

        class SuiteCallback(BaseCallback):
            def _on_step(self) -> bool:
                ctx.report(self.num_timesteps, lambda: ctx.policy_from_sb3(self.model))
                return True

        return SuiteCallback()

    # -- resumable training (benchsuite.checkpoints) -----------------------------------------------
    def checkpoint_due(self) -> bool:
        """Whether a plugin that can save its training state should do so now (`save_checkpoint`)."""
        return self.checkpoints is not None and self.checkpoints.due()

    def save_checkpoint(self, steps: int, *, tensors: dict | None = None, arrays: dict | None = None,
                        meta: dict | None = None) -> None:
        """Save the training state at ``steps``: torch state dicts and tensors, numpy arrays, JSON-able
        values. A rerun of a cell killed later gets them back as ``resumed``."""
        if self.checkpoints is not None:
            self.checkpoints.save(steps, tensors=tensors, arrays=arrays, meta=meta)

    def train_sb3(self, algorithm_class, policy: str = "MlpPolicy") -> SB3Policy:
        """The whole train() of a stable-baselines3 plugin: the hyper-parameters (``n_envs`` and
        ``normalize`` are ours, the rest the algorithm's keyword arguments), ``steps`` of learning
        with progress and curve points reported, the trained model as a suite policy. Resumable:
        with checkpoints on, the model's state is saved between rollouts and restored on a rerun."""
        from .sb3_state import restore, state

        hp = self.sb3_hyperparameters()
        env = self.make_vec_env(hp.pop("n_envs", 1), normalize=hp.pop("normalize", False), gamma=hp.get("gamma", 0.99))
        model = self.sb3_quiet(algorithm_class(policy, env, seed=self.seed, device="cpu", verbose=0, **hp))
        done = restore(model, self.resumed) if self.resumed else 0
        if done < self.steps:
            model.learn(self.steps - done, callback=[self.sb3_callback(), self._sb3_saver(state)],
                        reset_num_timesteps=not done)
        return self.policy_from_sb3(model)

    def _sb3_saver(self, state: Callable):
        from stable_baselines3.common.callbacks import BaseCallback

        ctx = self

        class Saver(BaseCallback):
            def _on_rollout_start(self) -> None:  # the last rollout's updates are done: a consistent state
                if ctx.checkpoint_due():
                    ctx.save_checkpoint(self.model.num_timesteps, **state(self.model))

            def _on_step(self) -> bool:
                return True

        return Saver()

    @staticmethod
    def sb3_quiet(model):
        """``model`` with a logger that writes nowhere (SB3 otherwise makes a folder in /tmp per learn)."""
        from stable_baselines3.common.logger import Logger

        model.set_logger(Logger(folder=None, output_formats=[]))
        return model

    def policy_from_sb3(self, model) -> SB3Policy:
        return SB3Policy(model, deterministic=self.algorithm.deterministic_eval)
