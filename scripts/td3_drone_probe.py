"""Diagnostic (not a benchmark run): train SB3 TD3 on the continuous drone task with 002's settings,
with or without the normal action noise of SB3's TD3 page, and print what the greedy policy does on
50 maps: final map error, how many distinct actions it takes, the fraction of saturated components.

    OMP_NUM_THREADS=1 .venv/bin/python scripts/td3_drone_probe.py noise 40000
"""

import sys

import gymnasium as gym
import numpy as np
import torch
from stable_baselines3 import TD3
from stable_baselines3.common.noise import NormalActionNoise

from benchsuite_tasks.drone.env import make


class RandomMaps(gym.Wrapper):
    def reset(self, **kwargs):
        self.env.set_context({"map": int(self.np_random.integers(1, 10**6))})
        return self.env.reset(**kwargs)


def main(noise: str, steps: str) -> None:
    torch.set_num_threads(1)
    kwargs = dict(learning_rate=5e-4, buffer_size=10000, learning_starts=10000, batch_size=128, tau=0.01)
    if noise == "noise":
        kwargs["action_noise"] = NormalActionNoise(np.zeros(2), 0.1 * np.ones(2))
    model = TD3("MlpPolicy", RandomMaps(make(interface="continuous")), seed=0, device="cpu", **kwargs)
    model.learn(int(steps))
    errors, actions = [], []
    for i in range(50):
        env = make({"map": 2 * 10**6 + i}, interface="continuous")
        obs, info = env.reset(seed=i)
        for _ in range(20):
            action, _ = model.predict(obs, deterministic=True)
            actions.append(action)
            obs, _, _, _, info = env.step(action)
        errors.append(info["map_error"])
    actions = np.array(actions)
    print(f"{noise} {steps}: final map error {np.mean(errors):.2f}, "
          f"{len(np.unique(actions.round(2), axis=0))} distinct action(s), "
          f"{(np.abs(actions) > 0.99).mean():.0%} of components saturated")


if __name__ == "__main__":
    main(*sys.argv[1:3])
