"""Runner-owned evaluation: roll a policy out on the protocol's held-out contexts.

Evaluation envs never carry privileged information, unless the algorithm's regime is
``privileged`` (an oracle, shown as such): then the context is in the observation or, for a task
whose ground truth is more than its context (``TaskSpec.privileged == "env"``), the policy is
attached to the evaluation envs.

All episodes of an evaluation run in lock-step, so a neural policy answers one batched call per
step. Episode seeds derive from (protocol seed, run seed, context, episode, and a private split's
secret): every algorithm with the same run seed meets the same initial states and the same
observation noise.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from . import splits
from .contexts import Context, episode_seed
from .envs import evaluation_regime
from .errors import PolicyError
from .isolation import RemotePolicy
from .policies import Policy
from .specs import Protocol, TaskSpec


@dataclass(frozen=True)
class Episode:
    context: int
    episode: int
    ret: float
    length: int
    trace: dict[str, list[float]] = field(default_factory=dict)  # the task's traces, step by step


def rollout(policy: Policy, envs: Sequence, seeds: Sequence[int],
            traces: Sequence[str] = ()) -> tuple[list[float], list[int], list[dict]]:
    """Run one episode in each env at once; returns (returns, lengths, traces). ``traces`` names
    ``reward`` or info keys to record at every step (info keys also at reset). Plain lists: this is
    the hot loop."""
    n = len(envs)
    started = [env.reset(seed=int(s)) for env, s in zip(envs, seeds)]
    obs = np.stack([o for o, _ in started])
    recorded = [{k: [] if k == "reward" else [float(info[k])] for k in traces} for _, info in started]
    policy.reset(n)
    returns, lengths, active = [0.0] * n, [0] * n, list(range(n))
    shape = (n, *envs[0].action_space.shape)
    while active:
        actions = _checked(policy.act(obs), shape, lengths[active[0]])
        still = []
        for i in active:
            obs[i], reward, terminated, truncated, info = envs[i].step(actions[i])
            returns[i] += float(reward)
            lengths[i] += 1
            for k in traces:
                recorded[i][k].append(float(reward if k == "reward" else info[k]))
            if not (terminated or truncated):
                still.append(i)
        active = still
    return returns, lengths, recorded


def _checked(actions, shape: tuple[int, ...], step: int) -> np.ndarray:
    """The policy's batch of actions, or a PolicyError naming what is wrong with it (the cell fails
    with that reason; a NaN never reaches an env or a record)."""
    actions = np.asarray(actions)
    if actions.shape != shape:
        raise PolicyError(f"policy returned actions of shape {actions.shape} at step {step}; the suite expects "
                          f"{shape} (one action per observation in the batch)")
    if actions.dtype.kind in "fc" and not np.isfinite(actions).all():
        raise PolicyError(f"policy returned non-finite actions (NaN or inf) at step {step}")
    return actions


def spread(n: int, k: int | None) -> list[int]:
    """``k`` of the indices 0..n-1, evenly spread: the middle of each of ``k`` equal slices (all of them when
    ``k`` is None or not below ``n``). A grid protocol lists its contexts grid point by grid point, so ``k``
    equal to its grid points takes one context from each."""
    if k is None or k >= n:
        return list(range(n))
    return [(2 * j + 1) * n // (2 * int(k)) for j in range(int(k))]


def attaches(task: TaskSpec, regime: str) -> bool:
    """Whether the evaluator hands its envs to the policy (`Policy.attach`): an oracle reading the ground truth."""
    return evaluation_regime(regime) == "privileged" and task.privileged == "env"


class Evaluator:
    """Holds the evaluation envs of one run (built once, reused at every curve point)."""

    def __init__(self, task: TaskSpec, protocol: Protocol, contexts: Sequence[Context], *,
                 interface: str, regime: str, seed: int, split: str = ""):
        self.task, self.protocol, self.contexts = task, protocol, contexts
        self.interface, self.regime, self.seed = interface, evaluation_regime(regime), seed
        self._secret = splits.words(split)  # () on the public split
        self._envs: list[list] = [[] for _ in contexts]

    def _envs_for(self, context: int, episodes: int) -> list:
        envs = self._envs[context]
        while len(envs) < episodes:
            envs.append(self.task.make_env(self.contexts[context], protocol=self.protocol, interface=self.interface,
                                           regime=self.regime, split="eval"))
        return envs[:episodes]

    def _attach(self, policy: Policy, envs: Sequence, contexts: Sequence[Context], seeds: Sequence[int]) -> None:
        """An oracle reading the ground truth (its row is marked as one) gets the envs, or, in the plugin's
        process, copies of them (`RemotePolicy.mirror`)."""
        if attaches(self.task, self.regime):
            policy.mirror(contexts, seeds) if isinstance(policy, RemotePolicy) else policy.attach(envs)

    def run(self, policy: Policy, episodes: int, contexts: int | None = None) -> list[Episode]:
        """``episodes`` episodes in each evaluation context, or in ``contexts`` of them (`spread`); a context
        keeps its episode seeds in either case."""
        chosen = spread(len(self.contexts), contexts)
        index = [(ci, ei) for ci in chosen for ei in range(episodes)]
        envs = [env for ci in chosen for env in self._envs_for(ci, episodes)]
        for (ci, _), env in zip(index, envs):  # envs are reused: undo a non-stationary protocol's drift
            env.unwrapped.set_context(self.contexts[ci])
        seeds = [self._episode_seed(ci, ei) for ci, ei in index]
        self._attach(policy, envs, [self.contexts[ci] for ci, _ in index], seeds)
        returns, lengths, traces = rollout(policy, envs, seeds, self.task.traces)
        return [Episode(ci, ei, float(r), int(n), t) for (ci, ei), r, n, t in zip(index, returns, lengths, traces)]

    def record_rollout(self, policy: Policy, path) -> None:
        """One episode in the first evaluation context (the first episode's seed), as a GIF at ``path``."""
        from . import media

        os.environ.setdefault("MUJOCO_GL", "egl")  # headless MuJoCo rendering (OSMesa does not render here)
        width, height = media.SIZE
        env = self.task.make_env(self.contexts[0], protocol=self.protocol, interface=self.interface,
                                 regime=self.regime, split="eval", render_mode="rgb_array", width=width, height=height)
        seed = self._episode_seed(0, 0)
        try:
            self._attach(policy, [env], self.contexts[:1], [seed])
            frames = media.render_episode(env, policy, seed)
        finally:
            env.close()
        media.write_gif(frames, path)

    def _episode_seed(self, context: int, episode: int) -> int:
        return episode_seed(self.protocol.context_seed, self.seed, context, episode, *self._secret)

    def close(self) -> None:
        for envs in self._envs:
            for env in envs:
                env.close()
