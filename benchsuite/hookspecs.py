"""The hooks a benchsuite plugin may implement. Each receives a ``register`` callback.

A plugin is a module (or object) registered under the entry-point group ``benchsuite``::

    [project.entry-points.benchsuite]
    myalgo = "benchsuite_myalgo"

and implements any of these hooks with ``@benchsuite.hookimpl``. Hooks are called once, when the
suite first needs its registry, in a process of their own (`benchsuite.registration`): what you
register must be plain data (the spec classes, numbers, strings, tuples, mappings) besides callables,
which the sweep sees only by name; prefer ``"module:attr"`` strings for code. Keep heavy imports
(torch, mujoco) inside the functions you register, not at module top, so that ``benchsuite list``
stays instant.
"""

from __future__ import annotations

from collections.abc import Callable

import pluggy

from .specs import AlgorithmSpec, MetricSpec, TaskSpec

hookspec = pluggy.HookspecMarker("benchsuite")
hookimpl = pluggy.HookimplMarker("benchsuite")


@hookspec
def benchsuite_register_algorithms(register: Callable[[AlgorithmSpec], None]) -> None:
    """Register algorithms: call ``register(AlgorithmSpec(...))`` once per algorithm.

    An id registered twice (by this plugin or another) disables the later plugin with a message
    naming both. Return nothing.
    """


@hookspec
def benchsuite_register_tasks(register: Callable[[TaskSpec], None]) -> None:
    """Register tasks: call ``register(TaskSpec(...))`` once per task id (``name-vN``).

    The spec's ``entry_point`` should be a lazy ``"module:attr"`` string, so that registering a
    task imports none of its simulation code. A task with an unknown split name, a metric no plugin
    registers, an entry point or capability that does not resolve, train and test ranges that overlap
    in a protocol claiming ``disjoint``, or a ``default_budget`` none of its budgets disables its plugin,
    with the reason (`benchsuite plugins`). Return nothing.
    """


@hookspec
def benchsuite_register_metrics(register: Callable[[MetricSpec], None]) -> None:
    """Register metrics: call ``register(MetricSpec(...))``; a task names the metrics it reports.

    A metric's ``fn`` receives the list of evaluation ``Episode`` records of one run and returns a
    float; ``higher_is_better`` sets its direction on the leaderboard. Return nothing.
    """
