"""benchsuite: a plugin-based benchmark suite for RL agents that must adapt.

What a plugin author needs is importable from here; the rest lives in submodules.
"""

from .errors import BenchsuiteError
from .hookspecs import hookimpl
from .policies import LinearPolicy, Policy, RandomPolicy
from .specs import (AlgorithmSpec, Budget, Claim, ContextSpace, MetricSpec, Parameter, Protocol, Published, Reference,
                    Side, TaskSpec)

__all__ = [
    "AlgorithmSpec", "BenchsuiteError", "Budget", "Claim", "ContextSpace", "LinearPolicy", "MetricSpec", "Parameter",
    "Policy", "Protocol", "Published", "RandomPolicy", "Reference", "Side", "TaskSpec", "TrainContext", "hookimpl",
]


def __getattr__(name):  # TrainContext imports gymnasium: keep `import benchsuite` light
    if name == "TrainContext":
        from .training import TrainContext

        return TrainContext
    raise AttributeError(f"module 'benchsuite' has no attribute {name!r}")
