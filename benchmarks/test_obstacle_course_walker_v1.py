"""Speed of obstacle-course-walker-v1 against plain Walker2d-v5 (`make bench TASK=obstacle-course-walker-v1`):
the humanoid course's pairs (see test_obstacle_course_humanoid_v1.py) for the Walker2d body."""

import gymnasium
from speed import pair

test_step, test_ppo_training = pair("obstacle-course-walker-v1", "ppo", lambda: gymnasium.make("Walker2d-v5"), 20480,
                                    protocol="randomized", step_steps=300, step_rounds=30, train_rounds=2)
