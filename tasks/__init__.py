"""benchsuite's built-in tasks, registered through the same hook as a third party's."""

from benchsuite import hookimpl


@hookimpl
def benchsuite_register_tasks(register):
    from .cartpole import SPEC, SPEC_V1
    from .cheetah import SPEC as cheetah

    for task in (SPEC, SPEC_V1, cheetah):
        register(task)
