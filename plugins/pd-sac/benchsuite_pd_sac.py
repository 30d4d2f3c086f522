"""SAC that outputs the gains of the task's PD controller (003's policy-modulated control).

The PD law itself belongs to the task (its ``pd`` action interface); this plugin is stable-baselines3's
SAC through the suite's adapter (`TrainContext.train_sb3`), pointed at that interface, with its own
hyper-parameter table.
"""

from benchsuite import AlgorithmSpec, hookimpl


@hookimpl
def benchsuite_register_algorithms(register):
    register(AlgorithmSpec(id="pd-sac", train=train, interface="pd",
                           hyperparameters="benchsuite_baselines:hyperparams/pd-sac.yml", accepts="stable_baselines3:SAC",
                           summary="SAC choosing PD gains each step (policy-modulated PD control, 003)"))


def train(ctx):
    from stable_baselines3 import SAC  # heavy imports inside: listing plugins stays instant

    return ctx.train_sb3(SAC)
