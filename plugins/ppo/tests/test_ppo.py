"""The ppo plugin trains and is evaluated end to end on the smoke budget."""

import numpy as np

from benchsuite import planning, plugins
from benchsuite.cell import run_cell
from benchsuite.contexts import context_sets
from benchsuite.hyperparams import hyperparameters
from benchsuite.testing import run_smoke
from benchsuite.training import TrainContext


def test_ppo_smoke_cells_on_every_cartpole_protocol():
    assert plugins.suite().plugins["ppo"].distribution == "benchsuite-ppo"
    for record in run_smoke("ppo"):
        assert record["interface"] == "direct" and len(record["episodes"]) == 2 and record["curve"]
        assert record["hyperparameters"]["policy_kwargs"] == {"net_arch": [64, 64]}


def test_ppo_on_cheetah_normalizes_observations_in_training_and_evaluation():
    task, algorithm = plugins.get_task("cheetah-v0"), plugins.get_algorithm("ppo")
    protocol = task.protocol("normal")
    ctx = TrainContext(task=task, protocol=protocol, algorithm=algorithm, budget=task.budget("smoke"), seed=0,
                       steps=512, contexts=context_sets(task, protocol).train,
                       hyperparameters=hyperparameters(algorithm, task.id))
    policy = algorithm.train(ctx)
    obs = np.random.default_rng(0).normal(size=(3, 17))
    expected = policy.model.predict(policy.normalizer.normalize_obs(obs), deterministic=True)[0]
    np.testing.assert_allclose(policy.act(obs), expected)
    record = run_cell(planning.Cell("cheetah-v0", "normal", "ppo", "smoke", 0))
    assert record["status"] == "ok", record["error"]


def test_ppo_runs_on_the_drone_tasks_discrete_interface_with_sb3_defaults():
    (record,) = run_smoke("ppo", task="drone-mapping-v0")
    assert record["interface"] == "discrete" and record["hyperparameters"] == {}
