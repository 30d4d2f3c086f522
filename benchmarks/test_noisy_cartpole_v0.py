"""Speed of noisy-cartpole-v0 and of the suite's harness around it (`make bench TASK=noisy-cartpole-v0`).

Pairs (``[bare]`` / ``[suite]``) report ratios: the evaluation loop against a bare rollout loop
(target: the harness costs <= 5%), training through the suite against plain stable-baselines3
(target: >= 0.95x the fps), stepping the env as training sees it against the raw env. No timed
asserts: the figures are reported, not enforced.
"""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from speed import bench_step, bench_training, raw_env

from benchsuite import plugins
from benchsuite.contexts import context_sets
from benchsuite.evaluation import Evaluator

TASK = "noisy-cartpole-v0"
EPISODES = 10
TRAIN_STEPS = 600


@pytest.fixture(scope="module")
def task():
    return plugins.get_task(TASK)


@pytest.fixture(scope="module")
def lqr_policy(task):
    from benchsuite_baselines.controllers import lqr_gain

    from benchsuite import LinearPolicy

    model = task.capability("linear_model")()
    return LinearPolicy(lqr_gain(model, [1, 0, 0.5, 0], 1e-4), model["u_low"], model["u_high"])


@pytest.mark.parametrize("variant", ["bare", "suite"])
def test_step(benchmark, variant):
    bench_step(benchmark, TASK, variant, lambda: raw_env(TASK, "noisy"), protocol="noisy")


@pytest.mark.parametrize("variant", ["bare", "suite"])
def test_evaluation_loop(benchmark, task, lqr_policy, variant):
    protocol = task.protocol("noisy")
    sets = context_sets(task, protocol)
    evaluator = Evaluator(task, protocol, sets.eval, interface="direct", regime="proprioceptive", seed=0)
    envs = [task.make_env(protocol=protocol) for _ in range(EPISODES)]

    def bare():
        obs = np.stack([env.reset(seed=i)[0] for i, env in enumerate(envs)])
        for _ in range(200):
            actions = lqr_policy.act(obs)
            for i, env in enumerate(envs):
                obs[i] = env.step(actions[i])[0]

    benchmark.group = "evaluation-loop"
    benchmark.pedantic(bare if variant == "bare" else lambda: evaluator.run(lqr_policy, EPISODES),
                       rounds=20, warmup_rounds=2)


@pytest.mark.parametrize("variant", ["bare", "suite"])
def test_sac_training(benchmark, variant):
    bench_training(benchmark, TASK, "sac", variant, lambda: raw_env(TASK, "noisy"), TRAIN_STEPS, protocol="noisy",
                   rounds=5)


def test_list_startup(benchmark):
    command = [str(Path(sys.executable).parent / "benchsuite"), "list"]
    benchmark.group = "cli-list-startup"
    benchmark.pedantic(lambda: subprocess.run(command, check=True, capture_output=True), rounds=5, warmup_rounds=1)
