"""Speed of noisy-cartpole-v1 (`make bench TASK=noisy-cartpole-v1`): v0 with gymnasium's failure termination.

Pairs (``[bare]`` / ``[suite]``, `speed.pair`): stepping the env as training sees it against the raw
env, and SAC through the suite against plain stable-baselines3 (target: >= 0.95x the rate).
"""

from speed import pair, raw_env

test_step, test_sac_training = pair("noisy-cartpole-v1", "sac", lambda: raw_env("noisy-cartpole-v1", "noisy"), 600,
                                    protocol="noisy", train_rounds=5)
