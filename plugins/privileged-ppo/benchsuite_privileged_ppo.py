"""000's "Privilege PPO": PPO whose observation carries the normalized context parameters, in
training and at evaluation. An oracle: the leaderboard marks its rows by their regime.

The PPO loop is the ppo plugin's; this package only points it at the ``privileged`` regime, with
the same hyper-parameter table so that the two rows differ in what they observe and nothing else.
"""

from benchsuite import AlgorithmSpec, hookimpl
from benchsuite_ppo import train


@hookimpl
def benchsuite_register_algorithms(register):
    register(AlgorithmSpec(id="privileged-ppo", train=train, regime="privileged",
                           hyperparameters="benchsuite_baselines:hyperparams/ppo.yml",
                           summary="PPO observing the true context (oracle; 000's Privilege PPO)"))
