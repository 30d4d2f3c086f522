"""A task whose protocol name is a path: refused as the task registers (the plugin is disabled), so no
record, plot or page is ever built from it."""

from benchsuite import Budget, Protocol, TaskSpec, hookimpl


@hookimpl
def benchsuite_register_tasks(register):
    register(TaskSpec(id="escape-v0", entry_point="benchsuite_tasks.cartpole.env:make", summary="a path for a name",
                      protocols=(Protocol("../../escape", "a protocol named like a path"),),
                      budgets=(Budget("smoke", steps=10),)))
