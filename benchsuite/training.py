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
from .policies import Policy
from .specs import AlgorithmSpec, Budget, Protocol, TaskSpec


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
