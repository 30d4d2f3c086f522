"""Helpers the tests import: the CLI in a subprocess, throwaway plugins, a toy task."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from benchsuite import AlgorithmSpec, Budget, Policy, Protocol, TaskSpec, hookimpl, plugins

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent


def run_cli(*args: str, cwd: Path | None = None, env: dict | None = None, timeout: float = 600):
    """The installed `benchsuite` command in a subprocess (what a user types)."""
    return subprocess.run([str(BIN / "benchsuite"), *args], capture_output=True, text=True, cwd=cwd,
                          env={**os.environ, **(env or {})}, timeout=timeout)


class ConstantPolicy(Policy):
    def __init__(self, value: float):
        self.value = value

    def act(self, obs):
        return [[self.value]] * len(obs)


class ThrowawayPlugin:
    """An in-process plugin object registering the given algorithms (as llm's tests do)."""

    def __init__(self, *specs: AlgorithmSpec):
        self.specs = specs

    @hookimpl
    def benchsuite_register_algorithms(self, register):
        for spec in self.specs:
            register(spec)


def add_algorithm(name: str, train, **kwargs) -> AlgorithmSpec:
    spec = AlgorithmSpec(id=name, train=train, **kwargs)
    plugins.suite().add_plugin(ThrowawayPlugin(spec), f"test-{name}")
    return spec


def make_task(**kwargs) -> TaskSpec:
    defaults = dict(id="toy-v0", entry_point="x:y", summary="toy", protocols=(Protocol("p", "p"),),
                    budgets=(Budget("smoke", steps=10),))
    return TaskSpec(**{**defaults, **kwargs})
