"""Speed of noisy-cartpole-v1 (`make bench TASK=noisy-cartpole-v1`): v0 with gymnasium's failure termination.

Pairs (``[bare]`` / ``[suite]``): stepping the env as training sees it against the raw env, and SAC
through the suite against plain stable-baselines3 (target: >= 0.95x the rate). See `speed.py`.
"""

import pytest
from speed import bench_step, bench_training, raw_env

TASK = "noisy-cartpole-v1"


@pytest.mark.parametrize("variant", ["bare", "suite"])
def test_step(benchmark, variant):
    bench_step(benchmark, TASK, variant, lambda: raw_env(TASK, "noisy"), protocol="noisy")


@pytest.mark.parametrize("variant", ["bare", "suite"])
def test_sac_training(benchmark, variant):
    bench_training(benchmark, TASK, "sac", variant, lambda: raw_env(TASK, "noisy"), 600, protocol="noisy", rounds=5)
