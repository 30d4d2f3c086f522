"""Speed of obstacle-course-walker-v1 (`make bench TASK=obstacle-course-walker-v1`):
the v0 task's pairs (test_obstacle_course_walker_v0.py) with the thesis's obstacle observation."""

from speed import course_pairs

test_step, test_ppo_training = course_pairs("obstacle-course-walker-v1", "Walker2d-v5")
