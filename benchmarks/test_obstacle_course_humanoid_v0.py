"""Speed of obstacle-course-humanoid-v0 (`make bench TASK=obstacle-course-humanoid-v0`).

Pairs (``[bare]`` / ``[suite]``, `speed.pair`):
- stepping, against plain Humanoid-v5: what the course costs over the body it builds on (11 obstacle
  geoms in the world, the reward, the obstacle observation, a new course written in place before every
  reset) and its fall test. The course lets the torso sink to 0.7 m, to pass under bars, where
  Humanoid-v5 ends an episode at 1.0 m; so a falling body takes more steps, in contact with the floor,
  before its episode ends. Both bodies take the same random actions.
- PPO with 001's table (one rollout of 10 envs x 2048 steps) through the suite, against plain
  stable-baselines3 on the task's own env (the same course and physics, none of the suite's
  wrappers): the suite's own cost (target: >= 0.95x the rate).
"""

from speed import course_pairs

test_step, test_ppo_training = course_pairs("obstacle-course-humanoid-v0", "Humanoid-v5")
