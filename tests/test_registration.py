"""Registration in a process of its own (`benchsuite.registration`): the sweep's process gets plain data that
rebuilds the specs exactly (fingerprints, hence record keys, unchanged), and nothing the registration process
writes can crash it or register what a spec's own checks refuse."""

import json
import os
from types import SimpleNamespace
from pathlib import Path

import pytest

from benchsuite import AlgorithmSpec, BenchsuiteError, TaskSpec, plugins, registration
from benchsuite.hyperparams import hyperparameters
from benchsuite.plugins import Suite
from benchsuite.specs import Budget, Protocol

BAD_PLUGINS = Path(__file__).parent / "data" / "bad_plugins"


def _here_and_described():
    return plugins.load_here(), plugins.load()


def test_the_described_specs_equal_the_imported_ones_but_for_their_callables():
    here, described = _here_and_described()
    for kind in registration.KINDS:
        assert getattr(described, kind).ids() == getattr(here, kind).ids()
        for spec in getattr(here, kind):
            twin = getattr(described, kind).get(spec.id)
            assert registration.encode(twin) == registration.encode(spec)  # a callable's name stands for it
            if '"callable"' not in json.dumps(registration.encode(spec)):
                assert twin == spec
    assert any(registration.has_deferred(m) for m in described.metrics)  # the tasks plugin's lambdas
    for algorithm in here.algorithms:  # what record keys are made of
        for task in here.tasks:
            assert hyperparameters(described.algorithms.get(algorithm.id), task.id) == \
                   hyperparameters(algorithm, task.id)
    assert {n: (i.distribution, i.version, i.registered) for n, i in described.plugins.items()} == \
           {n: (i.distribution, i.version, i.registered) for n, i in here.plugins.items()}


def test_a_deferred_callable_runs_its_plugins_code_except_in_a_sealed_process():
    described = plugins.suite()
    metric = described.metrics.get("final_map_error")
    assert isinstance(metric.fn, registration.Deferred)
    episode = SimpleNamespace(trace={"map_error": [3.0, 2.0]})
    with plugins.sealed_while(), pytest.raises(BenchsuiteError, match="does not run in the sweep's process"):
        metric.fn([episode])
    assert metric.fn([episode]) == 2.0  # imported its plugin, and called the real function
    live = plugins.live("metrics", "final_map_error")
    assert callable(live.fn) and not isinstance(live.fn, registration.Deferred)
    assert described.metrics.get("final_map_error") is live  # imported once


def test_broken_plugins_are_reported_alike_by_both(monkeypatch):
    monkeypatch.syspath_prepend(str(BAD_PLUGINS))
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(filter(None, [str(BAD_PLUGINS), os.environ.get("PYTHONPATH")])))
    here, described = _here_and_described()
    assert described.problems == here.problems and len(here.problems) >= 5


def _entry(spec, name="third-party") -> dict:
    return {"name": name, "distribution": name, "version": "1.0", "error": None,
            "items": {"algorithms" if isinstance(spec, AlgorithmSpec) else "tasks": [registration.encode(spec)]}}


def _task(**fields) -> TaskSpec:
    return TaskSpec(id="toy-v0", entry_point="toy:make", summary="a toy",
                    protocols=(Protocol("p", "one protocol"),), budgets=(Budget("smoke", steps=10),),
                    default_budget="smoke", **fields)


def _tampered(entry: dict, edit) -> dict:
    entry = json.loads(json.dumps(entry))
    edit(entry["items"]["tasks"][0]["fields"])
    return entry


@pytest.mark.parametrize("edit, reason", [
    (lambda f: f.update(protocols="p"), "TaskSpec.protocols is a str"),
    (lambda f: f.update(id="../escape-v0"), "must look like 'name-v0'"),
    (lambda f: f.update(shell={"$": "callable"}), "has no field(s) ['shell']"),
    (lambda f: f["protocols"]["items"][0].update({"$": "os.system"}), "unknown tag 'os.system'"),
    (lambda f: f["budgets"]["items"][0]["fields"].update(steps=-1), "steps must be positive"),
    (lambda f: f.update(metrics=["return"]), "an untagged list"),
    (lambda f: f.update(summary=json.loads("[" * 100 + "]" * 100)), "an untagged list"),
])
def test_a_registration_that_does_not_hold_together_disables_its_plugin_alone(edit, reason):
    suite = Suite()
    suite.add_described(_entry(AlgorithmSpec("fine", train="x:y"), "honest"))
    suite.add_described(_tampered(_entry(_task()), edit))
    assert reason in suite.plugins["third-party"].error and "toy-v0" not in suite.tasks
    assert "fine" in suite.algorithms and not suite.plugins["honest"].error


def test_nesting_beyond_the_limit_is_refused():
    deep = "x"
    for _ in range(registration.DEPTH_LIMIT + 5):
        deep = {"$": "tuple", "items": [deep]}
    with pytest.raises(ValueError, match="nested over"):
        registration.decode(deep, "p")


def test_an_answer_in_an_unknown_shape_is_one_error():
    with pytest.raises(BenchsuiteError, match="unknown shape"):
        Suite().add_described(["not", "a", "plugin"])


def test_a_plugin_that_ends_the_registration_process_is_one_error(tmp_path, monkeypatch):
    (tmp_path / "killer.py").write_text("import os\nos._exit(3)\n")
    dist = tmp_path / "killer-0.1.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: killer\nVersion: 0.1\n")
    (dist / "entry_points.txt").write_text("[benchsuite]\nkiller = killer\n")
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(filter(None, [str(tmp_path), os.environ.get("PYTHONPATH")])))
    with pytest.raises(BenchsuiteError, match=r"died \(exit code 3\)"):
        plugins.load()


def test_the_registration_process_imports_no_numpy_torch_or_simulator(tmp_path):
    """Every command waits for it: the installed plugins register from modules that name their code by
    reference, so it starts in a fraction of a second (`evaluate --dry-run`'s answer time, issue 18)."""
    import subprocess
    import sys

    probe = ("import json, runpy, sys; out, modules = sys.argv[1:]; sys.argv = ['registration', out]\n"
             "try:\n    runpy.run_module('benchsuite.registration', run_name='__main__')\n"
             "finally:\n    open(modules, 'w').write(json.dumps(sorted(sys.modules)))")
    out, modules = tmp_path / "registered.json", tmp_path / "modules.json"
    done = subprocess.run([sys.executable, "-c", probe, str(out), str(modules)], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    heavy = {"numpy", "torch", "mujoco", "gymnasium", "stable_baselines3"}
    assert heavy.isdisjoint(json.loads(modules.read_text()))
    assert {p["name"] for p in json.loads(out.read_text())["plugins"]} >= {"ppo", "imitation", "model-based"}
