"""Task plugins, each wrong in one way, that `benchsuite plugins` once listed as loaded (the mistake surfaced as
a traceback or a failed cell): each is now disabled as it registers, with the reason."""

from benchsuite import Budget, Claim, ContextSpace, Parameter, Protocol, Reference, Side, TaskSpec, hookimpl


class _TaskPlugin:
    """A plugin registering the one task ``make()`` builds (when its hook runs, so a spec's own check disables it)."""

    def __init__(self, make):
        self.make = make

    @hookimpl
    def benchsuite_register_tasks(self, register):
        register(self.make())


def _task(task_id: str, **fields) -> TaskSpec:
    return TaskSpec(**{"id": task_id, "entry_point": "benchsuite_tasks.cartpole.env:make", "summary": task_id,
                       "protocols": (Protocol("p", "p"),), "budgets": (Budget("smoke", steps=10),),
                       "default_budget": "smoke", **fields})


MASS = ContextSpace((Parameter("mass", 1.0, train=(0.5, 1.5), test=(1.0, 2.0)),))

split = _TaskPlugin(lambda: _task("split-name-v0", protocols=(Protocol("p", "p", train="training"),)))
metric = _TaskPlugin(lambda: _task("metric-name-v0", metrics=("retrun",)))
module = _TaskPlugin(lambda: _task("entry-module-v0", entry_point="benchsuite_tasks.cartpole.envs:make"))
attribute = _TaskPlugin(lambda: _task("entry-attribute-v0", entry_point="benchsuite_tasks.cartpole.env:mkae"))
capability = _TaskPlugin(lambda: _task("capability-v0", capabilities={"expert": "benchsuite_tasks.cartpole.env:expret"}))
overlap = _TaskPlugin(lambda: _task("overlap-v0", context_space=MASS, protocols=(
    Protocol("held-out", "claims held-out masses, but the ranges overlap", train="train", eval="test", disjoint=True),)))
budget = _TaskPlugin(lambda: _task("no-default-budget-v0", default_budget="default"))
references = _TaskPlugin(lambda: _task("reference-dict-v0", references={"low": "random"}))  # before fixed scores
reference_protocol = _TaskPlugin(lambda: _task("reference-protocol-v0", references=(
    Reference("low", 0.0, "random: mean of 3 seeds", "random", protocol="q"),)))
claim_why = _TaskPlugin(lambda: _task("claim-why-v0", card="### Why ours differs\n", claims=(
    Claim("a beats b", "a source", "better", Side("ppo", "p"), Side("random", "p"), budget="smoke",
          why="Why our differs"),)))
claim_measure = _TaskPlugin(lambda: _task("claim-measure-v0", claims=(
    Claim("a is smoother than b", "a source", "better", Side("ppo", "p"), Side("random", "p"), budget="smoke",
          measure="smoothness"),)))
