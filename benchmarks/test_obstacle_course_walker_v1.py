"""Speed of obstacle-course-walker-v1 against plain Walker2d-v5 (`make bench TASK=obstacle-course-walker-v1`): the
v0 task's pairs (test_obstacle_course_walker_v0.py) with the thesis's obstacle observation."""

import gymnasium
from speed import pair

test_step, test_ppo_training = pair("obstacle-course-walker-v1", "ppo", lambda: gymnasium.make("Walker2d-v5"), 20480,
                                    protocol="randomized", step_steps=300, step_rounds=30, train_rounds=2)
