"""Every registered task as a plain gymnasium id, for any RL library::

    import benchsuite.gym, gymnasium
    env = gymnasium.make("benchsuite/noisy-cartpole-v0", protocol="noisy", interface="pd")

``protocol`` applies that protocol's env options (e.g. observation noise); ``context`` picks a
context (default: the nominal one). Episode length is the task's own.
"""

from __future__ import annotations

import gymnasium

from . import plugins

NAMESPACE = "benchsuite"


def _maker(task_id: str):
    def make(protocol: str | None = None, context: dict | None = None, interface: str = "direct", **kwargs):
        task = plugins.get_task(task_id)
        chosen = task.protocol(protocol) if protocol else None
        return task.make_env(context, protocol=chosen, interface=interface, **kwargs)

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
