"""000's "Privilege PPO": PPO that observes the normalized context parameters (an oracle).

It observes them in training and at evaluation; the leaderboard marks its rows by their regime.

The same stable-baselines3 PPO through the suite's adapter (`benchsuite.sb3.train`) and the same
hyper-parameter table as the ppo plugin (its ``ppo.yml``, read as data from the benchsuite-ppo distribution
this one depends on), so that the two rows differ in what they observe and nothing else.
"""

from benchsuite import AlgorithmSpec, hookimpl


@hookimpl
def benchsuite_register_algorithms(register):
    register(AlgorithmSpec(id="privileged-ppo", train=train, regime="privileged",
                           hyperparameters="benchsuite_ppo:ppo.yml", accepts="stable_baselines3:PPO",
                           summary="PPO observing the true context (oracle; 000's Privilege PPO)"))


def train(ctx):
    from stable_baselines3 import PPO  # heavy imports inside: listing plugins stays instant

    from benchsuite import sb3

    return sb3.train(ctx, PPO)
