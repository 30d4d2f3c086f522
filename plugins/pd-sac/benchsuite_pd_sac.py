"""SAC that outputs the gains of the task's PD controller (003's policy-modulated control).

The PD law itself belongs to the task (its ``pd`` action interface); this plugin is the SAC
plugin's training loop pointed at that interface, with its own hyper-parameter table.
"""

from benchsuite import AlgorithmSpec, hookimpl
from benchsuite_sac import train


@hookimpl
def benchsuite_register_algorithms(register):
    register(AlgorithmSpec(id="pd-sac", train=train, interface="pd",
                           hyperparameters="benchsuite_baselines:hyperparams/pd-sac.yml",
                           summary="SAC choosing PD gains each step (policy-modulated PD control, 003)"))
