"""A hook whose arguments are not the hook's."""

from benchsuite import AlgorithmSpec, hookimpl


@hookimpl
def benchsuite_register_algorithms(register, colour):
    register(AlgorithmSpec(id="signature-algo", train="benchsuite_sac:train"))
