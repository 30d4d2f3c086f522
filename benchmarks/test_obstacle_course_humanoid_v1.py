"""Speed of obstacle-course-humanoid-v1 against plain Humanoid-v5 (`make bench TASK=obstacle-course-humanoid-v1`).

Pairs (``[bare]`` / ``[suite]``, `speed.pair`): stepping, where the suite's body carries the course's
overhead (11 obstacle geoms in the world, the reward, the obstacle observation, a new course written
in place before every reset; target: at least 0.9x the plain body's step rate), and PPO with 001's
table through the suite against plain stable-baselines3 on Humanoid-v5 (target: >= 0.95x the rate;
one rollout of 10 envs x 2048 steps). Both bodies take the same random actions, so they meet the
same contacts until the suite's body reaches its first obstacle, 2 m ahead.
"""

import gymnasium
from speed import pair

test_step, test_ppo_training = pair("obstacle-course-humanoid-v1", "ppo", lambda: gymnasium.make("Humanoid-v5"), 20480,
                                    protocol="randomized", step_steps=300, step_rounds=30, train_rounds=2)
