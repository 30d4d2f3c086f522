"""Speed of obstacle-course-humanoid-v1 against plain Humanoid-v5 (`make bench TASK=obstacle-course-humanoid-v1`): the
v0 task's pairs (test_obstacle_course_humanoid_v0.py) with the thesis's obstacle observation."""

import gymnasium
from speed import pair

test_step, test_ppo_training = pair("obstacle-course-humanoid-v1", "ppo", lambda: gymnasium.make("Humanoid-v5"), 20480,
                                    protocol="randomized", step_steps=300, step_rounds=30, train_rounds=2)
