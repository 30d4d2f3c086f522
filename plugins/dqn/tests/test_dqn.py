"""The dqn plugin: 002's hyper-parameters on the drone task, discrete actions only, trains end to end."""

from benchsuite import plugins
from benchsuite.contexts import context_sets
from benchsuite.hyperparams import hyperparameters
from benchsuite.testing import run_smoke
from benchsuite.training import TrainContext


def test_dqn_smoke_cell_on_the_drone_task_uses_002s_settings():
    (record,) = run_smoke("dqn", task="drone-mapping-v0")
    assert record["interface"] == "discrete" and record["hyperparameters"]["target_update_interval"] == 250


def test_dqn_takes_gradient_steps_once_learning_starts():
    task, spec = plugins.get_task("drone-mapping-v0"), plugins.get_algorithm("dqn")
    protocol = task.protocol("held-out-maps")
    hp = {**hyperparameters(spec, task.id), "learning_starts": 50}
    ctx = TrainContext(task=task, protocol=protocol, algorithm=spec, budget=task.budget("smoke"), seed=0,
                       steps=200, contexts=context_sets(task, protocol).train[:10], hyperparameters=hp)
    policy = spec.train(ctx)
    assert policy.model._n_updates > 0 and policy.act(ctx._probe.observation_space.sample()[None]).shape == (1,)


def test_dqn_cannot_drive_continuous_actions():
    reason = plugins.get_algorithm("dqn").compatible(plugins.get_task("drone-mapping-v0"), "continuous")
    assert "continuous actions" in reason
