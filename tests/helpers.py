"""Helpers the tests import: throwaway plugins, a toy task (and `benchsuite.testing.run_cli`, the CLI in a subprocess)."""

from __future__ import annotations

import sys
import textwrap
from pathlib import Path

from benchsuite import AlgorithmSpec, Budget, Policy, Protocol, TaskSpec, hookimpl, plugins
from benchsuite.testing import run_cli  # noqa: F401 (the tests' import of it)

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent


def plugin_distribution(root: Path, name: str, entry_points: dict[str, str], modules: dict[str, str]) -> Path:
    """A plugin distribution written under ``root``, for PYTHONPATH: ``name``'s dist-info with its
    ``benchsuite`` entry points {entry name: module}, and ``modules`` {module name: source}."""
    info = f"{name.replace('-', '_')}-0.1.dist-info"
    files = {f"{info}/METADATA": f"Metadata-Version: 2.1\nName: {name}\nVersion: 0.1\n",
             f"{info}/entry_points.txt": "[benchsuite]\n" + "".join(f"{e} = {m}\n" for e, m in entry_points.items()),
             **{f"{module}.py": textwrap.dedent(source) for module, source in modules.items()}}
    for path, text in files.items():
        (root / path).parent.mkdir(parents=True, exist_ok=True)
        (root / path).write_text(text)
    return root


class ConstantPolicy(Policy):
    def __init__(self, value: float):
        self.value = value

    def act(self, obs):
        return [[self.value]] * len(obs)


class ThrowawayPlugin:
    """An in-process plugin object registering the given algorithm and task specs (as llm's tests do)."""

    def __init__(self, *specs: AlgorithmSpec | TaskSpec):
        self.specs = specs

    def _register(self, register, kind):
        for spec in self.specs:
            if isinstance(spec, kind):
                register(spec)

    @hookimpl
    def benchsuite_register_algorithms(self, register):
        self._register(register, AlgorithmSpec)

    @hookimpl
    def benchsuite_register_tasks(self, register):
        self._register(register, TaskSpec)


def add_algorithm(name: str, train, **kwargs) -> AlgorithmSpec:
    spec = AlgorithmSpec(id=name, train=train, **kwargs)
    plugins.suite().add_plugin(ThrowawayPlugin(spec), f"test-{name}")
    return spec


def make_task(**kwargs) -> TaskSpec:
    defaults = dict(id="toy-v0", entry_point="x:y", summary="toy", protocols=(Protocol("p", "p"),),
                    budgets=(Budget("smoke", steps=10),), default_budget="smoke")
    return TaskSpec(**{**defaults, **kwargs})


class ToyContextEnv:
    """A one-dimensional contextual env for the core's tests: a mass falling under gravity ``g``.

    Observation [height, velocity] ([height] with ``observe_velocity=False``); action a thrust in
    [-1, 1]; reward -|height - 1|; 50 steps.
    """

    @staticmethod
    def make(context, *, interface="direct", observe_velocity=True, **kwargs):
        import gymnasium as gym
        import numpy as np

        class Env(gym.Env):
            def __init__(self):
                self.observation_space = gym.spaces.Box(-np.inf, np.inf, (1 + observe_velocity,), np.float64)
                self.action_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float32)
                self.context = dict(context)
                self.state = np.zeros(2)
                self.t = 0

            def set_context(self, new):
                self.context = dict(new)

            def reset(self, *, seed=None, options=None):
                super().reset(seed=seed)
                self.state, self.t = np.array([1.0, 0.0]) + self.np_random.uniform(-0.1, 0.1, 2), 0
                return self.observe(), {}

            def observe(self):
                return self.state[:1 + observe_velocity].copy()

            def step(self, action):
                self.state[1] += 0.05 * (self.context["g"] + 20.0 * float(action[0]))
                self.state[0] += 0.05 * self.state[1]
                self.t += 1
                return self.observe(), -abs(self.state[0] - 1.0), False, self.t >= 50, {}

        return Env()


def toy_task(**kwargs) -> TaskSpec:
    from benchsuite import ContextSpace, Parameter

    space = ContextSpace((Parameter("g", -9.8, train=(-30.0, -7.0), test=(-7.0, -1.0), unit="m/s^2"),))
    protocols = (Protocol("train-to-test", "x", train="train", eval="test", n_train=3, n_eval=2, context_seed=1),
                 Protocol("nonstationary", "x", train="train", eval="test", n_train=3, n_eval=2, context_seed=2,
                          nonstationary_period=10))
    defaults = dict(id="toy-context-v0", entry_point="helpers:ToyContextEnv.make", summary="toy with gravity",
                    protocols=protocols, budgets=(Budget("smoke", steps=100, eval_episodes=2, curve_points=1,
                                                         curve_episodes=1),),
                    context_space=space, regimes=("proprioceptive", "privileged", "privileged-training", "no-velocity"),
                    observations={"no-velocity": {"observe_velocity": False}},
                    default_budget="smoke")
    return TaskSpec(**{**defaults, **kwargs})

