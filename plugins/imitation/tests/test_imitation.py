"""bc and dagger: who acts, who labels, and both run end to end on the drone task and the cart-pole."""

import dataclasses

import numpy as np
import pytest
from benchsuite_imitation.loops import beta, train_bc, train_dagger

from benchsuite import plugins
from benchsuite.contexts import context_sets
from benchsuite.hyperparams import hyperparameters
from benchsuite.store import Store
from benchsuite.testing import run_cli
from benchsuite.training import TrainContext


def ctx_with_spy(algorithm: str, steps: int):
    """A cart-pole training context whose expert records every call (and answers as the LQR expert)."""
    task = plugins.get_task("noisy-cartpole-v0")
    real, calls = task.capability("expert"), []

    def spy(env):
        calls.append(env.unwrapped.state.copy())
        return real(env)

    task = dataclasses.replace(task, capabilities={**task.capabilities, "expert": spy})
    spec, protocol = plugins.get_algorithm(algorithm), task.protocol("noiseless")
    hp = {**hyperparameters(spec, task.id), "round_steps": 100, "updates_per_round": 5, "epochs": 2}
    ctx = TrainContext(task=task, protocol=protocol, algorithm=spec, budget=task.budget("smoke"), seed=0,
                       steps=steps, contexts=context_sets(task, protocol).train, hyperparameters=hp)
    return ctx, calls


def test_bc_lets_the_expert_act_and_fits_its_actions():
    ctx, calls = ctx_with_spy("bc", 300)
    policy = train_bc(ctx)
    assert len(calls) == 300
    states = np.stack(calls)
    assert np.abs(states[:, 2]).max() < 0.3  # the expert kept the pole up: it was the one acting
    assert policy.act(states[:5].astype(np.float32)).shape == (5, 1)


@pytest.mark.parametrize("rampdown, pole_dropped", [(15, False), (0, True)])
def test_dagger_mixes_who_acts_by_its_beta_schedule_and_the_expert_labels_every_visited_state(rampdown, pole_dropped):
    ctx, calls = ctx_with_spy("dagger", 300)
    ctx.hyperparameters["beta_rampdown_rounds"] = rampdown
    points = []
    ctx.on_curve_point = lambda steps, policy: points.append(steps)
    ctx.curve_steps, ctx._pending = (100, 200, 300), [100, 200, 300]
    train_dagger(ctx)
    assert len(calls) == 300 and points == [100, 200, 300]  # three rounds of 100
    # round one: the expert acts (beta = 1) and keeps the pole up, or an untrained learner drops it (beta = 0)
    assert (np.abs(np.stack(calls)[:100, 2]).max() > 0.3) == pole_dropped


def test_the_beta_schedule_is_imitations_linear_one():
    assert [beta(3, n) for n in range(5)] == [1.0, 2 / 3, 1 / 3, 0.0, 0.0]
    assert beta(0, 0) == 0.0


@pytest.mark.parametrize("task, interface", [("drone-mapping-v0", "discrete"), ("noisy-cartpole-v0", "direct"),
                                             ("drone-mapping-multi-v0", "continuous")])
def test_cli_records_bc_and_dagger(task, interface, tmp_path):
    """The team's continuous move is a (3, 2) Box: SB3's Gaussian fits it as 6 numbers (it failed on the shape)."""
    db = tmp_path / "runs.sqlite"
    result = run_cli("evaluate", "--plugin", "bc,dagger", "--task", task, "--interface", interface, "--budget", "smoke",
                     "--store", str(db))
    assert result.returncode == 0, result.stderr
    assert {r["algorithm"] for r in Store(db).runs(status="ok")} == {"bc", "dagger"}


def test_imitation_needs_an_expert_on_an_interface_it_serves():
    reason = plugins.get_algorithm("dagger").compatible(plugins.get_task("cheetah-v0"))
    assert "needs expert" in reason
    cartpole = plugins.get_task("noisy-cartpole-v1")  # its expert gives the force, not PD gains
    assert plugins.get_algorithm("bc").compatible(cartpole, "direct") is None
    assert "serves only the direct interface, not 'pd'" in plugins.get_algorithm("bc").compatible(cartpole, "pd")
