"""Generic wrappers every task gets from the core: observation regimes and non-stationary contexts.

A task's env only has to expose ``set_context(dict)`` and its current ``context`` (a dict of
floats); the core turns that into the three observation regimes and the non-stationary option:

* ``proprioceptive``: the env's own observation.
* ``privileged``: the normalized context appended to the observation, in training and evaluation
  (an oracle row on the leaderboard).
* ``privileged-training``: training envs carry the normalized context in ``info["privileged"]``;
  evaluation envs are plain (the runner builds them with the ``proprioceptive`` regime).

A task may add its own observation regimes (``TaskSpec.observations``): env options applied in
training and evaluation alike, such as the obstacle course's ``no-obstacle-obs``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Literal

import gymnasium as gym
import numpy as np

from .contexts import draw, normalize
from .references import load_object

if TYPE_CHECKING:
    from .specs import ContextSpace, Protocol, TaskSpec


def evaluation_regime(regime: str) -> str:
    """What the runner shows a policy at evaluation: privileged information only to oracles."""
    return "proprioceptive" if regime == "privileged-training" else regime


class PrivilegedObservation(gym.ObservationWrapper):
    """obs -> [obs, normalized context]."""

    def __init__(self, env: gym.Env, space: ContextSpace):
        super().__init__(env)
        self.space = space
        base = env.observation_space
        n = len(space.randomized)
        self.observation_space = gym.spaces.Box(np.concatenate([base.low, np.full(n, -np.inf)]),
                                                np.concatenate([base.high, np.full(n, np.inf)]), dtype=base.dtype)

    def observation(self, obs):
        extra = normalize(self.space, self.env.unwrapped.context)
        return np.concatenate([obs, extra]).astype(self.observation_space.dtype)


class PrivilegedInfo(gym.Wrapper):
    """info["privileged"] = normalized context, at reset and every step."""

    def __init__(self, env: gym.Env, space: ContextSpace):
        super().__init__(env)
        self.space = space

    def _info(self, info: dict) -> dict:
        return {**info, "privileged": normalize(self.space, self.env.unwrapped.context)}

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        return obs, self._info(info)

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        return obs, reward, terminated, truncated, self._info(info)


class NonStationary(gym.Wrapper):
    """Re-draw the context from ``distribution`` every ``period`` steps within an episode (seeded by reset)."""

    def __init__(self, env: gym.Env, space: ContextSpace, distribution: str, period: int):
        super().__init__(env)
        self.space, self.distribution, self.period = space, distribution, period
        self._rng, self._t = np.random.default_rng(0), 0

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self._rng = np.random.default_rng([seed, self.period])
        self._t = 0
        return self.env.reset(seed=seed, options=options)

    def step(self, action):
        self._t += 1
        if self._t % self.period == 0:
            self.env.unwrapped.set_context(draw(self.space, self.distribution, 1, self._rng)[0])
        return self.env.step(action)


def make(task: TaskSpec, context: Mapping[str, float] | None = None, *, protocol: Protocol | None = None,
         interface: str = "direct", regime: str = "proprioceptive", split: Literal["train", "eval"] = "train", **kwargs):
    """`TaskSpec.make_env`: the task's env in ``context`` (default its nominal one), with the protocol's and
    the regime's options, the non-stationary drift of ``split``'s distribution, and the regime's wrappers."""
    options = {**(protocol.env_kwargs if protocol else {}), **task.observations.get(regime, {}), **kwargs}
    env = load_object(task.entry_point)(dict(context or task.context_space.default()), interface=interface, **options)
    if protocol and protocol.nonstationary_period:
        distribution = protocol.train if split == "train" else protocol.eval
        env = NonStationary(env, task.context_space, distribution, protocol.nonstationary_period)
    if regime == "privileged" and task.privileged == "observation":
        env = PrivilegedObservation(env, task.context_space)
    elif regime == "privileged-training" and split == "train":
        env = PrivilegedInfo(env, task.context_space)
    return env
