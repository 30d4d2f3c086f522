"""Observation regimes and non-stationary contexts, generic in the core (a toy contextual task)."""

import re

import numpy as np
import pytest

from benchsuite import Policy, planning, plugins
from benchsuite.cell import run_cell
from benchsuite.contexts import context_sets, normalize
from helpers import ThrowawayPlugin, add_algorithm, toy_task


@pytest.fixture
def toy():
    task = toy_task()
    plugins.suite().add_plugin(ThrowawayPlugin(task), "toy-tasks")
    return task


class Recorder(Policy):
    """Acts 0 and remembers the width of every observation batch it was shown."""

    seen: list = []

    def reset(self, n):
        Recorder.seen.append(("reset", n))

    def act(self, obs):
        Recorder.seen.append(obs.shape[1])
        return np.zeros((len(obs), 1))


def _train_and_peek(regime, cell_regime=""):
    observed = {}

    def train(ctx):
        env = ctx.make_env()
        obs, info = env.reset(seed=0)
        _, _, _, _, step_info = env.step(env.action_space.sample())
        observed.update(obs=obs, reset_info=info, step_info=step_info, context=env.unwrapped.context)
        Recorder.seen = []
        return Recorder()

    add_algorithm(f"peek-{regime}", train, regime=regime, trains=False)
    cell = planning.Cell("toy-context-v0", "train-to-test", f"peek-{regime}", "smoke", 0, regime=cell_regime)
    record = run_cell(cell, isolated=False)  # in this process: ``observed`` and the Recorder see what it saw
    assert record["status"] == "ok", record["error"]
    assert record["regime"] == (cell_regime or regime) and record["key"] == cell.key
    return observed, {w for w in Recorder.seen if isinstance(w, int)}


def test_proprioceptive_observations_carry_no_context(toy):
    observed, eval_widths = _train_and_peek("proprioceptive")
    assert observed["obs"].shape == (2,) and "privileged" not in observed["step_info"]
    assert eval_widths == {2}


def test_privileged_observations_append_the_normalized_context_in_training_and_evaluation(toy):
    observed, eval_widths = _train_and_peek("privileged")
    expected = normalize(toy.context_space, observed["context"])
    assert observed["obs"].shape == (3,) and observed["obs"][2] == pytest.approx(expected[0])
    assert 0 <= expected[0] <= 1
    assert eval_widths == {3}


def test_privileged_training_puts_the_context_in_info_and_never_in_evaluation(toy):
    observed, eval_widths = _train_and_peek("privileged-training")
    assert observed["obs"].shape == (2,)
    assert observed["reset_info"]["privileged"] == pytest.approx(normalize(toy.context_space, observed["context"]))
    assert "privileged" in observed["step_info"]
    assert eval_widths == {2}


def test_training_contexts_come_from_the_training_range(toy):
    observed, _ = _train_and_peek("proprioceptive")
    train = context_sets(toy, toy.protocol("train-to-test")).train
    assert observed["context"] in [dict(c) for c in train]
    assert -30 <= observed["context"]["g"] <= -7


def test_nonstationary_protocol_redraws_the_context_every_k_steps(toy):
    protocol = toy.protocol("nonstationary")
    start = context_sets(toy, protocol).eval[0]
    env = toy.make_env(start, protocol=protocol, split="eval")
    env.reset(seed=4)
    seen = []
    for _ in range(30):
        env.step(np.zeros(1, np.float32))
        seen.append(env.unwrapped.context["g"])
    changes = [t for t in range(1, 30) if seen[t] != seen[t - 1]]
    assert changes and all((t + 1) % 10 == 0 for t in changes)  # only on steps 10, 20, 30
    assert all(-7 <= g <= -1 for g in seen)  # redrawn from the evaluation (test) range
    again = toy.make_env(start, protocol=protocol, split="eval")
    again.reset(seed=4)
    assert [again.step(np.zeros(1, np.float32)) and again.unwrapped.context["g"] for _ in range(30)] == seen


def test_an_oracle_cannot_run_where_the_task_offers_no_privileged_regime():
    spec = add_algorithm("oracle", lambda ctx: None, regime="privileged")
    assert "'privileged' regime" in spec.compatible(plugins.get_task("noisy-cartpole-v0"))


def test_evaluation_of_a_nonstationary_protocol_is_the_same_at_every_checkpoint(toy):
    from benchsuite.evaluation import Evaluator

    protocol = toy.protocol("nonstationary")
    evaluator = Evaluator(toy, protocol, context_sets(toy, protocol).eval, interface="direct",
                          regime="proprioceptive", seed=0)
    first = evaluator.run(Recorder(), 2)
    assert evaluator.run(Recorder(), 2) == first  # the reused envs start again from their contexts


def test_a_task_observation_regime_applies_its_env_options_in_training_and_evaluation(toy):
    observed, eval_widths = _train_and_peek("proprioceptive", cell_regime="no-velocity")
    assert observed["obs"].shape == (1,) and eval_widths == {1}
    key = planning.Cell("toy-context-v0", "train-to-test", "ppo", "smoke", 0, regime="no-velocity").key
    assert re.fullmatch(r"toy-context-v0/train-to-test/ppo\+no-velocity/smoke/[0-9a-f]{8}/seed0", key)


def test_only_proprioceptive_algorithms_take_a_task_observation_regime(toy):
    oracle = add_algorithm("oracle", lambda ctx: None, regime="privileged")
    plain = add_algorithm("plain", lambda ctx: None)
    assert "only if it is proprioceptive" in oracle.compatible(toy, regime="no-velocity")
    assert plain.compatible(toy, regime="no-velocity") is None
    assert "only if it is proprioceptive" in plain.compatible(toy, regime="privileged")
    made = planning.plan(["plain", "oracle"], ["toy-context-v0"], protocols=["train-to-test"],
                         regimes=["proprioceptive", "no-velocity"])
    assert [(c.algorithm, c.regime) for c in made.cells] == [("plain", ""), ("plain", "no-velocity")]
    assert {a for a, _, _ in made.incompatible} == {"oracle"}  # asked for regimes it cannot take
    with pytest.raises(Exception, match="did you mean 'no-velocity'"):
        planning.plan(["plain"], ["toy-context-v0"], regimes=["no-velocty"])


def test_a_task_must_list_its_observation_regimes():
    with pytest.raises(Exception, match="must be in `regimes`"):
        toy_task(regimes=("proprioceptive",), observations={"blind": {}})
