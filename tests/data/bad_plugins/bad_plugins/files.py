"""Algorithms with broken hyper-parameter files, and a task whose protocol breaks its own promise."""

from benchsuite import AlgorithmSpec, Budget, Protocol, TaskSpec, hookimpl

SAC = dict(train="benchsuite_sac:train", accepts="stable_baselines3:SAC")


@hookimpl
def benchsuite_register_algorithms(register):
    register(AlgorithmSpec(id="malformed-yaml", hyperparameters="bad_plugins:malformed.yml", **SAC))
    register(AlgorithmSpec(id="list-yaml", hyperparameters="bad_plugins:a_list.yml", **SAC))
    register(AlgorithmSpec(id="typo-sac", hyperparameters={"default": {"learning_rat": 0.001}}, **SAC))


@hookimpl
def benchsuite_register_tasks(register):
    leaky = Protocol("leaky", "claims disjoint sets but evaluates on its training context", disjoint=True)
    register(TaskSpec(id="leaky-cartpole-v0", entry_point="benchsuite_tasks.cartpole.env:make", summary="leaky",
                      protocols=(leaky,), budgets=(Budget("smoke", steps=10),)))
