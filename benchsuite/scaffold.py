"""`benchsuite new-plugin`: a third-party plugin package that installs and passes its own test.

`new-plugin NAME` scaffolds an algorithm, `new-plugin --task NAME` a task."""

from __future__ import annotations

import re
from pathlib import Path

from .errors import BenchsuiteError

PYPROJECT = '''[build-system]
requires = ["setuptools>=68"]
build-backend = "setuptools.build_meta"

[project]
name = "benchsuite-{name}"
version = "0.1.0"
description = "{name}: {description}"
requires-python = ">=3.11"
dependencies = ["benchsuite"]

[project.entry-points.benchsuite]
{name} = "{module}"

[tool.setuptools]
{layout}
'''

MODULE = '''"""{name}: an algorithm plugin for benchsuite.

`train` gets a TrainContext (training contexts only, budget, seed, hyper-parameters) and returns a
Policy; the suite evaluates it on held-out contexts. Replace the body with your algorithm.
"""

import numpy as np

from benchsuite import AlgorithmSpec, Policy, hookimpl


@hookimpl
def benchsuite_register_algorithms(register):
    register(AlgorithmSpec(id="{name}", train=train, actions={{"continuous"}}, summary="{name} (a new plugin)"))


class ZeroPolicy(Policy):
    """Acts with the middle of the action box; a placeholder for a learned policy."""

    def __init__(self, action_space):
        self.action = (action_space.low + action_space.high) / 2

    def act(self, obs):
        return np.tile(self.action, (len(obs), 1))


def train(ctx):
    env = ctx.make_env()
    env.reset(seed=ctx.seed)
    for step in range(1, ctx.steps + 1):  # your learning loop goes here
        _, _, terminated, truncated, _ = env.step(env.action_space.sample())
        if terminated or truncated:
            env.reset()
        ctx.report(step, lambda: ZeroPolicy(ctx.action_space))
    return ZeroPolicy(ctx.action_space)
'''

TEST = '''from benchsuite.testing import run_smoke


def test_{module}_runs_a_smoke_cell():
    for record in run_smoke("{name}"):
        assert "return" in record["metrics"]
'''


TASK_MODULE = '''"""{name}: a task plugin for benchsuite, gymnasium's Pendulum-v1 with a randomized mass and length.

The `held-out` protocol trains on light, short pendulums and evaluates on heavier, longer ones it never
saw: the two ranges of each parameter are disjoint, which `disjoint=True` claims and the suite checks.
Registering imports no simulation code (the entry point is a "module:attr" string). Replace the ranges,
the env and the budgets with your task's.
"""

from benchsuite import Budget, ContextSpace, Parameter, Protocol, TaskSpec, hookimpl

SPEC = TaskSpec(
    id="{task_id}",
    entry_point="{module}.env:make",
    summary="Pendulum-v1 with randomized mass and length; evaluated on heavier, longer pendulums",
    context_space=ContextSpace((
        Parameter("mass", 1.0, train=(0.8, 1.2), test=(1.3, 1.6), unit="kg"),
        Parameter("length", 1.0, train=(0.8, 1.2), test=(1.3, 1.6), unit="m"),
    )),
    protocols=(Protocol("held-out", "train on 10 training-range pendulums; evaluate on 5 testing-range ones",
                        train="train", eval="test", n_train=10, n_eval=5, context_seed=0, disjoint=True),),
    budgets=(Budget("smoke", steps=1000, eval_episodes=1, curve_points=1, curve_episodes=1, timeout=600,
                    summary="seconds; exercises every code path"),
             Budget("default", steps=100_000, seeds=3, eval_episodes=5, summary="a few minutes per cell")),
    metrics=("return",),
    # references=(Reference("low", -1200.0, "random: mean of 3 seeds at default", "random"),
    #             Reference("high", ..., "a published or expert score", "expert")),  # fixed levels that
    # normalize the leaderboard's scores (0 at low, 1 at high); measure and document them, then declare them
)


@hookimpl
def benchsuite_register_tasks(register):
    register(SPEC)
'''

TASK_ENV = '''"""The {task_id} env: Pendulum-v1 whose mass and length each context sets."""

from gymnasium.envs.classic_control.pendulum import PendulumEnv
from gymnasium.wrappers import TimeLimit

NOMINAL = {{"mass": 1.0, "length": 1.0}}  # Pendulum-v1's m and l


class RandomizedPendulum(PendulumEnv):
    def set_context(self, context: dict) -> None:
        """The suite calls this between episodes; a parameter the context leaves out keeps its nominal value."""
        if not context.keys() <= NOMINAL.keys():
            raise ValueError(f"{task_id} takes the parameters {{sorted(NOMINAL)}}; got {{sorted(context)}}")
        values = {{**NOMINAL, **context}}
        self.m, self.l = float(values["mass"]), float(values["length"])

    @property
    def context(self) -> dict:
        return {{"mass": self.m, "length": self.l}}


def make(context=None, *, interface="direct", **options):
    """The task's entry point: one env in ``context`` (the suite's keyword options pass through)."""
    if interface != "direct":
        raise ValueError(f"{task_id} offers only the 'direct' interface (a torque), not {{interface!r}}")
    env = RandomizedPendulum(**options)
    env.set_context(context or {{}})
    return TimeLimit(env, max_episode_steps=200)
'''

TASK_TEST = '''import math

import numpy as np

from benchsuite import plugins
from benchsuite.testing import run_smoke


def test_the_context_changes_the_dynamics():
    task = plugins.get_task("{task_id}")
    finals = []
    for context in ({{"mass": 0.8, "length": 0.8}}, {{"mass": 1.6, "length": 1.6}}):
        env = task.make_env(context)
        env.reset(seed=0)
        for _ in range(10):
            obs, *_ = env.step(np.array([1.0], np.float32))
        finals.append(obs)
    assert not np.allclose(*finals)


def test_random_runs_a_smoke_cell_scored_on_held_out_pendulums():
    for record in run_smoke("random", task="{task_id}"):
        assert math.isfinite(record["metrics"]["return"])
'''

KINDS = {  # kind -> (what its pyproject says, {path: template})
    "algorithm": ("an algorithm plugin for benchsuite", {"{module}.py": MODULE, "tests/test_{module}.py": TEST}),
    "task": ("a task plugin for benchsuite", {"{module}/__init__.py": TASK_MODULE, "{module}/env.py": TASK_ENV,
                                              "tests/test_{module}.py": TASK_TEST}),
}


def task_id(name: str) -> str:
    """The id of the task `new-plugin --task NAME` scaffolds."""
    return f"{name}-v0"


def new_plugin(name: str, parent: Path, kind: str = "algorithm") -> Path:
    if not re.fullmatch(r"[a-z][a-z0-9-]*", name):
        raise BenchsuiteError(f"plugin name {name!r}: use lower-case letters, digits and '-', e.g. 'my-algo'")
    if kind == "task" and re.search(r"-v\d+$", name):
        raise BenchsuiteError(f"task name {name!r}: leave out the version, e.g. 'my-pendulum' (its id is NAME-v0)")
    module = "benchsuite_" + name.replace("-", "_")
    root = parent / f"benchsuite-{name}"
    if root.exists():
        raise BenchsuiteError(f"{root} already exists; pick another name or --dir")
    description, files = KINDS[kind]
    layout = f'packages = ["{module}"]' if kind == "task" else f'py-modules = ["{module}"]'
    values = {"name": name, "module": module, "task_id": task_id(name), "description": description, "layout": layout}
    for path, template in {"pyproject.toml": PYPROJECT, **files}.items():
        target = root / path.format(**values)
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(template.format(**values))
    return root
