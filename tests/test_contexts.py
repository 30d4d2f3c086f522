import dataclasses
from pathlib import Path

import pytest

from benchsuite import ContextSpace, Parameter, Protocol, plugins
from benchsuite.contexts import context_hash, context_sets
from benchsuite.errors import ProtocolError
from benchsuite.results import load_records
from helpers import make_task

RESULTS = Path(__file__).parents[1] / "leaderboard" / "results"

SPACE = ContextSpace((Parameter("g", -9.8, train=(-30, -7), test=(-7, -1)),
                      Parameter("mu", 0.4, train=(0.3, 0.9), test=(0.1, 0.3))))


def test_context_sets_are_fixed_by_the_protocol_seed():
    task = make_task(context_space=SPACE)
    protocol = Protocol("t2t", "x", train="train", eval="test", n_train=15, n_eval=5, context_seed=7)
    first, again = context_sets(task, protocol), context_sets(task, protocol)
    assert first == again and len(first.train) == 15 and len(first.eval) == 5
    assert all(-30 <= c["g"] <= -7 and 0.3 <= c["mu"] <= 0.9 for c in first.train)
    assert all(-7 <= c["g"] <= -1 and 0.1 <= c["mu"] <= 0.3 for c in first.eval)
    other = context_sets(task, dataclasses.replace(protocol, context_seed=8))
    assert other.train_hash != first.train_hash


def test_same_distribution_eval_contexts_are_additional_and_checked_disjoint():
    task = make_task(context_space=SPACE)
    protocol = Protocol("in", "x", train="train", eval="train", n_train=15, n_eval=5, disjoint=True)
    sets = context_sets(task, protocol)
    assert not set(map(str, sets.eval)) & set(map(str, sets.train))


def test_a_false_disjointness_claim_is_an_error():
    task = make_task()  # no parameters: every context is the nominal one
    with pytest.raises(ProtocolError, match="claims disjoint contexts"):
        context_sets(task, Protocol("bad", "x", disjoint=True))


def test_hash_covers_contexts_and_options():
    assert context_hash([{}], {"noise": 0.0}) != context_hash([{}], {"noise": 0.05})
    assert context_hash([{"a": 1.0}], {}) == context_hash([{"a": 1.0}], {})


def test_cartpole_protocol_hashes_differ_by_noise():
    task = plugins.get_task("noisy-cartpole-v0")
    noiseless, noisy = (context_sets(task, task.protocol(p)) for p in ("noiseless", "noisy"))
    assert noiseless.eval_hash != noisy.eval_hash


def test_every_committed_runs_contexts_are_its_protocols_today():
    """A task's new parameters or grids must leave its protocols' contexts, so its recorded runs' hashes, as they were."""
    seen = {(r["task"], r["protocol"], r["train_contexts_hash"], r["eval_contexts_hash"])
            for r in load_records(RESULTS) if not r.get("rescored_from") and not r.get("eval_split")}
    for task_id, protocol, train_hash, eval_hash in sorted(seen):
        task = plugins.get_task(task_id)
        sets = context_sets(task, task.protocol(protocol))
        assert (sets.train_hash, sets.eval_hash) == (train_hash, eval_hash), (task_id, protocol)
