import sys

import pytest

from benchsuite import AlgorithmSpec, Budget, ContextSpace, Parameter, Protocol, plugins
from benchsuite.errors import BenchsuiteError, ProtocolError, UnknownIdError
from benchsuite.specs import why_unresolved
from helpers import make_task


def test_task_ids_carry_a_version():
    assert make_task(id="toy-v3").version == 3
    with pytest.raises(BenchsuiteError, match="must look like 'name-v0'"):
        make_task(id="toy")


def test_unknown_task_suggests_the_closest_and_lists_all():
    with pytest.raises(UnknownIdError) as info:
        plugins.get_task("noisy-cartpol-v0")
    message = str(info.value)
    assert "did you mean 'noisy-cartpole-v0'?" in message
    assert message.endswith("available: " + ", ".join(sorted(plugins.suite().tasks.ids())))
    assert "cheetah-v0, drone-mapping-multi-v0" in message  # sorted, all of them


def test_unknown_protocol_and_budget_are_did_you_mean_errors():
    task = plugins.get_task("noisy-cartpole-v0")
    with pytest.raises(UnknownIdError, match="did you mean 'noisy'"):
        task.protocol("nosy")
    with pytest.raises(UnknownIdError, match="did you mean 'paper'"):
        task.budget("papr")


def test_budget_steps_per_protocol():
    budget = plugins.get_task("noisy-cartpole-v0").budget("paper")
    assert (budget.steps_for("noiseless"), budget.steps_for("noisy"), budget.seeds, budget.eval_episodes) == (
        100_000, 200_000, 5, 10)
    with pytest.raises(BenchsuiteError, match="no steps for protocol"):
        budget.steps_for("other")


def test_compatible_gives_a_reason_for_each_mismatch():
    task = make_task(actions="continuous", interfaces=("direct",))
    assert AlgorithmSpec("a", train=print).compatible(task) is None
    assert "discrete actions" in AlgorithmSpec("dqn", train=print, actions={"discrete"}).compatible(task)
    assert "'pd' interface" in AlgorithmSpec("pd", train=print, interface="pd").compatible(task)
    assert "needs linear_model" in AlgorithmSpec("lqr", train=print, requires={"linear_model"}).compatible(task)
    assert "'privileged' regime" in AlgorithmSpec("o", train=print, regime="privileged").compatible(task)


def test_a_capability_serves_only_the_interfaces_it_declares():
    with pytest.raises(BenchsuiteError, match="capability_interfaces names 'expert'"):
        make_task(capabilities={"expert": "x:y"}, capability_interfaces={"expert": ("pd",)})
    with pytest.raises(BenchsuiteError, match="must be one of its capabilities"):
        make_task(capability_interfaces={"expert": ("direct",)})


def test_builtin_pairs_on_cartpole():
    task = plugins.get_task("noisy-cartpole-v0")
    for algorithm in ("random", "lqr", "lqg", "ppo", "sac", "pd-sac"):
        assert plugins.get_algorithm(algorithm).compatible(task) is None, algorithm


def test_duplicate_protocol_names_are_rejected():
    with pytest.raises(BenchsuiteError, match="declares a protocol twice"):
        make_task(protocols=(Protocol("p", "a"), Protocol("p", "b")))


def test_hyperparameters_layer_default_family_and_exact_id():
    from benchsuite.hyperparams import hyperparameters

    spec = AlgorithmSpec("x", train=print, hyperparameters={
        "default": {"a": 1, "b": 1, "c": 1}, "toy": {"b": 2, "c": 2}, "toy-v1": {"c": 3}})
    assert hyperparameters(spec, "toy-v1") == {"a": 1, "b": 2, "c": 3}
    assert hyperparameters(spec, "toy-v0") == {"a": 1, "b": 2, "c": 2}
    assert hyperparameters(spec, "other-v0") == {"a": 1, "b": 1, "c": 1}
    lqr = plugins.get_algorithm("lqr")
    assert hyperparameters(lqr, "noisy-cartpole-v1") == hyperparameters(lqr, "noisy-cartpole-v0") != {}


@pytest.mark.parametrize("field, value, message", [
    ("steps", 0, r"steps must be positive \(got 0\)"), ("steps", {"a": 5, "b": -1}, r"positive \(got -1\)"),
    ("algorithm_steps", {"ppo": 0}, "steps must be positive"), ("seeds", 0, "seeds must be positive"),
    ("eval_episodes", 0, "eval_episodes must be positive"), ("timeout", -1.0, "timeout must be positive"),
    ("memory_mb", 0, "memory_mb must be positive"), ("curve_points", -1, "curve_points must be 0 or more"),
    ("curve_contexts", 0, "curve_contexts must be positive")])
def test_a_budget_that_cannot_run_is_refused_where_it_is_declared(field, value, message):
    with pytest.raises(BenchsuiteError, match=message):
        Budget("cpu", **{"steps": 10, field: value})


ACTION_SPACES = {"continuous": "Box", "discrete": "Discrete", "multi-discrete": "MultiDiscrete"}


@pytest.mark.parametrize("task_id", plugins.suite().tasks.ids())
def test_each_interfaces_declared_action_kind_is_its_envs_action_space(task_id):
    """What planning trusts is what the env takes: drone-mapping-multi-v0's joint discrete move is a
    MultiDiscrete (it was declared "discrete", so DQN, which takes one Discrete choice, was planned on it
    and failed in SB3)."""
    task = plugins.get_task(task_id)
    for interface in task.interfaces:
        env = task.make_env(interface=interface)
        try:
            assert type(env.action_space).__name__ == ACTION_SPACES[task.action_kind(interface)], interface
        finally:
            env.close()


def test_an_algorithm_for_one_discrete_choice_is_not_planned_on_a_teams_joint_move():
    team = plugins.get_task("drone-mapping-multi-v0")
    assert "multi-discrete actions" in plugins.get_algorithm("dqn").compatible(team, "discrete")
    for algorithm in ("ppo", "ppo-shared", "bc", "dagger", "random", "expert"):
        assert plugins.get_algorithm(algorithm).compatible(team, "discrete") is None, algorithm


def test_every_registered_task_has_a_benchmark_file():
    """`make bench TASK=...` works for every task: each has benchmarks/test_<task>.py (speed.py's pairs)."""
    from helpers import ROOT

    missing = [t for t in plugins.suite().tasks.ids()
               if not (ROOT / "benchmarks" / f"test_{t.replace('-', '_')}.py").exists()]
    assert not missing, f"tasks without a benchmark file: {missing}; write benchmarks/test_<task>.py (see speed.py)"


def test_disjointness_needs_one_parameter_whose_ranges_only_touch_or_are_apart():
    touching = Parameter("gravity", -9.81, train=(-30.0, -7.0), test=(-7.0, -1.0))  # cheetah's: an end point shared
    overlapping = Parameter("mass", 1.0, train=(0.5, 1.5), test=(1.0, 2.0))
    crossing = Protocol("held-out", "p", train="train", eval="test", disjoint=True)
    make_task(context_space=ContextSpace((touching, overlapping)), protocols=(crossing,))  # no context in both
    make_task(context_space=ContextSpace((overlapping,)), protocols=(Protocol("in", "p", train="train", disjoint=True),))
    with pytest.raises(ProtocolError, match=r"ranges overlap \(mass train \[0.5, 1.5\], test \[1.0, 2.0\]\)"):
        make_task(context_space=ContextSpace((overlapping,)), protocols=(crossing,))


def test_a_reference_is_judged_from_its_modules_source_which_does_not_run(tmp_path, monkeypatch):
    (tmp_path / "refs_lazy.py").write_text("raise RuntimeError('never run')\nfrom x import y as make\n")
    (tmp_path / "refs_dynamic.py").write_text("def __getattr__(name):\n    return name\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    assert why_unresolved("refs_lazy:make") is None and why_unresolved("refs_dynamic:anything") is None
    assert why_unresolved("refs_lazy:mkae").endswith("module 'refs_lazy' defines no 'mkae'; did you mean 'make'?")
    assert why_unresolved("refs_lazi:make").endswith("no module 'refs_lazi'; did you mean 'refs_lazy'?")
    assert "refs_lazy" not in sys.modules


def test_a_linear_schedule_falls_over_its_tables_horizon_whatever_the_budget():
    from benchsuite.sb3 import _schedule

    def at(schedule, done, steps):  # SB3 calls it with the progress remaining
        return schedule(1 - done / steps)

    short, long = _schedule("lr", "lin_4.5e-4", 1_000_000, 80_000_000), _schedule("lr", "lin_4.5e-4", 5_000_000, 80_000_000)
    assert at(short, 1_000_000, 1_000_000) == pytest.approx(at(long, 1_000_000, 5_000_000)) == pytest.approx(4.5e-4 * 79 / 80)
    budget = _schedule("lr", "lin_4.5e-4", 1_000_000, None)  # no horizon: over the cell's own steps
    assert at(budget, 500_000, 1_000_000) == pytest.approx(2.25e-4) and at(budget, 1_000_000, 1_000_000) == 0.0
    assert _schedule("lr", "lin_1e-3", 10, 5)(0.0) == 0.0  # past its horizon it stays at 0
