"""000's "Privilege PPO": PPO whose observation carries the normalized context parameters, in
training and at evaluation. An oracle: the leaderboard marks its rows by their regime.

The same stable-baselines3 PPO through the suite's adapter (`TrainContext.train_sb3`) and the same
hyper-parameter table as the ppo plugin, so that the two rows differ in what they observe and nothing else.
"""

from benchsuite import AlgorithmSpec, hookimpl


@hookimpl
def benchsuite_register_algorithms(register):
    register(AlgorithmSpec(id="privileged-ppo", train=train, regime="privileged",
                           hyperparameters="benchsuite_baselines:hyperparams/ppo.yml", accepts="stable_baselines3:PPO",
                           summary="PPO observing the true context (oracle; 000's Privilege PPO)"))


def train(ctx):
    from stable_baselines3 import PPO  # heavy imports inside: listing plugins stays instant

    return ctx.train_sb3(PPO)
