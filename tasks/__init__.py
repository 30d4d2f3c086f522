"""benchsuite's built-in tasks, registered through the same hook as a third party's."""

from benchsuite import hookimpl


@hookimpl
def benchsuite_register_tasks(register):
    from .cartpole import SPEC as cartpole
    from .cheetah import SPEC as cheetah

    register(cartpole)
    register(cheetah)
