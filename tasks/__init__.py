"""benchsuite's built-in tasks, registered through the same hook as a third party's."""

from benchsuite import hookimpl


@hookimpl
def benchsuite_register_tasks(register):
    from .cartpole import SPEC, SPEC_V1
    from .cheetah import SPEC as cheetah
    from .course import HUMANOID_SPEC, HUMANOID_SPEC_V1, WALKER_SPEC, WALKER_SPEC_V1
    from .maze import SPEC as maze
    from .drone import MULTI_SPEC as drone_multi
    from .drone import SPEC as drone

    for task in (SPEC, SPEC_V1, cheetah, drone, drone_multi, HUMANOID_SPEC, WALKER_SPEC, HUMANOID_SPEC_V1, WALKER_SPEC_V1, maze):
        register(task)


@hookimpl
def benchsuite_register_metrics(register):
    from .course import METRICS as course
    from .drone import METRICS as drone

    for metric in (*drone, *course):
        register(metric)
