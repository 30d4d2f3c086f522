"""Speed of drone-mapping-multi-v0 (`make bench TASK=drone-mapping-multi-v0`): three drones, one shared belief.

Pairs (``[bare]`` / ``[suite]``): stepping the team env as training sees it against the raw team env,
and ppo-shared through the suite against the same SB3 PPO over the same agents-as-envs adapter on
raw team envs (target: >= 0.95x the rate; steps are team steps). See `speed.py`.
"""

import pytest
from speed import bench_step, bench_training, raw_env

TASK = "drone-mapping-multi-v0"


@pytest.mark.parametrize("variant", ["bare", "suite"])
def test_step(benchmark, variant):
    bench_step(benchmark, TASK, variant, lambda: raw_env(TASK), steps=500)


@pytest.mark.parametrize("variant", ["bare", "suite"])
def test_ppo_shared_training(benchmark, variant):
    from benchsuite_ppo_shared import agents_as_envs

    bench_training(benchmark, TASK, "ppo-shared", variant, lambda: raw_env(TASK), 1024, bare_venv=agents_as_envs,
                   sb3_class="stable_baselines3:PPO")
