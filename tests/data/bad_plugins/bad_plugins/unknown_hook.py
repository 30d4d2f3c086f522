"""Implements a hook benchsuite does not have (a typo of a hook name): the plugin is disabled."""

from benchsuite import AlgorithmSpec, hookimpl


@hookimpl
def benchsuite_register_agents(register):
    register(AlgorithmSpec(id="agent-algo", train="benchsuite_sac:train"))
