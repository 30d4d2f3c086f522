"""The plain gymnasium ids leak no evaluation context: without an explicit ``split="eval"``, every
context an env of any protocol of any contextual task runs in, at reset or by a non-stationary drift,
is one of the protocol's training contexts or lies in its training distribution."""

import gymnasium
import pytest

import benchsuite.gym  # noqa: F401  (registers benchsuite/<task-id>)
from benchsuite import plugins
from benchsuite.contexts import context_sets


def _contextual():
    plugins.reset()
    return [(t.id, p.name) for t in plugins.suite().tasks if t.context_space.parameters for p in t.protocols]


def _in_training_distribution(task, protocol, context: dict) -> bool:
    if protocol.train == "default":
        return context == task.context_space.default()
    ranges = {p.name: getattr(p, protocol.train) for p in task.context_space.parameters if p.name in context}
    return all(lo <= context[name] <= hi for name, (lo, hi) in ranges.items())


def _seen(env, episodes: int = 4, steps: int = 25) -> list[dict]:
    seen = []
    env.action_space.seed(0)
    for episode in range(episodes):
        env.reset(seed=episode)
        seen.append(dict(env.unwrapped.context))
        for _ in range(steps):
            _, _, terminated, truncated, _ = env.step(env.action_space.sample())
            seen.append(dict(env.unwrapped.context))
            if terminated or truncated:
                break
    return seen


@pytest.mark.parametrize("task_id, protocol_name", _contextual())
def test_no_gym_id_without_split_eval_sets_an_evaluation_context(task_id, protocol_name):
    task = plugins.get_task(task_id)
    protocol = task.protocol(protocol_name)
    sets = context_sets(task, protocol)
    train, held_out = [dict(c) for c in sets.train], [dict(c) for c in sets.eval if dict(c) not in sets.train]
    env = gymnasium.make(f"benchsuite/{task_id}", protocol=protocol_name)
    try:
        for full in _seen(env, steps=25 + 2 * (protocol.nonstationary_period or 0)):  # past two drifts, if any
            context = {k: full[k] for k in train[0]}  # the parameters the protocol draws (the rest stay nominal)
            assert context not in held_out, f"{task_id}/{protocol_name} ran an evaluation context: {context}"
            assert context in train or _in_training_distribution(task, protocol, context), context
    finally:
        env.close()


def test_split_eval_gives_the_evaluation_contexts_and_other_splits_are_refused():
    task = plugins.get_task("cheetah-v0")
    sets = context_sets(task, task.protocol("train-to-test"))
    env = gymnasium.make("benchsuite/cheetah-v0", protocol="train-to-test", split="eval")
    env.reset(seed=0)
    assert dict(env.unwrapped.context) in [dict(c) for c in sets.eval]
    with pytest.raises(Exception, match="split must be one of"):
        gymnasium.make("benchsuite/cheetah-v0", protocol="train-to-test", split="test")


def test_the_default_interface_is_the_tasks_own():
    assert gymnasium.make("benchsuite/drone-mapping-v0").unwrapped.interface.kind == "discrete"
