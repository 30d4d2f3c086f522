"""DQN from stable-baselines3 as a benchsuite plugin (discrete actions)."""

from benchsuite import AlgorithmSpec, hookimpl


@hookimpl
def benchsuite_register_algorithms(register):
    register(AlgorithmSpec(id="dqn", train=train, actions={"discrete"}, interface=None,
                           hyperparameters="benchsuite_baselines:hyperparams/dqn.yml", accepts="stable_baselines3:DQN",
                           summary="Deep Q-Network (stable-baselines3)"))


def train(ctx):
    from stable_baselines3 import DQN  # heavy imports inside: listing plugins stays instant

    return ctx.train_sb3(DQN)
