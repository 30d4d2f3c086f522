"""SB3's SAC against sbx's (its JAX sibling, same API) on noisy-cartpole-v1's `noisy` protocol: env steps
per second of `learn` (JIT compilation included) and the return over 10 episodes, the same table.

sbx is not a dependency of benchsuite: run this from a venv that has it beside benchsuite,

    python -m venv /tmp/sbx && /tmp/sbx/bin/pip install sbx-rl -e . -e plugins/sac
    OMP_NUM_THREADS=1 /tmp/sbx/bin/python scripts/sac_sbx_probe.py sb3 15000 0
    OMP_NUM_THREADS=1 XLA_FLAGS="--xla_cpu_multi_thread_eigen=false intra_op_parallelism_threads=1" \\
        /tmp/sbx/bin/python scripts/sac_sbx_probe.py sbx 15000 0

Issue 18 asks for >= 3x at equal returns before adopting an alternative. Measured on one core each
(2026-12-16, sbx-rl 0.28.0, jax 0.10.2): SB3 123 env steps/s, return 160.8; sbx 217, return 150.0 (1.76x).
"""

import os
import sys
import time

import numpy as np

from benchsuite import plugins
from benchsuite.contexts import context_sets
from benchsuite.hyperparams import hyperparameters
from benchsuite import sb3
from benchsuite.training import TrainContext


def main(impl: str, steps: int, seed: int) -> None:
    if impl == "sb3":
        import torch

        torch.set_num_threads(int(os.environ.get("OMP_NUM_THREADS", "1")))
        from stable_baselines3 import SAC
    else:
        from sbx import SAC
    task = plugins.get_task("noisy-cartpole-v1")
    protocol, spec = task.protocol("noisy"), plugins.get_algorithm("sac")
    ctx = TrainContext(task=task, protocol=protocol, algorithm=spec, budget=task.budget("smoke"), seed=seed,
                       steps=steps, contexts=context_sets(task, protocol).train,
                       hyperparameters=hyperparameters(spec, task.id))
    model = SAC("MlpPolicy", sb3.vec_env(ctx), seed=seed, verbose=0, **hyperparameters(spec, task.id))
    start = time.time()
    model.learn(steps)
    rate = steps / (time.time() - start)
    env, returns = task.make_env(protocol=protocol), []
    for episode in range(10):
        obs, _ = env.reset(seed=1000 + episode)
        done, total = False, 0.0
        while not done:
            action, _ = model.predict(obs[None], deterministic=True)
            obs, reward, terminated, truncated, _ = env.step(action[0])
            total, done = total + reward, terminated or truncated
        returns.append(total)
    print(f"{impl} steps={steps} seed={seed} {rate:.0f} env steps/s return={np.mean(returns):.1f}")


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]), int(sys.argv[3]))
