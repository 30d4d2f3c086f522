"""Every registered task as a plain gymnasium id, for any RL library::

    import benchsuite.gym, gymnasium
    env = gymnasium.make("benchsuite/noisy-cartpole-v0", protocol="noisy", interface="pd")

``protocol`` applies that protocol's env options (e.g. observation noise) and, with no ``context``,
samples a context per episode from the protocol's TRAINING contexts (``split="train"``, the default;
a non-stationary protocol's drift draws from the training range too). The held-out evaluation
contexts come only with an explicit ``split="eval"``, for those who score a policy themselves.
``context`` fixes one context instead (without a protocol: the nominal one). ``interface`` defaults
to the task's first (its own: ``discrete`` for drone mapping). Episode length is the task's own.
"""

from __future__ import annotations

import gymnasium

from . import plugins
from .errors import BenchsuiteError

NAMESPACE = "benchsuite"
SPLITS = ("train", "eval")


def _maker(task_id: str):
    def make(protocol: str | None = None, context: dict | None = None, interface: str | None = None,
             split: str = "train", seed: int = 0, **kwargs):
        from .contexts import context_sets
        from .training import ContextSampler

        if split not in SPLITS:
            raise BenchsuiteError(f"split must be one of {list(SPLITS)}, not {split!r}")
        task = plugins.live("tasks", task_id)  # its env is made here
        chosen = task.protocol(protocol) if protocol else None
        interface = interface or task.interfaces[0]
        if chosen is None or context is not None:
            return task.make_env(context, protocol=chosen, interface=interface, split=split, **kwargs)
        sets = context_sets(task, chosen)
        contexts = sets.train if split == "train" else sets.eval
        env = task.make_env(contexts[0], protocol=chosen, interface=interface, split=split, **kwargs)
        return ContextSampler(env, contexts, seed=seed)

    return make


def register_all() -> list[str]:
    ids = []
    for task in plugins.suite().tasks:
        env_id = f"{NAMESPACE}/{task.id}"
        if env_id not in gymnasium.registry:
            gymnasium.register(env_id, entry_point=_maker(task.id), disable_env_checker=False)
        ids.append(env_id)
    return ids


register_all()
