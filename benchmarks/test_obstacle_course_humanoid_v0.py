"""Speed of the obstacle courses against their plain bodies (`make bench TASK=obstacle-course-humanoid-v0`).

Each pair's ratio (suite / bare) is the course's overhead: 11 obstacle geoms in the world, the
reward, the obstacle observation, and a new course written in place before every reset. Target:
at least 0.9x the plain body's step rate (a ratio <= 1/0.9). Both bodies run from the same
initial states with the same random actions, so they meet the same contacts until the suite's
body reaches its first obstacle, 2 m ahead.
"""

import gymnasium
import numpy as np
import pytest

from benchsuite import plugins
from benchsuite.contexts import context_sets

STEPS = 300
BODIES = {"obstacle-course-humanoid-v0": "Humanoid-v5", "obstacle-course-walker-v0": "Walker2d-v5"}


@pytest.fixture(scope="module", params=sorted(BODIES))
def pair(request):
    task = plugins.get_task(request.param)
    protocol = task.protocol("randomized")
    courses = context_sets(task, protocol).train
    suite = task.make_env(courses[0], protocol=protocol, split="train")
    return request.param, {"bare": gymnasium.make(BODIES[request.param]), "suite": suite}, courses


@pytest.mark.parametrize("variant", ["bare", "suite"])
def test_step_with_a_new_course_every_reset(benchmark, pair, variant):
    task, envs, courses = pair
    env = envs[variant]
    rng = np.random.default_rng(0)
    actions = rng.uniform(-0.4, 0.4, (STEPS, *env.action_space.shape))
    index = iter(range(10**9))

    def episode():
        i = next(index)
        if variant == "suite":
            env.unwrapped.set_context(courses[i % len(courses)])
        env.reset(seed=i % 30)
        for a in actions:
            env.step(a)

    benchmark.group = f"{task}-step-x{STEPS}"
    benchmark.pedantic(episode, rounds=30, warmup_rounds=1)
