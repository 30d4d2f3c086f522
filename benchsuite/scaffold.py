"""`benchsuite new-plugin NAME`: a third-party plugin package that installs and passes its own test."""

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
description = "{name}: an algorithm plugin for benchsuite"
requires-python = ">=3.11"
dependencies = ["benchsuite"]

[project.entry-points.benchsuite]
{name} = "{module}"

[tool.setuptools]
py-modules = ["{module}"]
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


def new_plugin(name: str, parent: Path) -> Path:
    if not re.fullmatch(r"[a-z][a-z0-9-]*", name):
        raise BenchsuiteError(f"plugin name {name!r}: use lower-case letters, digits and '-', e.g. 'my-algo'")
    module = "benchsuite_" + name.replace("-", "_")
    root = parent / f"benchsuite-{name}"
    if root.exists():
        raise BenchsuiteError(f"{root} already exists; pick another name or --dir")
    (root / "tests").mkdir(parents=True)
    values = {"name": name, "module": module}
    (root / "pyproject.toml").write_text(PYPROJECT.format(**values))
    (root / f"{module}.py").write_text(MODULE.format(**values))
    (root / "tests" / f"test_{module}.py").write_text(TEST.format(**values))
    return root
