"""The core metrics, registered through the same hook as any plugin's."""

from __future__ import annotations

from .hookspecs import hookimpl
from .specs import MetricSpec


def mean(values: list) -> float:
    """numpy's mean (pairwise summation: the recorded scores' arithmetic), imported on first use: registering the
    metrics imports no numpy."""
    import numpy as np

    return float(np.mean(values))


def final_trace(name: str):
    """A metric function: the trace ``name``'s value at each episode's last step, mean over episodes."""
    return lambda eps: mean([e.trace[name][-1] for e in eps])


@hookimpl
def benchsuite_register_metrics(register):
    register(MetricSpec("return", lambda eps: mean([e.ret for e in eps]),
                        summary="undiscounted episode return, mean over evaluation episodes"))
    register(MetricSpec("episode_length", lambda eps: mean([e.length for e in eps]),
                        summary="steps per evaluation episode, mean"))
    register(MetricSpec("success_rate", final_trace("success"),
                        summary="fraction of evaluation episodes whose last step reports info['success'] "
                                "(for tasks that trace 'success')"))
