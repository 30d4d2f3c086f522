"""DQN from stable-baselines3 as a benchsuite plugin (discrete actions)."""

from benchsuite import AlgorithmSpec, hookimpl


@hookimpl
def benchsuite_register_algorithms(register):
    register(AlgorithmSpec(id="dqn", train=train, actions={"discrete"}, interface=None,
                           hyperparameters="benchsuite_dqn:dqn.yml", accepts="stable_baselines3:DQN",
                           summary="Deep Q-Network (stable-baselines3)"))


def train(ctx):
    from stable_baselines3 import DQN  # heavy imports inside: listing plugins stays instant

    from benchsuite import sb3

    return sb3.train(ctx, DQN)
