"""An algorithm id that is not a plain id: refused as it registers (the plugin is disabled)."""

from benchsuite import AlgorithmSpec, hookimpl


@hookimpl
def benchsuite_register_algorithms(register):
    register(AlgorithmSpec(id="Bad Algo", train="benchsuite_sac:train"))
