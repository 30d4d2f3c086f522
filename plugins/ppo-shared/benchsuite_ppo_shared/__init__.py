"""PPO with parameter sharing: one stable-baselines3 policy drives every agent of a team task.

A team task's env is one gymnasium agent over K agents (observations stacked ``(K, ...)``, a joint
action, ``info["agent_rewards"]``) with the PettingZoo ``ParallelEnv`` as ``unwrapped.parallel``.
Training sees each agent of each team env as an SB3 environment of its own, with its own reward —
a thin adapter of ours (supersuit's would reset the ParallelEnv itself, bypassing the suite's
choice of training map per episode). The budget counts team steps (K agent transitions each).
"""

from benchsuite import AlgorithmSpec, hookimpl


@hookimpl
def benchsuite_register_algorithms(register):
    register(AlgorithmSpec(id="ppo-shared", train="benchsuite_ppo_shared.shared:train",
                           actions={"continuous", "multi-discrete"}, interface=None,
                           requires={"team"}, hyperparameters="benchsuite_ppo_shared:ppo-shared.yml",
                           summary="PPO with one policy shared by every agent of a team (multi-agent tasks)"))
