"""Speed of drone-mapping-multi-v0 (`make bench TASK=drone-mapping-multi-v0`): three drones, one shared belief.

Pairs (``[bare]`` / ``[suite]``, `speed.pair`): stepping the team env as training sees it against the
raw team env, and ppo-shared through the suite against the same SB3 PPO over the same agents-as-envs
adapter on raw team envs (target: >= 0.95x the rate; steps are team steps).
"""

from benchsuite_ppo_shared.shared import agents_as_envs
from speed import pair, raw_env

TASK = "drone-mapping-multi-v0"
test_step, test_ppo_shared_training = pair(TASK, "ppo-shared", lambda: raw_env(TASK), 1024, step_steps=500,
                                           bare_venv=agents_as_envs, sb3_class="stable_baselines3:PPO")
