"""Registers an id another plugin owns: the whole plugin is disabled, its other ids with it."""

from benchsuite import AlgorithmSpec, hookimpl


@hookimpl
def benchsuite_register_algorithms(register):
    register(AlgorithmSpec(id="dupe-algo", train="benchsuite_sac:train"))
    register(AlgorithmSpec(id="lqr", train="benchsuite_sac:train"))
