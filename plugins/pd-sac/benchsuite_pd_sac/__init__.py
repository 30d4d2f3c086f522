"""SAC that outputs the gains of the task's PD controller (003's policy-modulated control).

The PD law itself belongs to the task (its ``pd`` action interface); this plugin is stable-baselines3's
SAC through the suite's adapter (`benchsuite.sb3.train`), pointed at that interface, with its own
hyper-parameter table.
"""

from benchsuite import AlgorithmSpec, hookimpl


@hookimpl
def benchsuite_register_algorithms(register):
    register(AlgorithmSpec(id="pd-sac", train=train, interface="pd",
                           hyperparameters="benchsuite_pd_sac:pd-sac.yml", accepts="stable_baselines3:SAC",
                           summary="SAC choosing PD gains each step (policy-modulated PD control, 003)"))


def train(ctx):
    from stable_baselines3 import SAC  # heavy imports inside: listing plugins stays instant

    from benchsuite import sb3

    return sb3.train(ctx, SAC)
