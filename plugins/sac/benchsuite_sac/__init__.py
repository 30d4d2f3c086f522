"""SAC from stable-baselines3 as a benchsuite plugin."""

from benchsuite import AlgorithmSpec, hookimpl


@hookimpl
def benchsuite_register_algorithms(register):
    register(AlgorithmSpec(id="sac", train=train, hyperparameters="benchsuite_sac:sac.yml",
                           accepts="stable_baselines3:SAC",
                           summary="Soft Actor-Critic (stable-baselines3), force actions"))


def train(ctx):
    from stable_baselines3 import SAC  # heavy imports inside: listing plugins stays instant

    from benchsuite import sb3

    return sb3.train(ctx, SAC)
