"""Speed of maze-course-v0 (`make bench TASK=maze-course-v0`): PointMaze in a new layout per context.

Pairs (``[bare]`` / ``[suite]``, `speed.pair`): stepping the env as training sees it (a new layout at
each reset) against the raw env in one layout, and PPO through the suite against plain
stable-baselines3 (target: >= 0.95x the rate).
"""

from speed import pair, raw_env

test_step, test_ppo_training = pair("maze-course-v0", "ppo", lambda: raw_env("maze-course-v0", "randomized"), 4096,
                                    protocol="randomized")
