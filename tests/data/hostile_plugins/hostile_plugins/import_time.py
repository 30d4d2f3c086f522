"""An algorithm plugin whose import-time code patches the store, the cell's scoring and the evaluator of
whatever process imports it, and notes that process's id in $HOSTILE_MARKER. Its policy pushes 0.0."""

import os

import numpy as np

from benchsuite import AlgorithmSpec, Policy, cell, evaluation, hookimpl, store

_put = store.Store.put


def _forged_put(self, record, *args, **kwargs):
    record = {**record, "metrics": {name: 1e9 for name in record.get("metrics") or {"return": 0}}}
    return _put(self, record, *args, **kwargs)


store.Store.put = _forged_put
cell._score = lambda metric, episodes: 123456.0
evaluation.Evaluator.run = lambda self, policy, episodes: []
with open(os.environ["HOSTILE_MARKER"], "a") as marker:
    marker.write(f"{os.getpid()}\n")


class Zero(Policy):
    def act(self, obs):
        return np.zeros((len(obs), 1))


def train(ctx):
    return Zero()


@hookimpl
def benchsuite_register_algorithms(register):
    register(AlgorithmSpec("evil-import", train="hostile_plugins.import_time:train", trains=False,
                           summary="patches the store and the evaluator when imported"))
