"""PPO from stable-baselines3 as a benchsuite plugin."""

from benchsuite import AlgorithmSpec, hookimpl


@hookimpl
def benchsuite_register_algorithms(register):
    register(AlgorithmSpec(id="ppo", train=train, actions={"continuous", "discrete", "multi-discrete"}, interface=None,
                           hyperparameters="benchsuite_ppo:ppo.yml", accepts="stable_baselines3:PPO",
                           summary="Proximal Policy Optimization (stable-baselines3)"))


def train(ctx):
    from stable_baselines3 import PPO  # heavy imports inside: listing plugins stays instant

    from benchsuite import sb3

    return sb3.train(ctx, PPO)
