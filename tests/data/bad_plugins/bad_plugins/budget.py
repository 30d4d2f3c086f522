"""A task whose budget trains for zero steps: refused as the task registers (the plugin is disabled)."""

from benchsuite import Budget, Protocol, TaskSpec, hookimpl


@hookimpl
def benchsuite_register_tasks(register):
    register(TaskSpec(id="zero-budget-v0", entry_point="benchsuite_tasks.cartpole.env:make", summary="no training",
                      protocols=(Protocol("p", "p"),), budgets=(Budget("smoke", steps=0),)))
