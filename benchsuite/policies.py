"""What `Algorithm.train` returns: a batched policy the suite rolls out.

``reset(n)`` starts ``n`` parallel episodes; ``act(obs)`` maps a batch of observations (shape
``(n, *obs_shape)``) to a batch of actions. A policy that adapts online (RMA-style, a filter)
keeps its own per-episode history between the two.
"""

from __future__ import annotations

import sys

import numpy as np


class Policy:
    deterministic: bool = True

    def reset(self, n: int) -> None:
        """Start ``n`` new episodes (clear any per-episode history)."""

    def act(self, obs: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def attach(self, envs) -> None:
        """Oracles only: the envs of the next episodes, in the order of ``act``'s rows."""
        raise TypeError(f"{type(self).__name__} is not an oracle: it cannot be attached to environments")

    def artifact(self):
        """The policy as an `artifacts.Artifact` (arrays and JSON) to store with its run and evaluate again
        without training (`benchsuite rescore`); None: this policy is not stored."""
        return None


class LinearPolicy(Policy):
    """u = clip(-K obs): a fixed linear state-feedback controller."""

    def __init__(self, gain: np.ndarray, low: np.ndarray, high: np.ndarray):
        self.gain, self.low, self.high = np.atleast_2d(gain), low, high

    def act(self, obs: np.ndarray) -> np.ndarray:
        return np.clip(-obs @ self.gain.T, self.low, self.high)

    def artifact(self):
        from .artifacts import Artifact

        return Artifact({"gain": self.gain, "low": np.asarray(self.low), "high": np.asarray(self.high)}, {"kind": "linear"})


class RandomPolicy(Policy):
    """Uniform actions from the action space, seeded."""

    deterministic = False

    def __init__(self, action_space, seed: int):
        self.space = action_space
        self.space.seed(seed)

    def act(self, obs: np.ndarray) -> np.ndarray:
        return np.stack([self.space.sample() for _ in range(len(obs))])


def acts_as_stored(policy: Policy) -> bool:
    """Whether ``policy`` acts with nothing but what its artifact stores, so that the evaluator may act with
    the artifact instead: a LinearPolicy or a deterministic SB3Policy, those classes themselves (a
    subclass may act otherwise)."""
    sb3 = sys.modules.get("benchsuite.sb3")  # not imported: the policy is no SB3Policy
    return type(policy) is LinearPolicy or (sb3 is not None and type(policy) is sb3.SB3Policy
                                            and policy.deterministic is True)
