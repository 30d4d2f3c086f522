"""TD3 from stable-baselines3 as a benchsuite plugin (continuous actions)."""

from benchsuite import AlgorithmSpec, hookimpl


@hookimpl
def benchsuite_register_algorithms(register):
    register(AlgorithmSpec(id="td3", train=train, actions={"continuous"}, interface=None,
                           hyperparameters="benchsuite_td3:td3.yml", accepts="stable_baselines3:TD3",
                           summary="Twin Delayed DDPG (stable-baselines3)"))


def train(ctx):
    from stable_baselines3 import TD3  # heavy imports inside: listing plugins stays instant

    from benchsuite import sb3

    return sb3.train(ctx, TD3)
