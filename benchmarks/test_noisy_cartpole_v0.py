"""Speed of noisy-cartpole-v0 and of the suite's harness around it (`make bench TASK=noisy-cartpole-v0`).

Pairs (``[bare]`` / ``[suite]``) report ratios: the evaluation loop against a bare rollout loop
(target: the harness costs <= 5%), training through the suite against plain stable-baselines3
(target: >= 0.95x the fps). No timed asserts: the figures are reported, not enforced.
"""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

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


def test_step(benchmark, task):
    env = task.make_env(protocol=task.protocol("noisy"))
    env.reset(seed=0)
    action = np.zeros(1, np.float32)

    def steps():
        for _ in range(1000):
            env.step(action)
        env.reset()

    benchmark.group = "cartpole-step-x1000"
    benchmark(steps)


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
def test_sac_training(benchmark, task, variant):
    from stable_baselines3 import SAC
    from stable_baselines3.common.monitor import Monitor
    from stable_baselines3.common.vec_env import DummyVecEnv

    from benchsuite.training import TrainContext

    protocol = task.protocol("noisy")
    ctx = TrainContext(task=task, protocol=protocol, algorithm=plugins.get_algorithm("sac"),
                       budget=task.budget("smoke"), seed=0, steps=TRAIN_STEPS, contexts=context_sets(task, protocol).train)
    kwargs = dict(policy_kwargs={"net_arch": [64, 64]}, seed=0, device="cpu", verbose=0, learning_starts=100)

    def train():
        if variant == "bare":
            model = SAC("MlpPolicy", DummyVecEnv([lambda: Monitor(task.make_env(protocol=protocol))]), **kwargs)
            model.learn(TRAIN_STEPS)
        else:
            model = SAC("MlpPolicy", ctx.make_vec_env(), **kwargs)
            model.learn(TRAIN_STEPS, callback=ctx.sb3_callback())

    benchmark.group = "sac-training"
    benchmark.pedantic(train, rounds=5, warmup_rounds=1)


def test_list_startup(benchmark):
    command = [str(Path(sys.executable).parent / "benchsuite"), "list"]
    benchmark.group = "cli-list-startup"
    benchmark.pedantic(lambda: subprocess.run(command, check=True, capture_output=True), rounds=5, warmup_rounds=1)
