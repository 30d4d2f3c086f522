"""What every task's benchmark file measures, in pairs (``[bare]`` / ``[suite]``) whose ratio is the suite's cost:

- `step`: the task's env as training sees it (contexts resampled at each reset, the protocol's
  wrappers) against the base env it builds on (a gymnasium body, or the task's own raw env);
- `training`: the algorithm's ``train`` through a `TrainContext` against the same stable-baselines3
  call on the base env, with the same resolved hyper-parameters (target: >= 0.95x the rate).

Each benchmark notes its env steps in ``extra_info``, so `conftest.py` prints env steps/s and the
training rate as a fraction of the raw env step rate. No timed asserts: figures are reported. In the
test suite (benchmarks disabled) each runs once, as a smoke test, with short rollouts (`SMOKE`).
"""

from __future__ import annotations

from collections.abc import Callable

import gymnasium
import numpy as np

from benchsuite import plugins
from benchsuite.contexts import context_sets
from benchsuite.hyperparams import accepted, hyperparameters
from benchsuite.specs import load_object
from benchsuite.training import TrainContext


def note(benchmark, task_id: str, kind: str, steps: int) -> None:
    """What `conftest.py` needs to print rates: the task, the kind (``step`` or ``training``), env steps a round."""
    benchmark.extra_info.update(task=task_id, kind=kind, env_steps=steps)


def raw_env(task_id: str, protocol: str | None = None) -> gymnasium.Env:
    """The task's own env in its first training context, without any of the suite's wrappers."""
    task = plugins.get_task(task_id)
    chosen = task.protocol(protocol or task.protocols[0].name)
    context = context_sets(task, chosen).train[0]
    return load_object(task.entry_point)(dict(context), interface=task.interfaces[0], **chosen.env_kwargs)


SMOKE = {"n_steps": 16, "batch_size": 16, "learning_starts": 32}  # caps, when a benchmark only runs once


def train_context(task_id: str, algorithm: str, steps: int, protocol: str | None = None,
                  smoke: bool = False) -> TrainContext:
    """The context the runner would give ``algorithm``'s train on the task, without learning-curve points
    (``smoke``: the hyper-parameters capped by `SMOKE`)."""
    task, spec = plugins.get_task(task_id), plugins.get_algorithm(algorithm)
    chosen = task.protocol(protocol or task.protocols[0].name)
    hp = hyperparameters(spec, task_id)
    if smoke:  # the caps the algorithm takes (ppo-shared names no class: SB3 PPO's)
        names = accepted(spec) or {"n_steps", "batch_size"}
        hp.update({k: min(hp.get(k, cap), cap) for k, cap in SMOKE.items() if k in names})
    return TrainContext(task=task, protocol=chosen, algorithm=spec, budget=task.budget("smoke"), seed=0, steps=steps,
                        contexts=context_sets(task, chosen).train, hyperparameters=hp)


def bench_step(benchmark, task_id: str, variant: str, bare: Callable[[], gymnasium.Env], steps: int = 1000,
               protocol: str | None = None, rounds: int = 10) -> None:
    """``steps`` random actions (the same in both variants), resetting where an episode ends."""
    env = bare() if variant == "bare" else train_context(task_id, "random", 0, protocol).make_env()
    rng = np.random.default_rng(0)
    space = env.action_space
    actions = [space.sample() for _ in range(steps)] if not isinstance(space, gymnasium.spaces.Box) else \
        rng.uniform(np.maximum(space.low, -1), np.minimum(space.high, 1), (steps, *space.shape)).astype(space.dtype)
    space.seed(0)

    def run():
        env.reset(seed=0)
        for action in actions:
            _, _, terminated, truncated, _ = env.step(action)
            if terminated or truncated:
                env.reset()

    note(benchmark, task_id, "step", steps)
    benchmark.group = f"{task_id}-step"
    benchmark.pedantic(run, rounds=rounds, warmup_rounds=1)


def bench_training(benchmark, task_id: str, algorithm: str, variant: str, bare: Callable[[], gymnasium.Env],
                   steps: int, protocol: str | None = None, rounds: int = 3,
                   bare_venv: Callable[[list], object] | None = None, sb3_class: str | None = None) -> None:
    """``steps`` of training: the plugin's own ``train`` through the suite, or its SB3 class (``accepts``,
    else ``sb3_class``) on the base env (``bare_venv`` builds the vector env from the bare envs where the
    plugin does it its own way)."""
    import torch

    torch.set_num_threads(1)  # one core, as every cell trains on (runner._worker)
    spec, smoke = plugins.get_algorithm(algorithm), benchmark.disabled
    steps = min(steps, 64) if smoke else steps

    def suite():
        load_object(spec.train)(train_context(task_id, algorithm, steps, protocol, smoke))

    def library():
        from stable_baselines3.common.monitor import Monitor
        from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

        from benchsuite import sb3

        hp = sb3.hyperparameters(train_context(task_id, algorithm, steps, protocol, smoke))
        n_envs, normalize = hp.pop("n_envs", 1), hp.pop("normalize", False)
        envs = [bare() for _ in range(n_envs)]
        venv = bare_venv(envs) if bare_venv else DummyVecEnv([lambda e=e: Monitor(e) for e in envs])
        venv = VecNormalize(venv, gamma=hp.get("gamma", 0.99)) if normalize else venv
        algorithm_class = load_object(sb3_class or spec.accepts)
        model = sb3.quiet(algorithm_class("MlpPolicy", venv, seed=0, device="cpu", verbose=0, **hp))
        model.learn(steps * getattr(venv, "k", 1))

    note(benchmark, task_id, "training", steps)
    benchmark.group = f"{task_id}-training-{algorithm}"
    benchmark.pedantic(library if variant == "bare" else suite, rounds=rounds, warmup_rounds=0)


def pair(task_id: str, algorithm: str, bare: Callable[[], gymnasium.Env], train_steps: int, *,
         protocol: str | None = None, step_steps: int = 1000, step_rounds: int = 10, train_rounds: int = 3,
         train_bare: Callable[[], gymnasium.Env] | None = None, **training):
    """A task file's two benchmark pairs, as test functions: `bench_step` and `bench_training` of
    ``algorithm`` (``training``: `bench_training`'s other options; ``train_bare``: the training pair's
    base env, where it is not ``bare``). Usage, in benchmarks/test_<task>.py:
    ``test_step, test_training = pair("my-task-v0", "ppo", lambda: gymnasium.make("Base-v5"), 4096)``."""
    import pytest

    variants = pytest.mark.parametrize("variant", ["bare", "suite"])

    @variants
    def test_step(benchmark, variant):
        bench_step(benchmark, task_id, variant, bare, steps=step_steps, protocol=protocol, rounds=step_rounds)

    @variants
    def test_training(benchmark, variant):
        bench_training(benchmark, task_id, algorithm, variant, train_bare or bare, train_steps, protocol=protocol,
                       rounds=train_rounds, **training)

    return test_step, test_training


def course_pairs(task_id: str, body: str):
    """An obstacle course's pairs: stepping against the gymnasium ``body`` it builds on, training against
    the task's own env on its randomized protocol."""
    return pair(task_id, "ppo", lambda: gymnasium.make(body), 20480, protocol="randomized", step_steps=300,
                step_rounds=30, train_rounds=2, train_bare=lambda: raw_env(task_id, "randomized"))
