"""Speed of cheetah-v0 against plain HalfCheetah-v5 (`make bench TASK=cheetah-v0`).

Pairs report ratios (suite / bare): stepping (target <= 1/0.95, i.e. at least 0.95x the step rate)
and resetting into a new context (target: a plain reset plus microseconds).
"""

import gymnasium
import numpy as np
import pytest

from benchsuite import plugins
from benchsuite.contexts import context_sets

STEPS = 1000


@pytest.fixture(scope="module")
def envs():
    task = plugins.get_task("cheetah-v0")
    protocol = task.protocol("train-to-test")
    contexts = context_sets(task, protocol).train
    return {"bare": gymnasium.make("HalfCheetah-v5"),
            "suite": task.make_env(contexts[0], protocol=protocol, split="train")}, contexts


@pytest.mark.parametrize("variant", ["bare", "suite"])
@pytest.mark.parametrize("physics", ["nominal", "randomized"])
def test_step(benchmark, envs, variant, physics):
    """``nominal``: the same physics, so the ratio is the suite's overhead. ``randomized``: each
    round in the next training context, so the ratio also holds the contexts' own physics cost
    (e.g. more contacts under gravity -30)."""
    by_variant, contexts = envs
    env = by_variant[variant]
    index = iter(range(10**9))
    action = np.zeros(6)

    def steps():
        if variant == "suite":
            env.unwrapped.set_context(contexts[next(index) % len(contexts)] if physics == "randomized" else {})
        env.reset(seed=0)
        for _ in range(STEPS):
            env.step(action)

    benchmark.group = f"cheetah-step-x1000-{physics}"
    benchmark.pedantic(steps, rounds=15, warmup_rounds=1)


@pytest.mark.parametrize("variant", ["bare", "suite"])
def test_reset_into_a_new_context(benchmark, envs, variant):
    by_variant, contexts = envs
    env = by_variant[variant]
    index = iter(range(10**9))

    def reset():
        if variant == "suite":
            env.unwrapped.set_context(contexts[next(index) % len(contexts)])
        env.reset()

    benchmark.group = "cheetah-reset"
    benchmark(reset)
