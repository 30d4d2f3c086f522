"""Speed of obstacle-course-humanoid-v1 (`make bench TASK=obstacle-course-humanoid-v1`):
the v0 task's pairs (test_obstacle_course_humanoid_v0.py) with the thesis's obstacle observation."""

from speed import course_pairs

test_step, test_ppo_training = course_pairs("obstacle-course-humanoid-v1", "Humanoid-v5")
