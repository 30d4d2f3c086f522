"""The td3 plugin: 002's hyper-parameters on the drone task, continuous actions only, trains end to end."""

from benchsuite import plugins
from benchsuite.contexts import context_sets
from benchsuite.hyperparams import accepted, hyperparameters
from benchsuite.testing import run_smoke
from benchsuite.training import TrainContext


def test_td3_smoke_cell_on_the_drone_task_uses_002s_settings():
    (record,) = run_smoke("td3", task="drone-mapping-v0", interface="continuous")
    assert record["interface"] == "continuous" and record["hyperparameters"]["buffer_size"] == 10000


def test_td3_takes_gradient_steps_once_learning_starts():
    task, spec = plugins.get_task("drone-mapping-v0"), plugins.get_algorithm("td3")
    protocol = task.protocol("held-out-maps")
    hp = {**hyperparameters(spec, task.id), "learning_starts": 50}
    ctx = TrainContext(task=task, protocol=protocol, algorithm=spec, budget=task.budget("smoke"), seed=0,
                       steps=200, contexts=context_sets(task, protocol).train[:10], hyperparameters=hp)
    policy = spec.train(ctx)
    assert policy.model._n_updates > 0 and policy.act(ctx._probe.observation_space.sample()[None]).shape == (1, 2)


def test_td3_cannot_drive_discrete_actions():
    reason = plugins.get_algorithm("td3").compatible(plugins.get_task("drone-mapping-v0"), "discrete")
    assert "discrete actions" in reason


def test_the_zoo_noise_keys_become_sb3_action_noise_and_typos_are_refused():
    import pytest
    from benchsuite.errors import BenchsuiteError
    from stable_baselines3.common.noise import NormalActionNoise

    from benchsuite import sb3

    task, spec = plugins.get_task("drone-mapping-v0"), plugins.get_algorithm("td3")
    protocol = task.protocol("held-out-maps")

    def resolved(**hp):
        ctx = TrainContext(task=task, protocol=protocol, algorithm=spec, budget=task.budget("smoke"), seed=0,
                           steps=200, contexts=context_sets(task, protocol).train[:2], interface="continuous",
                           hyperparameters=hp)
        return sb3.hyperparameters(ctx)

    noise = resolved(noise_type="normal", noise_std=0.3)["action_noise"]
    assert isinstance(noise, NormalActionNoise) and noise._sigma.tolist() == [0.3, 0.3]
    with pytest.raises(BenchsuiteError, match="unknown noise_type 'gauss'"):
        resolved(noise_type="gauss")
    assert {"noise_type", "noise_std"} <= accepted(spec) and "noise_type" not in accepted(plugins.get_algorithm("ppo"))
