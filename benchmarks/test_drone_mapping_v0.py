"""Speed of drone-mapping-v0 (`make bench TASK=drone-mapping-v0`): the batched VectorEnv against
the single env, per environment step.

Each round runs 64 whole episodes (64 x 20 = 1280 environment steps): one after another in the
single env (``bare``), or side by side in the vector env (``suite``). Targets: ratio <= 0.1 (the
vector env >= 10x faster per environment step) and >= 100k environment steps per second in
total, i.e. a ``suite`` round under 12.8 ms; the 1024-env group shows the throughput at scale.
The `speed.py` pairs: stepping the env as training sees it against the raw env, and PPO (002's SB3
defaults) through the suite against plain stable-baselines3 (target: >= 0.95x the rate).
"""

import numpy as np
import pytest
from benchsuite_tasks.drone.env import EPISODE_STEPS, DroneMappingEnv, DroneMappingVectorEnv
from speed import pair, raw_env

TASK = "drone-mapping-v0"

MAPS = list(range(1000))


def _actions(n: int, interface: str) -> np.ndarray:
    rng = np.random.default_rng(0)
    if interface == "discrete":
        return rng.integers(49, size=(EPISODE_STEPS, n))
    return rng.uniform(-1, 1, size=(EPISODE_STEPS, n, 2)).astype(np.float32)


@pytest.mark.parametrize("variant", ["bare", "suite"])
@pytest.mark.parametrize("interface", ["discrete", "continuous"])
def test_64_episodes(benchmark, variant, interface):
    n, actions = 64, _actions(64, interface)
    if variant == "bare":
        env = DroneMappingEnv({"map": 0}, interface=interface)

        def episodes():
            for i in range(n):
                env.set_context({"map": MAPS[i]})
                env.reset(seed=i)
                for t in range(EPISODE_STEPS):
                    env.step(actions[t, i])
    else:
        env = DroneMappingVectorEnv(n, maps=MAPS, interface=interface)

        def episodes():
            env.reset(seed=0)
            for t in range(EPISODE_STEPS):
                env.step(actions[t])

    benchmark.group = f"drone-64-episodes-{interface}"
    benchmark.pedantic(episodes, rounds=20, warmup_rounds=1)


def test_1024_envs_throughput(benchmark):
    env, actions = DroneMappingVectorEnv(1024, maps=MAPS), _actions(1024, "discrete")

    def episodes():
        env.reset(seed=0)
        for t in range(EPISODE_STEPS):
            env.step(actions[t])

    benchmark.group = "drone-1024-envs (20480 steps per round)"
    benchmark.pedantic(episodes, rounds=10, warmup_rounds=1)



test_step, test_ppo_training = pair(TASK, "ppo", lambda: raw_env(TASK), 4096)
