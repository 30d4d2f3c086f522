"""benchsuite: a plugin-based benchmark suite for RL agents that must adapt.

What a plugin author needs is importable from here; the rest lives in submodules. The names load on first
use (PEP 562), so that `import benchsuite` (and the command, which imports it first) stays light.
"""

import importlib

_HOMES = {"BenchsuiteError": "errors", "hookimpl": "hookspecs", "LinearPolicy": "policies", "Policy": "policies",
          "RandomPolicy": "policies", "TrainContext": "training",
          **dict.fromkeys(("AlgorithmSpec", "Budget", "Claim", "ContextSpace", "MetricSpec", "Parameter", "Protocol",
                           "Published", "Reference", "Side", "TaskSpec"), "specs")}
__all__ = sorted(_HOMES)


def __getattr__(name):
    if name in _HOMES:
        return getattr(importlib.import_module(f".{_HOMES[name]}", __name__), name)
    raise AttributeError(f"module 'benchsuite' has no attribute {name!r}")


def __dir__():
    return [*globals(), *__all__]
