"""Registers a plain dict instead of an AlgorithmSpec: the plugin is disabled."""

from benchsuite import hookimpl


@hookimpl
def benchsuite_register_algorithms(register):
    register({"id": "dict-algo", "train": "benchsuite_sac:train"})
