"""Speed of obstacle-course-walker-v0 (`make bench TASK=obstacle-course-walker-v0`):
the humanoid course's pairs (see test_obstacle_course_humanoid_v0.py) for the Walker2d body."""

from speed import course_pairs

test_step, test_ppo_training = course_pairs("obstacle-course-walker-v0", "Walker2d-v5")
