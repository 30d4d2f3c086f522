"""Algorithms with broken or hostile hyper-parameter files, and a task whose protocol breaks its own promise."""

from benchsuite import AlgorithmSpec, Budget, Protocol, TaskSpec, hookimpl

SAC = dict(train="benchsuite_sac:train", accepts="stable_baselines3:SAC")


@hookimpl
def benchsuite_register_algorithms(register):
    register(AlgorithmSpec(id="malformed-yaml", hyperparameters="bad_plugins:malformed.yml", **SAC))
    register(AlgorithmSpec(id="list-yaml", hyperparameters="bad_plugins:a_list.yml", **SAC))
    register(AlgorithmSpec(id="typo-sac", hyperparameters={"default": {"learning_rat": 0.001}}, **SAC))
    register(AlgorithmSpec(id="lone-noise-std", hyperparameters={"default": {"noise_std": 0.2}}, **SAC))
    register(AlgorithmSpec(id="gauss-noise", hyperparameters={"default": {"noise_type": "gauss"}}, **SAC))
    register(AlgorithmSpec(id="bad-activation", hyperparameters={"default": {"policy_kwargs": {"activation_fn": "relu6"}}},
                           **SAC))
    for name, source in (("billion-laughs", "laughs.yml"), ("recursive-alias", "recursive.yml"),
                         ("deep-yaml", "deep.yml"), ("python-tag", "python_tag.yml"), ("int-key", "int_key.yml"),
                         ("nan-rate", "nan_rate.yml"), ("missing-yaml", "missing.yml")):
        register(AlgorithmSpec(id=name, hyperparameters=f"bad_plugins:{source}", **SAC))


@hookimpl
def benchsuite_register_tasks(register):
    leaky = Protocol("leaky", "claims disjoint sets but evaluates on its training context", disjoint=True)
    register(TaskSpec(id="leaky-cartpole-v0", entry_point="benchsuite_tasks.cartpole.env:make", summary="leaky",
                      protocols=(leaky,), budgets=(Budget("smoke", steps=10),), default_budget="smoke"))
