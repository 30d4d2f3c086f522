"""Speed of cheetah-v0 against plain HalfCheetah-v5 (`make bench TASK=cheetah-v0`).

Pairs report ratios (suite / bare): stepping (target <= 1/0.95, i.e. at least 0.95x the step rate),
resetting into a new context (target: a plain reset plus microseconds), and PPO's training with the
default table through the suite against plain stable-baselines3 on HalfCheetah-v5 (target: >= 0.95x
the rate, and >= 5,000 env steps/s on a quiet core).
"""

import gymnasium
import numpy as np
import pytest

from speed import bench_training, note

from benchsuite import plugins
from benchsuite.contexts import context_sets

STEPS = 1000


@pytest.fixture(scope="module")
def envs():
    task = plugins.get_task("cheetah-v0")
    protocol = task.protocol("train-to-test")
    contexts = context_sets(task, protocol).train
    bare = gymnasium.make("HalfCheetah-v5")
    model = bare.unwrapped.model
    nominal = (model.opt.gravity.copy(), model.geom_friction.copy(), model.jnt_stiffness.copy())
    return {"bare": bare, "suite": task.make_env(contexts[0], protocol=protocol, split="train")}, contexts, nominal


def write_by_hand(model, nominal, context):
    """The bare env in a context: the three fields written directly, without the suite's code."""
    gravity, friction, stiffness = nominal
    model.opt.gravity[:], model.geom_friction[:], model.jnt_stiffness[:] = gravity, friction, stiffness
    if context is None:
        return
    model.opt.gravity[2] = context["gravity"]
    model.geom_friction[:, 0] = context["friction"]
    model.jnt_stiffness[model.actuator_trnid[:, 0]] = context["stiffness"]


@pytest.mark.parametrize("variant", ["bare", "suite"])
@pytest.mark.parametrize("physics", ["nominal", "randomized"])
def test_step(benchmark, envs, variant, physics):
    """Both variants step the same physics, so each pair's ratio is the suite's overhead:
    ``nominal`` the XML's model; ``randomized`` each round in the next training context, written
    into the bare env by hand and into the suite's by ``set_context``. (Randomized contexts cost
    MuJoCo itself more — about 4x the contacts under gravity -20 — which the two groups' bare
    rows show.)"""
    by_variant, contexts, nominal = envs
    env = by_variant[variant]
    index = iter(range(10**9))
    action = np.zeros(6)

    def steps():
        context = contexts[next(index) % len(contexts)] if physics == "randomized" else None
        if variant == "suite":
            env.unwrapped.set_context(context or {})
        else:
            write_by_hand(env.unwrapped.model, nominal, context)
        env.reset(seed=0)
        for _ in range(STEPS):
            env.step(action)

    benchmark.group = f"cheetah-step-x1000-{physics}"
    if physics == "nominal":  # the raw step rate training is measured against
        note(benchmark, "cheetah-v0", "step", STEPS)
    benchmark.pedantic(steps, rounds=30, warmup_rounds=1)


@pytest.mark.parametrize("variant", ["bare", "suite"])
def test_reset_into_a_new_context(benchmark, envs, variant):
    by_variant, contexts, _ = envs
    env = by_variant[variant]
    index = iter(range(10**9))

    def reset():
        if variant == "suite":
            env.unwrapped.set_context(contexts[next(index) % len(contexts)])
        env.reset()

    benchmark.group = "cheetah-reset"
    benchmark(reset)


@pytest.mark.parametrize("variant", ["bare", "suite"])
def test_ppo_training(benchmark, variant):
    """Two rollouts of the default table (16 envs x 256 steps each), in the nominal model (`normal`): both
    variants step the same physics (randomized contexts cost MuJoCo more, as the step pairs show)."""
    bench_training(benchmark, "cheetah-v0", "ppo", variant, lambda: gymnasium.make("HalfCheetah-v5"), steps=8192,
                   protocol="normal", rounds=8)
