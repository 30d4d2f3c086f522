"""Speed of obstacle-course-humanoid-v0 against plain Humanoid-v5 (`make bench TASK=obstacle-course-humanoid-v0`).

Pairs (``[bare]`` / ``[suite]``): stepping, where the suite's body carries the course's overhead (11
obstacle geoms in the world, the reward, the obstacle observation, a new course written in place
before every reset; target: at least 0.9x the plain body's step rate), and PPO with 001's table
through the suite against plain stable-baselines3 on Humanoid-v5 (target: >= 0.95x the rate; one
rollout of 10 envs x 2048 steps). Both bodies take the same random actions, so they meet the same
contacts until the suite's body reaches its first obstacle, 2 m ahead. See `speed.py`.
"""

import gymnasium
import pytest
from speed import bench_step, bench_training

TASK, BODY = "obstacle-course-humanoid-v0", "Humanoid-v5"


@pytest.mark.parametrize("variant", ["bare", "suite"])
def test_step_with_a_new_course_every_reset(benchmark, variant):
    bench_step(benchmark, TASK, variant, lambda: gymnasium.make(BODY), steps=300, protocol="randomized", rounds=30)


@pytest.mark.parametrize("variant", ["bare", "suite"])
def test_ppo_training(benchmark, variant):
    bench_training(benchmark, TASK, "ppo", variant, lambda: gymnasium.make(BODY), 20480, protocol="randomized",
                   rounds=2)
