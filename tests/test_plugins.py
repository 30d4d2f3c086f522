"""Plugin loading: attribution, isolation of bad plugins, the pin variable."""

from importlib.metadata import EntryPoint

import pytest

from benchsuite import AlgorithmSpec, TaskSpec, hookimpl, plugins
from helpers import ConstantPolicy, ThrowawayPlugin, add_algorithm


def test_builtins_load_through_entry_points_with_versions():
    suite = plugins.suite()
    assert suite.plugins["tasks"].registered == {"task": ["noisy-cartpole-v0", "noisy-cartpole-v1", "cheetah-v0", "drone-mapping-v0",
                                                          "drone-mapping-multi-v0", "obstacle-course-humanoid-v0",
                                                          "obstacle-course-walker-v0", "obstacle-course-humanoid-v1",
                                                          "obstacle-course-walker-v1", "maze-course-v0"],
                                                 "metric": ["final_map_error", "reward_per_step", "obstacles_cleared",
                                                            "cleared_fraction", "distance"]}
    assert suite.plugins["sac"].distribution == "benchsuite-sac" and suite.plugins["sac"].version == "0.1.0"
    assert {"random", "lqr", "lqg", "ppo", "sac", "pd-sac"} <= set(suite.algorithms.ids())
    assert not suite.problems


def test_loading_is_lazy_and_once():
    assert plugins.suite() is plugins.suite()


def test_a_duplicate_id_disables_only_the_later_plugin():
    suite = plugins.suite()
    info = suite.add_plugin(ThrowawayPlugin(AlgorithmSpec("fresh", train=print), AlgorithmSpec("lqr", train=print)),
                            "copycat")
    assert "already registered by plugin 'baselines'" in info.error
    assert "fresh" not in suite.algorithms  # rolled back as a whole
    assert suite.algorithms.plugin_of("lqr") == "baselines"
    assert any("copycat" in p for p in suite.problems)


def test_a_hook_with_a_wrong_signature_disables_its_plugin():
    class Wrong:
        @hookimpl
        def benchsuite_register_algorithms(self, register, extra):
            pass

    info = plugins.suite().add_plugin(Wrong(), "wrong")
    assert info.error.startswith("hook with a wrong signature")


def test_an_unknown_hook_name_is_named_with_a_suggestion():
    class Typo:
        @hookimpl
        def benchsuite_register_algoritms(self, register):
            pass

    info = plugins.suite().add_plugin(Typo(), "typo")
    assert "did you mean 'benchsuite_register_algorithms'" in info.error


def test_registering_the_wrong_type_is_reported():
    class Confused:
        @hookimpl
        def benchsuite_register_tasks(self, register):
            register(AlgorithmSpec("x", train=print))

    info = plugins.suite().add_plugin(Confused(), "confused")
    assert "takes a TaskSpec" in info.error and "x" not in plugins.suite().algorithms


def test_a_plugin_that_fails_to_import_is_reported_by_name(monkeypatch):
    real = plugins.entry_points

    def with_broken(group):
        return [*real(group=group), EntryPoint("broken", "benchsuite_does_not_exist", group)]

    monkeypatch.setattr(plugins, "entry_points", with_broken)
    suite = plugins.load_here()  # what the registration process does (its entry points are not patched)
    assert "failed to import 'benchsuite_does_not_exist'" in suite.plugins["broken"].error
    assert "noisy-cartpole-v0" in suite.tasks  # the others still load


def test_the_pin_variable_selects_plugins(monkeypatch):
    monkeypatch.setenv(plugins.PIN_VARIABLE, "tasks,baselines")
    suite = plugins.load()
    assert "lqr" in suite.algorithms and "sac" not in suite.algorithms
    monkeypatch.setenv(plugins.PIN_VARIABLE, "")
    assert plugins.load().tasks.ids() == []


def test_throwaway_plugins_register_and_unregister():
    add_algorithm("const", lambda ctx: ConstantPolicy(0.0))
    assert "const" in plugins.suite().algorithms
    plugins.suite().remove_plugin("test-const")
    assert "const" not in plugins.suite().algorithms


def test_hookimpl_can_register_tasks():
    from helpers import make_task

    plugins.suite().add_plugin(ThrowawayPlugin(make_task(id="toy-v1")), "toy")
    assert isinstance(plugins.get_task("toy-v1"), TaskSpec)


def test_a_second_plugin_under_a_taken_name_is_refused_and_the_first_kept():
    from benchsuite.errors import BenchsuiteError

    add_algorithm("first", lambda ctx: ConstantPolicy(0.0))
    with pytest.raises(BenchsuiteError, match="already loaded"):
        plugins.suite().add_plugin(ThrowawayPlugin(AlgorithmSpec("second", train=print)), "test-first")
    assert "first" in plugins.suite().algorithms and "second" not in plugins.suite().algorithms
