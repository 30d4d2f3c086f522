import pytest

from benchsuite import AlgorithmSpec, Budget, Protocol, plugins
from benchsuite.errors import BenchsuiteError, UnknownIdError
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
        100_000, 200_000, 3, 10)
    with pytest.raises(BenchsuiteError, match="no steps for protocol"):
        budget.steps_for("other")


def test_compatible_gives_a_reason_for_each_mismatch():
    task = make_task(actions="continuous", interfaces=("direct",))
    assert AlgorithmSpec("a", train=print).compatible(task) is None
    assert "discrete actions" in AlgorithmSpec("dqn", train=print, actions={"discrete"}).compatible(task)
    assert "'pd' interface" in AlgorithmSpec("pd", train=print, interface="pd").compatible(task)
    assert "needs linear_model" in AlgorithmSpec("lqr", train=print, requires={"linear_model"}).compatible(task)
    assert "'privileged' regime" in AlgorithmSpec("o", train=print, regime="privileged").compatible(task)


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
    ("memory_mb", 0, "memory_mb must be positive"), ("checkpoints", -1, "checkpoints must be 0 or more")])
def test_a_budget_that_cannot_run_is_refused_where_it_is_declared(field, value, message):
    with pytest.raises(BenchsuiteError, match=message):
        Budget("cpu", **{"steps": 10, field: value})


def test_every_registered_task_has_a_benchmark_file():
    """`make bench TASK=...` works for every task: each has benchmarks/test_<task>.py (speed.py's pairs)."""
    from helpers import ROOT

    missing = [t for t in plugins.suite().tasks.ids()
               if not (ROOT / "benchmarks" / f"test_{t.replace('-', '_')}.py").exists()]
    assert not missing, f"tasks without a benchmark file: {missing}; write benchmarks/test_<task>.py (see speed.py)"
