"""Speed of maze-course-v0 (`make bench TASK=maze-course-v0`): PointMaze in a new layout per context.

Pairs (``[bare]`` / ``[suite]``): stepping the env as training sees it (a new layout at each reset)
against the raw env in one layout, and PPO through the suite against plain stable-baselines3 (target:
>= 0.95x the rate). See `speed.py`.
"""

import pytest
from speed import bench_step, bench_training, raw_env

TASK = "maze-course-v0"


@pytest.mark.parametrize("variant", ["bare", "suite"])
def test_step(benchmark, variant):
    bench_step(benchmark, TASK, variant, lambda: raw_env(TASK, "randomized"), protocol="randomized")


@pytest.mark.parametrize("variant", ["bare", "suite"])
def test_ppo_training(benchmark, variant):
    bench_training(benchmark, TASK, "ppo", variant, lambda: raw_env(TASK, "randomized"), 4096, protocol="randomized")
